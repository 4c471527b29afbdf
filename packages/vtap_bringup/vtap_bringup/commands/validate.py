"""`vtap validate [--quick|--full] [-o DIR]`: the validation suite (vtap_validate) against published results.

Runs every check of the mode (quick: the scaled scenarios, minutes; full: the full-size ones, hours), prints each
comparison (measured vs expected, tolerance, source, PASS/FAIL), writes the plots, results.json and validation.md
into DIR, and exits 1 when a check fails (2 on bad arguments). Runs are headless (vtap_bringup.headless_run: the
node set's steps without ROS) and cached in --cache, so a second call only re-renders.

`vtap validate --run SCENARIO.yaml` only makes (or goes on with) that scenario's run in the cache, without checks:
a full-size case of many hours, run across several sittings (a run is kept every ten minutes and goes on from
there when asked again; vtap_validate.kept_run). It prints the run's main figures; exit 1 when the engine stopped it.
`vtap validate --kept` lists the runs kept in the cache: where each is, and whether a process is making it now.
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
    parser.add_argument("--run", action="append", default=[], metavar="SCENARIO", dest="run_only",
                        help="only make (or go on with) this scenario's run in the cache, no checks (repeatable)")
    parser.add_argument("--kept", action="store_true",
                        help="only list the runs kept in the cache (stopped or being made) and where they are")
    parser.add_argument("--threads", type=integer_at_least(0, "0 = all cores"), default=1,
                        help="engine threads per run (default 1)")
    parser.add_argument("--jobs", type=integer_at_least(1), default=1,
                        help="runs side by side where a check needs several (seed ensembles), sharing the --threads "
                             "of one run (default 1; --threads 2 --jobs 2: two one-thread runs at once)")


def run_scenarios(paths: list[str], args: argparse.Namespace) -> int:
    """--run: each scenario's record in the cache (made, gone on with, or reused), its main figures printed."""
    import vtap_scenario
    from vtap_validate.kept_run import RunBusy
    from vtap_validate.run_cache import RunCache, run_error

    try:
        scenarios = [vtap_scenario.load_file(pathlib.Path(p)) for p in paths]
    except (OSError, vtap_scenario.ScenarioError) as exc:
        print(f"vtap validate: --run: {exc}", file=sys.stderr)
        return 2
    cache = RunCache(pathlib.Path(args.cache), threads=args.threads, reuse=not args.no_reuse)
    status = 0
    for scenario in scenarios:
        try:
            record = cache.run(scenario)
        except RunBusy as exc:
            print(f"vtap validate: {exc}", file=sys.stderr)
            status = max(status, 2)
            continue
        if run_error(record):
            print(f"vtap validate: {scenario.name}: the engine stopped the run: {run_error(record)}")
            status = 1
            continue
        pour, taps = record["pour"], record["taps"]
        line = (f"vtap validate: {scenario.name}: {pour['particle_count']} grains, poured bulk packing "
                f"{pour['bulk_packing_fraction']:.4f}")
        if record.get("report"):
            line += (f", after {record['report']['total_taps']} taps "
                     f"{record['report']['tapped_packing_fraction']:.4f} ({taps['message']})")
        print(f"{line}; {record['wall_time_s']:.0f} s of wall time; {cache.path_for(scenario)}")
    return status


def run(args: argparse.Namespace) -> int:
    from vtap_validate.suite import run_suite

    if args.kept:
        from vtap_validate.kept_run import survey

        lines = survey(pathlib.Path(args.cache))
        print("\n".join(lines) if lines else f"vtap validate: no runs kept in {args.cache}")
        return 0
    if args.run_only:  # (args.run is the subcommand's entry point)
        return run_scenarios(args.run_only, args)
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
