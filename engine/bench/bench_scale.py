"""Scale targets of issue 7: a 1e6-grain bed that steps, and a 1e7-grain regular triangulation within this machine.

    .venv/bin/python engine/bench/bench_scale.py step  [--grains 1000000] [--steps 100] [--threads 1]
    .venv/bin/python engine/bench/bench_scale.py build [--grains 10000000]
    make bench-scale            (both, at those sizes)

The bed is a DENSE JITTERED CUBIC LATTICE, not a poured random packing: pouring 1e6 grains is days of CPU here.
2 mm grains (E = 5e6 Pa, e = 0.5, mu = 0.5, as the other benches) sit on a cubic lattice whose spacing is 0.1 % below
one diameter, jittered by +-0.05 % of a radius, in a box of five planes, under gravity: ~6 touching neighbours per
grain (a random dense bed has ~4.7-6), ~3 candidate pairs per grain after the gap filter (a poured bed has ~3.6).
Grains are numbered along a Morton curve, as vtap's insertion numbers them.

step:  builds the bed, steps 20 warm-up steps (the first triangulation build and force evaluation), then --steps
       measured steps: ns per particle-step, the build time, RSS per grain (the process's RSS delta over a bare
       interpreter with vtap_engine imported, divided by N).
build: adds the grains and runs ONE step, which builds the regular triangulation (CGAL, weights r^2) and extracts the
       candidate pairs: reports the build and extraction times from detector_stats() and the peak RSS of the process.
Both print a status line while building and stepping (a 1e7 build takes minutes).
"""
from __future__ import annotations

import argparse
import json
import os
import resource
import sys
import time

import numpy as np
from bench_engine import rss_bytes

RADIUS_M = 1e-3
MATERIAL = dict(density_kgpm3=2500.0, youngs_modulus_pa=5e6, poisson_ratio=0.3, restitution=0.5, friction=0.5)
SPACING_M = 2.0 * RADIUS_M * (1.0 - 1e-3)   # neighbours overlap by 0.1 % of a diameter: touching from step 0
JITTER_M = 5e-4 * RADIUS_M


def peak_rss_bytes() -> int:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024


def lattice_bed(n: int, threads: int, seed: int = 11):
    """The world: n grains on the jittered cubic lattice (a square column, side^2 x height), box walls, gravity."""
    import vtap_engine as ve
    from vtap_engine import insertion

    side = max(1, int(round((n / 2) ** (1 / 3))))  # a column twice as tall as wide
    layers = -(-n // (side * side))
    idx = np.stack(np.meshgrid(np.arange(side), np.arange(side), np.arange(layers), indexing="ij"), -1)
    idx = idx.reshape(-1, 3)[:n]
    rng = np.random.default_rng(seed)
    xyz = (idx + 0.5) * SPACING_M + rng.uniform(-JITTER_M, JITTER_M, (n, 3))
    xyz[:, 2] += RADIUS_M - 0.5 * SPACING_M  # bottom layer on the floor
    xyz = xyz[insertion.spatial_order(xyz)]
    w = ve.World(contact_model="hertz_mindlin", gravity_mps2=(0, 0, -9.81), seed=seed, threads=threads)
    m = w.add_material(**MATERIAL)
    width = side * SPACING_M
    w.add_plane(point_m=(0, 0, 0), normal=(0, 0, 1), material=m)
    for point, normal in (((0, 0, 0), (1, 0, 0)), ((width, 0, 0), (-1, 0, 0)),
                          ((0, 0, 0), (0, 1, 0)), ((0, width, 0), (0, -1, 0))):
        w.add_plane(point_m=point, normal=normal, material=m)
    w.add_spheres(xyz, np.full(n, RADIUS_M), material=m)
    w.dt_s = w.critical_dt_s()
    return w


def step_bench(n: int, steps: int, threads: int) -> dict:
    import vtap_engine  # noqa: F401  (imported before the baseline, so its own memory is not counted)

    base = rss_bytes()
    t0 = time.perf_counter()
    w = lattice_bed(n, threads)
    setup_s = time.perf_counter() - t0
    print(f"  {n} grains placed in {setup_s:.1f} s; warm-up (first build) ...", flush=True)
    t0 = time.perf_counter()
    w.step(20)
    warmup_s = time.perf_counter() - t0
    s0 = w.detector_stats()
    print(f"  warm-up {warmup_s:.1f} s (build {s0['build_s']:.2f} s); stepping {steps} ...", flush=True)
    done, wall, chunk = 0, 0.0, max(1, steps // 10)
    while done < steps:
        k = min(chunk, steps - done)
        t0 = time.perf_counter()
        w.step(k)
        wall += time.perf_counter() - t0
        done += k
        print(f"    {done}/{steps} steps, {wall / (done * n) * 1e9:.0f} ns per particle-step so far", flush=True)
    s1 = w.detector_stats()
    return dict(mode="step", n=n, threads=threads, steps=steps, ns_per_particle_step=wall / (steps * n) * 1e9,
                first_build_s=s0["build_s"], first_extract_s=s0["extract_s"],
                rebuilds_measured=s1["rebuilds"] - s0["rebuilds"], contacts_per_grain=w.coordination_number(),
                candidates_per_grain=s1["candidates_per_grain"], bytes_per_grain=(rss_bytes() - base) / n,
                peak_rss_gib=peak_rss_bytes() / 2**30, dt_s=w.dt_s)


def build_bench(n: int) -> dict:
    import vtap_engine  # noqa: F401

    base = rss_bytes()
    t0 = time.perf_counter()
    w = lattice_bed(n, threads=1)
    setup_s = time.perf_counter() - t0
    grains_rss = rss_bytes() - base
    print(f"  {n} grains placed in {setup_s:.1f} s ({grains_rss / n:.0f} B per grain); building the regular "
          "triangulation (one step) ...", flush=True)
    t0 = time.perf_counter()
    w.step(1)
    step_s = time.perf_counter() - t0
    s = w.detector_stats()
    return dict(mode="build", n=n, build_s=s["build_s"], extract_s=s["extract_s"], first_step_s=step_s,
                hidden=s["hidden_last_build"], candidates_per_grain=s["candidates_per_grain"],
                grains_bytes_per_grain=grains_rss / n, peak_rss_gib=peak_rss_bytes() / 2**30,
                rss_after_gib=rss_bytes() / 2**30)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("mode", choices=["step", "build"])
    ap.add_argument("--grains", type=int, default=None, help="default: 1e6 (step), 1e7 (build)")
    ap.add_argument("--steps", type=int, default=100)
    ap.add_argument("--threads", type=int, default=1)
    args = ap.parse_args()
    n = args.grains or (1_000_000 if args.mode == "step" else 10_000_000)
    if n < 1:
        ap.error(f"--grains = {n}; allowed: >= 1")
    result = step_bench(n, args.steps, args.threads) if args.mode == "step" else build_bench(n)
    result["load_average"] = os.getloadavg()[0]
    print(json.dumps(result))
    return 0


if __name__ == "__main__":
    sys.exit(main())
