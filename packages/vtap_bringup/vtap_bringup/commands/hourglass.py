"""`vtap hourglass <scenario.yaml> [-o DIR] [--seeds N] [--jobs J] [--resume]`: fill, open and watch an hourglass
(no ROS: the engine is driven directly by vtap_hourglass). Per run: records.csv, flow_rate.csv, flow.png,
summary.yaml; for the series: runs.csv, clogging.csv (probability over seeds with its 95 % Wilson interval) and,
with an orifice sweep, the Beverloo fit, the steadiness and the clogging checks (checks.yaml + PNGs). See
docs/hourglass.md.
"""
from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

from vtap_bringup.arguments import integer_at_least
from vtap_bringup.commands import Command
from vtap_bringup.progress import StatusProgress


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("scenario", help="an hourglass scenario (a YAML file with an hourglass: section)")
    parser.add_argument("-o", "--output", default=None, help="output directory (default: hourglass-<scenario name>)")
    parser.add_argument("--seeds", type=integer_at_least(1), default=1,
                        help="runs per orifice with seeds seed, seed+1, ... (clogging probability over seeds)")
    parser.add_argument("--threads", type=integer_at_least(0, "0 = all cores"), default=0,
                        help="engine threads (0 = all cores; results identical), shared by --jobs")
    parser.add_argument("--jobs", type=integer_at_least(1), default=1,
                        help="runs side by side in worker processes (default 1; status lines instead of a bar)")
    parser.add_argument("--resume", action="store_true",
                        help="keep the runs of this scenario already complete in the output directory (a series "
                             "that was stopped) and run only the others")
    parser.add_argument("--quiet", action="store_true", help="no progress output")
    parser.add_argument("--reanalyse", action="store_true",
                        help="simulate nothing: analyse the runs already in the output directory (their "
                             "summary.yaml files, e.g. runs made in parallel processes) and rewrite the tables and "
                             "checks")


def run(args: argparse.Namespace) -> int:
    from vtap_hourglass import checks
    from vtap_hourglass.outputs import load_run, write_run, write_yaml
    from vtap_hourglass.series import (clog_stats, collect_run_summaries, run_series, steady_rate_of,
                                       write_series_tables)
    from vtap_scenario import FieldError, load_hourglass

    try:
        scenario = load_hourglass(args.scenario)
    except FieldError as exc:
        print(f"vtap hourglass: {args.scenario}: {exc}", file=sys.stderr)
        return 1
    out = Path(args.output) if args.output else Path(f"hourglass-{scenario.name}")
    points = scenario.sweep_points()
    total_runs = len(points) * args.seeds
    # workers' status lines and a bar in the parent would overwrite each other: with --jobs the bar stays off
    bar = StatusProgress(total_runs, disable=args.quiet or args.jobs > 1, unit="run", desc="hourglass",
                         prefix="vtap hourglass", label="run ")

    def progress(point: str, index: int, runs: int, phase: str, done: float, planned: float) -> None:
        bar.update(index - 1 + min(done / planned, 1.0) if planned > 0 else index - 1, runs,
                   f"{point} {phase} {done:.2f}/{planned:.2f} s sim", done_text=f"{index}/{runs}")

    if args.reanalyse:
        found = collect_run_summaries(out)
        if not found:
            print(f"vtap hourglass: --reanalyse: no */seed_*/summary.yaml under {out}", file=sys.stderr)
            return 1
        for old in found:  # the analysis and plots of each run again, from its files
            run_dir = Path(old["files"]["summary"]).parent
            write_run(load_run(run_dir), run_dir)
        summaries = collect_run_summaries(out)
        write_series_tables(summaries, out)
        bar.close()
    else:
        try:
            with bar:
                summaries = run_series(scenario, seeds=args.seeds, out_dir=out, threads=args.threads,
                                       progress=progress, jobs=args.jobs, resume=args.resume,
                                       status=not args.quiet)
        except FieldError as exc:
            print(f"vtap hourglass: {exc}", file=sys.stderr)
            return 1
    for s in summaries:
        fit = steady_rate_of(s)
        rate = f"W = {fit['rate_kgps'] * 1e3:.4g} g/s (R^2 {fit['r_squared']:.4f})" if fit else "no steady window"
        clogs = len(s["clog_events"])
        print(f"{s['scenario']} seed {s['seed']}: D0/d = {s['orifice_to_grain_ratio']:.3g}, rho_b = "
              f"{s['bulk_density_kgpm3']:.0f} kg/m^3, {rate}, {clogs} clog event(s), end: {s['end_reason']} at "
              f"{s['end_s']:.3g} s")
    if args.seeds > 1 or args.reanalyse:
        for c in clog_stats(summaries):
            print(f"clogging at D0/d = {c.orifice_to_grain_ratio:.3g}: {c.clogged}/{c.runs} = {c.probability:.2f} "
                  f"(95 % Wilson {c.low:.2f}-{c.high:.2f})")
    if len({round(float(s["orifice_to_grain_ratio"]), 9) for s in summaries}) > 1:
        results = (checks.beverloo_checks(summaries, out) + [checks.steady_flow_check(summaries, out),
                                                             checks.clogging_check(summaries, out)])
        # plot paths relative to the series directory: the directory can move (or be copied into docs/)
        write_yaml(out / "checks.yaml", [{**r.__dict__, "plot_path": r.plot_path and os.path.relpath(r.plot_path, out)}
                                         for r in results])
        for r in results:
            print(f"{'PASS' if r.passed else 'FAIL'} {r.name}: measured {r.measured:.4g}, expected {r.expected}, "
                  f"tolerance {r.tolerance}; source: {r.source}")
    print(f"vtap hourglass: {len(summaries)} run(s) written to {out}")
    return 0


COMMAND = Command("hourglass", "Hourglass discharge: mass flow rate, clogs, reversal, Beverloo fit (no ROS).",
                  add_arguments, run)
