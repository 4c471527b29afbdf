"""Two or more settings of the engine on cached beds, in alternating rounds (A B A B ...): ns per particle-step.

    .venv/bin/python engine/bench/bench_ab.py --variant wide=build/bench-cache/mono_50000.vtap \\
        --variant base=build/bench-cache/mono_50000.vtap:max_overlap_ratio=0.6 --threads 2 --steps 1000 --rounds 3

A variant is LABEL=CHECKPOINT[:ATTRIBUTE=VALUE,...]; the attributes are World properties set after loading (e.g.
max_overlap_ratio=0.6 leaves equal spheres no provable wide budget, see contact_detector.hpp). Every run loads the
checkpoint in a fresh process, sets rebuild_fraction = 0.1 as bench_engine.py does, steps 20 warm-up steps and times
--steps steps. The machine is noisy: compare the medians of one run, never figures across runs.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import time


def parse_variant(text: str) -> tuple[str, str, dict]:
    label, _, rest = text.partition("=")
    path, _, attrs = rest.partition(":")
    if not label or not path:
        raise SystemExit(f"--variant {text!r}: expected LABEL=CHECKPOINT[:ATTRIBUTE=VALUE,...]")
    settings = {}
    for item in filter(None, attrs.split(",")):
        key, _, value = item.partition("=")
        settings[key] = float(value)
    return label, path, settings


def measure(path: str, settings: dict, threads: int, steps: int) -> dict:
    import vtap_engine as ve

    w = ve.World.load(path)
    w.threads = threads
    w.rebuild_fraction = 0.1
    for key, value in settings.items():
        setattr(w, key, value)
    w.step(20)
    s0 = w.detector_stats()
    t0 = time.perf_counter()
    w.step(steps)
    wall = time.perf_counter() - t0
    s1 = w.detector_stats()
    return dict(ns=wall / steps / w.n_particles * 1e9, rebuilds=s1["rebuilds"] - s0["rebuilds"],
                wide=s1["wide_builds"] - s0["wide_builds"], candidates_per_grain=s1["candidates_per_grain"])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--variant", action="append", required=True, help="LABEL=CHECKPOINT[:ATTRIBUTE=VALUE,...]")
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--steps", type=int, default=1000)
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--_one", nargs=4, help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args._one:
        path, settings, threads, steps = args._one
        print(json.dumps(measure(path, json.loads(settings), int(threads), int(steps))))
        return
    variants = [parse_variant(v) for v in args.variant]
    results = {label: [] for label, _, _ in variants}
    for r in range(args.rounds):
        for label, path, settings in variants:
            out = subprocess.run([sys.executable, __file__, "--variant", "x=y", "--_one", path, json.dumps(settings),
                                  str(args.threads), str(args.steps)], capture_output=True, text=True, check=True)
            d = json.loads(out.stdout.strip().splitlines()[-1])
            results[label].append(d)
            print(f"round {r} {label:>12} threads={args.threads}: {d['ns']:7.1f} ns per particle-step, "
                  f"{d['rebuilds']} rebuilds ({d['wide']} wide), {d['candidates_per_grain']:.2f} candidates per "
                  f"grain, load {os.getloadavg()[0]:.1f}", flush=True)
    first = statistics.median(x["ns"] for x in results[variants[0][0]])
    for label, runs in results.items():
        med = statistics.median(x["ns"] for x in runs)
        print(f"median {label:>12}: {med:7.1f} ns per particle-step ({med / first:.2f} x {variants[0][0]})")


if __name__ == "__main__":
    main()
