"""Long rested tap curves: how far past the pharmacopoeia's scaled 40 taps the USP beds keep compacting, and whether
the two drops part (the measurements behind session 13's notes on compaction_law and random_close_packing).

Each scenario (a file in scenarios/, e.g. usp616_method2_scaled) is tapped TAPS times for every seed and read at rest
at READINGS counts spaced in log n (vtap_validate.checks.tap_runs.curve_schedule), headless through vtap validate's
run cache (runs side by side with --jobs). Prints each run's apparent and bulk packing at every reading, the
stretched exponential fitted to each, the interior's bond order at the end, and, for two scenarios with the same
seeds, the second minus the first at every common count; writes <out>/long_tap_curve.png.

    .venv/bin/python scripts/long_tap_curve.py usp616_method2_scaled usp616_method1_scaled --taps 400 --seeds 43 44

About 8 min (3 mm) and 20-30 min (14 mm) per 400-tap run on one thread here. Deterministic: a seed gives the same run.
"""
from __future__ import annotations

import argparse
import pathlib

import numpy as np

REPO = pathlib.Path(__file__).resolve().parent.parent


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("scenarios", nargs="+", help="scenario names in scenarios/ (without .yaml)")
    parser.add_argument("--taps", type=int, default=400, help="taps per run (default 400)")
    parser.add_argument("--seeds", type=int, nargs="+", default=[43], help="pour seeds (default 43)")
    parser.add_argument("--readings", type=int, default=24, help="rested readings spaced in log n (default 24)")
    parser.add_argument("--jobs", type=int, default=2, help="runs side by side (default 2)")
    parser.add_argument("--threads", type=int, default=2, help="threads of one run, shared by --jobs (default 2)")
    parser.add_argument("--cache", default="runs/long-curves", help="run cache directory (default runs/long-curves)")
    parser.add_argument("-o", "--out", default="runs/long-curves", help="where the plot goes")
    args = parser.parse_args()
    if args.taps < 2 or args.readings < 2:
        parser.error(f"--taps {args.taps} / --readings {args.readings}: allowed >= 2")

    import vtap_scenario
    from vtap_report.compaction_laws import fit_law
    from vtap_validate.checks import plotting
    from vtap_validate.checks.tap_runs import long_variant, rested_curve
    from vtap_validate.run_cache import RunCache, require_ok

    plan = [(name, seed, long_variant(vtap_scenario.load_file(REPO / "scenarios" / f"{name}.yaml"), seed, args.taps,
                                      args.readings)) for name in args.scenarios for seed in args.seeds]
    cache = RunCache(pathlib.Path(args.cache), threads=args.threads, jobs=args.jobs)
    records = [require_ok(r) for r in cache.run_many([s for _, _, s in plan])]
    fig, ax = plotting.figure()
    curves = {}
    for (name, seed, scenario), record in zip(plan, records, strict=True):
        print(f"\n{scenario.name} ({record['wall_time_s']:.0f} s); interior at the end: {record['end_structure']}")
        for key in ("packing_fraction", "bulk_packing_fraction"):
            n, phi = rested_curve(record, key)
            fit = fit_law("stretched_exp", n, phi)
            print(f"  {key}: " + " ".join(f"{int(a)}:{b:.4f}" for a, b in zip(n, phi, strict=True)))
            print("    stretched exp.: " + (", ".join(f"{k} {v:.4g} +/- {fit.errors[k]:.2g}"
                                                    for k, v in fit.values.items()) if fit.ok else fit.message))
        n, phi = rested_curve(record)
        curves[(name, seed)] = (n, phi)
        ax.plot(n, phi, "o-", ms=3, lw=1, label=f"{name}, seed {seed}")
    if len(args.scenarios) == 2:
        first, second = args.scenarios
        for seed in args.seeds:
            (n1, p1), (n2, p2) = curves[(first, seed)], curves[(second, seed)]
            common = np.intersect1d(n1, n2)
            diff = [float(p2[n2 == c][0] - p1[n1 == c][0]) for c in common]
            print(f"\nseed {seed}: {second} minus {first}, apparent packing: "
                  + " ".join(f"{int(c)}:{d:+.4f}" for c, d in zip(common, diff, strict=True)))
    plotting.tap_axes(ax, "apparent packing fraction (at rest)", f"Long rested tap curves ({args.taps} taps)")
    print(f"\nplot: {plotting.save(fig, pathlib.Path(args.out) / 'long_tap_curve.png')}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
