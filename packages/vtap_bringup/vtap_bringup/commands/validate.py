"""`vtap validate [--quick|--full] [-o DIR]`: the validation suite (vtap_validate) against published results.

Runs every check of the mode (quick: the scaled scenarios, minutes; full: the full-size ones, hours), prints each
comparison (measured vs expected, tolerance, source, PASS/FAIL), writes the plots, results.json and validation.md
into DIR, and exits 1 when a check fails (2 on bad arguments). Runs are headless (vtap_bringup.headless_run: the
node set's steps without ROS) and cached in --cache, so a second call only re-renders.
"""
from __future__ import annotations

import argparse
import pathlib
import shlex
import sys
import time

from vtap_bringup.arguments import integer_at_least
from vtap_bringup.commands import Command


def add_arguments(parser: argparse.ArgumentParser) -> None:
    mode = parser.add_mutually_exclusive_group()
    mode.add_argument("--quick", dest="mode", action="store_const", const="quick",
                      help="scaled scenarios, minutes to an hour per run (default)")
    mode.add_argument("--full", dest="mode", action="store_const", const="full",
                      help="the full-size scenarios (the paper's Table 3-1 at full size: hours)")
    parser.set_defaults(mode="quick")
    parser.add_argument("-o", "--out", default=None, help="output directory (default runs/validate-<mode>-<time>)")
    parser.add_argument("--markdown", default=None,
                        help="write the Markdown page here instead of <out>/validation.md (e.g. docs/validation.md)")
    parser.add_argument("--scenarios", default="scenarios", help="the scenario directory (default ./scenarios)")
    parser.add_argument("--cache", default="runs/validate-cache", help="run cache directory")
    parser.add_argument("--no-reuse", action="store_true", help="run every scenario again (ignore the cache)")
    parser.add_argument("--check", action="append", default=[], metavar="NAME", help="only this check (repeatable)")
    parser.add_argument("--threads", type=integer_at_least(0, "0 = all cores"), default=1,
                        help="engine threads per run (default 1)")
    parser.add_argument("--jobs", type=integer_at_least(1), default=1,
                        help="runs side by side where a check needs several (seed ensembles), sharing the --threads "
                             "of one run (default 1; --threads 2 --jobs 2: two one-thread runs at once)")


def run(args: argparse.Namespace) -> int:
    from vtap_validate.suite import run_suite

    scenarios = pathlib.Path(args.scenarios)
    if not scenarios.is_dir():
        print(f"vtap validate: --scenarios {scenarios}: not a directory (run from the repository root or pass it)",
              file=sys.stderr)
        return 2
    out = pathlib.Path(args.out) if args.out else pathlib.Path("runs") / \
        f"validate-{args.mode}-{time.strftime('%Y%m%d-%H%M%S')}"
    command = "vtap validate " + " ".join(shlex.quote(a) for a in sys.argv[2:]) if len(sys.argv) > 1 and \
        sys.argv[1] == "validate" else f"vtap validate --{args.mode}"
    try:
        status, _ = run_suite(args.mode, out, scenarios, pathlib.Path(args.cache), only=args.check,
                              reuse=not args.no_reuse,
                              markdown_path=pathlib.Path(args.markdown) if args.markdown else None,
                              command=command.strip(), threads=args.threads, jobs=args.jobs)
    except ValueError as exc:
        print(f"vtap validate: {exc}", file=sys.stderr)
        return 2
    return status


COMMAND = Command("validate", "Run the validation suite against published results (plots, validation.md).",
                  add_arguments, run)
