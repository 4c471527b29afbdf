"""Carry vtap validate's run cache over an engine change that provably leaves some runs' steps unchanged.

The cache keys every run by its scenario and the engine build (a digest of the engine's sources), so any engine
change makes every run again: days here. Some changes can be shown to leave a class of runs alone; for those, this
moves the records of that class (vtap_validate.run_cache.carry_to_this_engine) and the hourglass series
(vtap_hourglass.validation.carry_series) to this build's keys, after running the quickest of them again with this
build and finding every figure bit for bit. Each carried record and series says from which build, why, and which
runs were run again. The other records stay under the old build's key: their scenarios run again when asked for.

    .venv/bin/python scripts/carry_run_cache.py --from-engine 0.1.0+<digest> --unaffected <class>
        [--cache runs/validate-cache] [--scenarios scenarios] [--verify 3]

Classes (name: which runs, why the change named leaves them alone):
"""
import argparse
import pathlib
import sys

from vtap_hourglass.validation import carry_series
from vtap_validate.run_cache import carry_to_this_engine

# name -> (the runs it leaves alone, why). Add a class with the engine change it is for.
UNAFFECTED = {
    "no-grains-added-after-stepping": (
        lambda scenario: scenario.fill.stages.count == 1,
        "the engine change of commit 30e95d9 (World::add_sphere(s) extends the per-grain index of wall records): "
        "it acts "
        "only when grains are added to a world that has stepped with wall contacts; a pour from one column "
        "(fill.stages.count 1) adds its grains before the first step, and an hourglass fills and opens fresh "
        "worlds before they step"),
}

if __name__ == "__main__":
    parser = argparse.ArgumentParser(
        description=__doc__.splitlines()[0],
        epilog="; ".join(f"{name}: {why}" for name, (_, why) in UNAFFECTED.items()))
    parser.add_argument("--from-engine", required=True, help="the engine build the records were made by")
    parser.add_argument("--unaffected", required=True, choices=sorted(UNAFFECTED), help="which runs to carry")
    parser.add_argument("--cache", default="runs/validate-cache", help="the run cache directory")
    parser.add_argument("--scenarios", default="scenarios", help="the scenario directory")
    parser.add_argument("--verify", type=int, default=3, help="records run again first (default 3; series: 1)")
    args = parser.parse_args()
    keep, because = UNAFFECTED[args.unaffected]
    cache = pathlib.Path(args.cache)
    try:
        records = carry_to_this_engine(cache, args.from_engine, keep, because, verify=args.verify)
        series = carry_series(cache, pathlib.Path(args.scenarios), args.from_engine, because,
                              verify=min(1, args.verify))
    except RuntimeError as exc:
        print(f"carry_run_cache: {exc}", file=sys.stderr)
        sys.exit(1)
    for name in records["verified"] + series["verified"]:
        print(f"run again, the same bits: {name}")
    for name in records["left"]:
        print(f"left (runs again when asked for): {name}")
    for moved in series["carried"]:
        print(f"series {moved}")
    print(f"{len(records['carried'])} record(s) carried, {len(records['left'])} left; "
          f"{len(series['carried'])} hourglass series carried")
