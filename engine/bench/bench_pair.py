"""How much two cores of this machine give: one 1-thread run alone, two 1-thread runs at once, one 2-thread run.

    .venv/bin/python engine/bench/bench_pair.py [--bed build/bench-cache/mono_50000.vtap] [--steps 500] [--rounds 3]

Two independent processes share nothing but the machine (caches, memory bandwidth, the host's other tenants), so
their combined rate over one run's rate alone is the most any code can get from two threads here: the ceiling to
hold a 2-thread scaling figure against (issue 7 asks >= 1.7x on P1 at 5e4). Each round runs the three in turn, in
fresh processes (bench_ab.measure: 20 warm-up steps, rebuild_fraction 0.1); medians over the rounds, because this
machine's speed drifts by 10-30 % within minutes.
"""

from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent


def start(bed: str, threads: int, steps: int) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, str(HERE / "bench_ab.py"), "--variant", "x=y", "--_one", bed, "{}",
                             str(threads), str(steps)], stdout=subprocess.PIPE, text=True)


def ns_of(proc: subprocess.Popen) -> float:
    out, _ = proc.communicate()
    if proc.returncode != 0:
        raise SystemExit(f"a measuring process failed (exit {proc.returncode})")
    return float(json.loads(out.strip().splitlines()[-1])["ns"])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--bed", default="build/bench-cache/mono_50000.vtap", help="a cached bed (bench_engine.py)")
    ap.add_argument("--steps", type=int, default=500)
    ap.add_argument("--rounds", type=int, default=3)
    args = ap.parse_args()
    if not Path(args.bed).exists():
        raise SystemExit(f"--bed {args.bed}: no such checkpoint (bench_engine.py --pour-only builds the cache)")
    ceilings, scalings = [], []
    for r in range(1, args.rounds + 1):
        solo = ns_of(start(args.bed, 1, args.steps))
        a, b = start(args.bed, 1, args.steps), start(args.bed, 1, args.steps)
        pair = (ns_of(a), ns_of(b))
        two = ns_of(start(args.bed, 2, args.steps))
        ceiling = solo * (1.0 / pair[0] + 1.0 / pair[1])  # the pair's combined rate over the solo rate
        ceilings.append(ceiling)
        scalings.append(solo / two)
        print(f"round {r}: 1 thread alone {solo:6.1f} ns per particle-step; two 1-thread runs at once {pair[0]:6.1f} "
              f"and {pair[1]:6.1f} (together {ceiling:.2f}x one alone); one 2-thread run {two:6.1f} "
              f"({solo / two:.2f}x)", flush=True)
    print(f"median: two independent runs {statistics.median(ceilings):.2f}x one alone (the machine's ceiling), "
          f"one 2-thread run {statistics.median(scalings):.2f}x")


if __name__ == "__main__":
    main()
