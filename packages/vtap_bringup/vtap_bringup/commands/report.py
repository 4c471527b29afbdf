"""`vtap report <bag|run dir>`: PNG plots (tap curve with compaction-law fits, layer profiles, segregation) and a
Markdown + HTML summary (TapReport fields, USP <1174> flowability, provenance). See packages/vtap_report/README.md.
"""
from __future__ import annotations

import argparse
import sys

from vtap_bringup.commands import Command


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("source", help="a run directory (with report.json from `vtap run`), a bag directory or .mcap")
    parser.add_argument("-o", "--output", default=None,
                        help="output directory (default: <run dir>/report, or <bag>-report beside a bag)")


def run(args: argparse.Namespace) -> int:
    from vtap_report.bag_reader import BagError
    from vtap_report.report_builder import write_report

    try:
        result = write_report(args.source, args.output)
    except (BagError, ValueError, OSError) as exc:
        print(f"vtap report: {exc}", file=sys.stderr)
        return 1
    for fit in result.fits.values():
        print("\n".join(fit.describe("kg/m^3")))
    print(f"vtap report: {len(result.files)} files in {result.out_dir}: "
          + ", ".join(p.name for p in result.files))
    return 0


COMMAND = Command("report", "Plots and a Markdown/HTML summary of a run directory or a recorded bag.",
                  add_arguments, run)
