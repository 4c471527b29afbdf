"""`vtap sweep <sweep.yaml> [-o DIR] [--full] [--scheduler tcp://host:port | --workers N]`: an experiment sweep
(vtap_sweep) on Dask distributed.

Every point (a setting of the varied parameters times a seed) is an independent headless run of the base scenario
in its own worker process. Finished points are kept in DIR/points/<id>/result.json, so a second call runs only what
is missing (after a crash, a kill, or an edit that added points). At the end, from every finished point: the tidy
table (results.parquet, results.csv), the figures over seeds per setting (summary.csv) and the plots (plots/*.png).
Exit 0 when every point finished, 1 when some failed (the others are kept and tabulated), 2 on bad input.
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any, List

from vtap_bringup.arguments import integer_at_least
from vtap_bringup.commands import Command
from vtap_bringup.progress import StatusProgress

STATUS_REPEAT_S = 60.0  # without a terminal: the status (elapsed, ETA) at least once a minute while points run


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("sweep", help="a sweep file (YAML: base scenario, parameters, seeds; see scenarios/sweeps/)")
    parser.add_argument("-o", "--output", default=None, help="output directory (default runs/sweep-<name>[-full]); "
                                                             "rerunning into it resumes")
    parser.add_argument("--full", action="store_true", help="the sweep's full-size variant (its `full:` section)")
    where = parser.add_mutually_exclusive_group()
    where.add_argument("--scheduler", default=None, metavar="tcp://HOST:PORT",
                       help="run on this existing Dask cluster (default: a LocalCluster on this machine)")
    where.add_argument("--workers", type=integer_at_least(1), default=None,
                       help="worker processes of the LocalCluster (default: one per core)")
    parser.add_argument("--threads-per-point", type=integer_at_least(0, "0 = all cores"), default=1,
                        help="engine threads of each point (default 1: parallel over points; results identical)")
    parser.add_argument("--list", action="store_true", help="print the points and whether each is done; run nothing")
    parser.add_argument("--quiet", action="store_true", help="no progress output")


def _fmt_s(seconds: float) -> str:
    seconds = int(round(seconds))
    return f"{seconds // 3600}h{seconds % 3600 // 60:02d}m" if seconds >= 3600 else \
        f"{seconds // 60}m{seconds % 60:02d}s"


def _status(p: Any) -> str:
    eta = _fmt_s(p.eta_s) if p.eta_s is not None else "?"
    return (f"done {p.done}/{p.total}, running {p.running}, queued {p.queued}, failed {p.failed}; "
            f"{_fmt_s(p.elapsed_s)} elapsed, ETA {eta}")


def _blend_labels(base_yaml: str) -> List[str]:
    from vtap_scenario.variants import load_any

    diameters = list(load_any(base_yaml).psd.get("diameters_m") or [])
    if len(diameters) == 3:
        return [f"{d * 1e3:g} mm" for d in diameters]
    return ["component 1", "component 2", "component 3"]


def _value(v: Any) -> str:
    if isinstance(v, list):
        return "[" + ", ".join(f"{x:g}" if isinstance(x, float) else str(x) for x in v) + "]"
    return f"{v:g}" if isinstance(v, float) else str(v)


def _print_summary(groups: List[Any]) -> None:
    for g in groups:
        setting = ", ".join(f"{path} = {_value(v)}" for path, v in g.changes.items())
        if g.kind == "hourglass":
            clogged, runs, low, high = g.clogging()
            print(f"  {setting}: D0/d = {g.orifice_to_grain_ratio():.3g}, clogged {clogged}/{runs} = "
                  f"{clogged / runs:.2f} (95 % Wilson {low:.2f}-{high:.2f})")
            continue
        tapped, tapped_sd, n = g.mean_std("tapped_density_kgpm3")
        if tapped is None:
            bulk = [r["pour"]["bulk_density_kgpm3"] for r in g.rows if r.get("pour")]
            print(f"  {setting}: no tap report ({len(g.rows)} seed(s)); poured bulk density "
                  + ", ".join(f"{b:.1f}" for b in bulk) + " kg/m^3")
            continue
        hr, hr_sd, _ = g.mean_std("hausner_ratio")
        print(f"  {setting}: tapped {tapped:.1f} +/- {tapped_sd:.1f} kg/m^3, Hausner {hr:.4f} +/- {hr_sd:.4f} "
              f"({n} seed(s))")


def run(args: argparse.Namespace) -> int:
    from vtap_scenario import FieldError
    from vtap_sweep import aggregate, plots, results_table, sweep_file
    from vtap_sweep.execution import pending, plan, run_sweep

    if args.scheduler and not args.scheduler.startswith(("tcp://", "tls://", "inproc://", "ucx://")):
        print(f"vtap sweep: --scheduler {args.scheduler}: allowed a Dask scheduler address such as "
              "tcp://host:8786", file=sys.stderr)
        return 2
    try:
        sweep = sweep_file.load(args.sweep, full=args.full)
        planned = plan(sweep)
    except (FieldError, ValueError) as exc:
        print(f"vtap sweep: {args.sweep}: {exc}", file=sys.stderr)
        return 2
    points = planned.points
    out = Path(args.output) if args.output else Path("runs") / f"sweep-{sweep.name}{'-full' if args.full else ''}"
    todo = {p.point_id for p in pending(points, out)}
    if args.list:
        for p in points:
            state = "todo" if p.point_id in todo else "done"
            print(f"{p.point_id}  {state}  seed {p.seed}  " + ", ".join(f"{k} = {_value(v)}"
                                                                      for k, v in p.changes.items()))
        print(f"vtap sweep: {len(points)} point(s), {len(points) - len(todo)} done, in {out}")
        return 0
    out.mkdir(parents=True, exist_ok=True)
    (out / "points.json").write_text(json.dumps(
        {"sweep": str(sweep.source), "full": sweep.full, "base": str(sweep.base_path),
         "points": [{"point_id": p.point_id, "seed": p.seed, "changes": p.changes} for p in points]}, indent=1))
    workers = f"{args.workers} worker{'s' if args.workers != 1 else ''}" if args.workers else "a worker per core"
    where = args.scheduler or f"a LocalCluster ({workers})"
    if not args.quiet:
        print(f"vtap sweep: {sweep.name}{' (full)' if sweep.full else ''}: {len(points)} point(s), "
              f"{len(points) - len(todo)} already done, on {where}; output {out}", file=sys.stderr)
    bar = StatusProgress(len(points), disable=args.quiet, unit="point", desc=f"sweep {sweep.name}",
                         prefix="vtap sweep", label="", repeat_s=STATUS_REPEAT_S)
    with bar:
        outcome = run_sweep(sweep, out, scheduler=args.scheduler, workers=args.workers,
                            threads_per_point=args.threads_per_point, planned=planned,
                            progress=lambda p: bar.update(p.done + p.failed, p.total, _status(p),
                                                          done_text=f"{p.done}/{p.total}"))
    if outcome.rows:
        tables = results_table.write(outcome.rows, out, sweep.collect)
        groups = aggregate.settings(outcome.rows)
        summary = aggregate.write_summary(groups, out)
        figures = plots.write_plots(groups, out, _blend_labels(planned.base_yaml))
        print(f"vtap sweep: {sweep.name}: {len(outcome.rows)}/{len(points)} point(s) finished "
              f"({outcome.skipped} from earlier runs)")
        _print_summary(groups)
        print(f"  table: {tables['parquet']}, {tables['csv']}; per setting: {summary}")
        for f in figures:
            print(f"  plot: {f}")
    if outcome.failed:
        (out / "failed.json").write_text(json.dumps(outcome.failed, indent=1))
        for pid, err in outcome.failed.items():
            print(f"vtap sweep: point {pid} failed: {err}", file=sys.stderr)
        print(f"vtap sweep: {len(outcome.failed)} point(s) failed (listed in {out / 'failed.json'}); run the same "
              "command again to retry them", file=sys.stderr)
        return 1
    (out / "failed.json").unlink(missing_ok=True)
    return 0


COMMAND = Command("sweep", "Experiment sweep (blends, seeds, tap intensity, hourglass clogging) on Dask distributed: "
                           "resumable, one table and plots.", add_arguments, run)
