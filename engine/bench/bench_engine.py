"""Engine benchmark: settled dense beds, ns per particle-step, detector costs, memory per grain.

    .venv/bin/python engine/bench/bench_engine.py [--quick] [--steps N] [--cache DIR]

Beds (Hertz-Mindlin with history, e = 0.5, mu = 0.5, E = 5e6 Pa (trimodal 2e7), 2500 kg/m^3, closed cylinder):
  mono     2 mm grains; 1e4 grains in a 36 mm cylinder (the peers' P1), 1e5 in a 100 mm one (the paper's case 1);
           2e4-5e4 in the 36 mm cylinder are stacked copies of the settled 1e4 bed, settled again (P1 at 5e4)
  trimodal 35:5:1 diameters (21 / 3 / 0.6 mm) at 70:20:10 by mass (~98.5 % fines by count: 1e4 grains hold one
           coarse grain); the 1e4 bed is built size by size so that each fills the pores of the larger
           (place_trimodal) in a 28 mm cylinder (the solids would fill about one diameter at a packing fraction of
           0.65), then settled; so is the 3e4 bed (P2) in a 40 mm cylinder. Multiples of 1e4 from 1e5 (1e5: ten)
           are copies of the settled 1e4 bed in as many 28 mm cylinders side by side, 1 mm apart, in one world
           (one triangulation, one force loop: the engine's cost at that count), settled again. The copies move
           alike, so such a bed rebuilds as often as one copy. A single tri-modal bed of 1e5 grains does not
           settle in hours here: stacked in one cylinder, each copy's fines cascade around the coarse grain
           sticking out of the copy below (still rearranging after 0.05 s, 40 min of wall time); built size by
           size, the 1e4 bed's fines flow into the pores under the coarse grain for 0.3 s (3.2e5 steps) after
           their fill, which at 1e5 grains would be ~2 h here (not run).
--quick: only the 1e4 beds and fewer steps. Beds are poured once and cached (checkpoints) under build/bench-cache/;
pouring is the slow part (the trimodal bed's step, ~0.9 us, is set by the 0.6 mm fines). A pour saves its checkpoint
every --save-every-s of wall time, so an interrupted pour goes on with --resume. A settled bed is also written to
engine/bench/beds/<bed>.npz (centres and radii, ~25 bytes per grain; not the side-by-side copies, which re-settle
from their unit in a minute), which is committed: a fresh checkout builds its cache from those in a few minutes
(the grains at rest, re-settled for a few thousand steps as their friction springs build up again) instead of
pouring for hours.
Each measurement runs in a fresh subprocess so the RSS delta (after loading and stepping, minus a bare interpreter
with vtap_engine imported) is the world's own memory.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import subprocess
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
DEFAULT_CACHE = HERE.parent.parent / "build" / "bench-cache"
BEDS_DIR = HERE / "beds"

MATERIAL = dict(density_kgpm3=2500.0, youngs_modulus_pa=5e6, poisson_ratio=0.3, restitution=0.5, friction=0.5)
# A 21 mm grain resting on ~10 fines of 0.6 mm squeezes them by ~8 % of their radius at E = 5e6 Pa, at the
# blow-up guard: stiffer there (3 %).
YOUNGS_MODULUS_PA = {"mono": 5e6, "trimodal": 2e7}
# Random sequential addition reaches ~0.3 quickly (it jams near 0.38 for equal spheres).
INSERTION_PACKING_FRACTION = 0.3
# A falling 1e5 column rebuilds the triangulation every few steps at the default displacement budget (0.1 r), and
# each rebuild costs ~0.5 s: the pour is rebuild-bound. For EQUAL spheres a larger budget is provably safe: a pair
# closer than sqrt(2) x (the smallest distance between any two centres) is always a Delaunay (Gabriel) edge, because
# no third centre fits in the ball on its diameter. With overlaps <= delta, centres are >= 2r - delta apart, and a
# pair that can touch before the next build was < 2r + 2b apart at the build; so b < (sqrt(2)(2 - delta/r) - 2) r / 2
# = 0.273 r for delta = 0.2 r. Mixed sizes have no such bound (the trimodal pour keeps the engine's default).
MONO_POUR_MAX_OVERLAP_RATIO = 0.2
MONO_POUR_REBUILD_FRACTION = 0.27
ENGINE_DEFAULT_REBUILD_FRACTION = 0.1
# A 3 mm grain landing on 0.6 mm fines can squeeze one past the default guard (0.1 r) for a moment. The benchmark
# is about cost; the largest overlap of the settled bed is reported with it.
TRIMODAL_MAX_OVERLAP_RATIO = 0.5
# Simulated time a stage of place_trimodal (the coarse or the medium grains poured alone) may take to settle.
STAGE_MAX_TIME_S = 20.0
# P1 at 5e4 grains (the peers' problem: 36 mm cylinder): poured from random insertion the column would be ~0.8 m
# tall and its top would land at ~3 m/s, far past the overlap guard at E = 5e6 Pa. Such beds are built instead as
# copies of the 1e4 bed stacked 0.5 mm apart and settled again (each copy drops by about a grain diameter):
# mono 2e4-5e4 in the 36 mm cylinder. (Tri-modal beds were stacked so too until session 9: a copy's flat bottom
# lands on the coarse grain sticking out of the copy below, and its fines cascade around it for a long time; the
# ten-copy 1e5 bed was still rearranging after 0.05 s of simulated time, 40 min of wall time.)
STACK_UNIT_GRAINS = 10_000
STACKED_MONO_MAX_GRAINS = 50_000
STACK_GAP_M = 0.5e-3


# Tri-modal beds up to 3e4 (P2) are built at their own size in a cylinder that grows with them (3e4: 40 mm); from
# 1e5 they are copies of the 1e4 bed side by side (see the module docstring).
SIDE_BY_SIDE_MIN_GRAINS = 100_000
SIDE_BY_SIDE_GAP_M = 1e-3


def is_stacked(kind: str, n: int) -> bool:
    return kind == "mono" and n > STACK_UNIT_GRAINS and n % STACK_UNIT_GRAINS == 0 and n <= STACKED_MONO_MAX_GRAINS


def is_side_by_side(kind: str, n: int) -> bool:
    return kind == "trimodal" and n >= SIDE_BY_SIDE_MIN_GRAINS and n % STACK_UNIT_GRAINS == 0


def cylinder_axes(kind: str, n: int) -> list[tuple[float, float]]:
    """(x, y) of each cylinder's axis: one at the origin, or the side-by-side copies on a square grid (rows of
    ceil(sqrt(copies)), SIDE_BY_SIDE_GAP_M between neighbouring walls), centred on the origin."""
    if not is_side_by_side(kind, n):
        return [(0.0, 0.0)]
    copies = n // STACK_UNIT_GRAINS
    cols = math.ceil(math.sqrt(copies))
    rows = math.ceil(copies / cols)
    pitch = 2.0 * bed_geometry(kind, n)[0] + SIDE_BY_SIDE_GAP_M
    return [((k % cols - (cols - 1) / 2) * pitch, (k // cols - (rows - 1) / 2) * pitch) for k in range(copies)]


def rss_bytes() -> int:
    """Resident set size after handing freed heap back to the system (malloc_trim): without it the figure holds
    whatever the allocator kept from loading the checkpoint and from earlier builds (the same 1e4 bed read 1.75-1.97
    kB per grain in two runs, 0.63 kB trimmed)."""
    import ctypes

    ctypes.CDLL("libc.so.6").malloc_trim(0)
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")


def bed_geometry(kind: str, n: int) -> tuple[float, object]:
    """(cylinder radius, psd spec) for a bed of n grains."""
    from vtap_engine import psd

    if is_stacked(kind, n) or is_side_by_side(kind, n):
        return bed_geometry(kind, STACK_UNIT_GRAINS)
    if kind == "mono":
        spec = psd.Multimodal(diameters_m=[2e-3], mass_fractions=[1.0])
        radius = 0.018 if n <= 20000 else 0.050
        return radius, spec
    spec = psd.Multimodal(diameters_m=[21e-3, 3e-3, 0.6e-3], mass_fractions=[70, 20, 10])
    # solid volume of n grains, bed about one diameter tall at a packing fraction of ~0.65
    solid = n * math.pi / 6 * spec.moment(3)
    radius = (solid / (0.65 * 2 * math.pi)) ** (1 / 3)
    return max(radius, 2.5e-3), spec


def empty_bed(kind: str, radius: float, threads: int, axes=((0.0, 0.0),)):
    """(World, material id): the bench's material for `kind` and its closed cylinders (one per axis), no grains."""
    import vtap_engine as ve

    w = ve.World(contact_model="hertz_mindlin", seed=7, threads=threads)
    m = w.add_material(**dict(MATERIAL, youngs_modulus_pa=YOUNGS_MODULUS_PA[kind]))
    for x, y in axes:
        w.add_cylinder(radius_m=radius, z_bottom_m=0.0, height_m=1.0, closed_bottom=True, material=m, axis_x_m=x,
                       axis_y_m=y)
    return w, m


def new_bed(kind: str, n: int, threads: int = 1):
    """The unpoured bed: n grains placed without overlap in a loose column in the cylinder (seeded)."""
    from vtap_engine import insertion

    radius, spec = bed_geometry(kind, n)
    w, m = empty_bed(kind, radius, threads)
    radii = 0.5 * spec.sample_diameters_m(count=n, seed=3)
    if kind == "trimodal":
        place_trimodal(w, m, radii, radius)
    else:
        height = insertion.region_height_for(radii, radius, packing_fraction=INSERTION_PACKING_FRACTION)
        xyz = insertion.place_without_overlap(radii, insertion.CylinderRegion(radius, 0.0, height), seed=4)
        w.add_spheres(xyz[insertion.spatial_order(xyz)], radii, material=m)
        w.dt_s = w.critical_dt_s()
    # The top of a 1e5-grain column falls ~0.1 m and lands at ~1.4 m/s: at E = 5e6 Pa a 2 mm grain then
    # overlaps ~0.12 r for a moment (the 1e5 pour stopped at the default 0.1 r guard at t = 0.13 s); mono pours
    # set 0.2 below (MONO_POUR_MAX_OVERLAP_RATIO, tied to their rebuild budget).
    if kind == "trimodal":
        w.max_overlap_ratio = TRIMODAL_MAX_OVERLAP_RATIO
    return w


def place_trimodal(w, material: int, radii, cylinder_radius_m: float) -> None:
    """The blend built as its sizes fill each other's pores: the coarse grains poured alone onto the base (a 21 mm
    grain, 43 000 fines' mass, landing on soft fines would squeeze them past half their radius); then the medium
    grains placed without overlap around and above them from the base up and poured (their step is 5x the fines');
    then the fines placed on a jittered lattice in the pores that leaves, from the base up
    (insertion.fill_from_below), so that they settle by a small compaction. (Rained in from above, or placed by
    random insertion, whose packing jams near 0.38, the fines trickled down into the pores under the coarse grains'
    overhang for 0.5-1 s of simulated time, ~1e6 steps; filled so, the 1e4 bed's fines still flow into the wedges
    next to the coarse grain and the wall for 0.3 s.) Numbered along a Morton curve at the end."""
    import numpy as np
    from vtap_engine import insertion

    sizes = np.unique(radii)[::-1]
    coarse, medium, fine = (radii[radii == s] for s in sizes)

    def pour_alone(rest, seed: int, packing_fraction: float = INSERTION_PACKING_FRACTION) -> None:
        """Add these grains from the base up around the grains in place (those that would overlap one go on top of
        the column) and settle them with the grains in place."""
        centres, placed_r = np.array(w.positions).reshape(-1, 3), np.array(w.radii)
        height = insertion.region_height_for(rest, cylinder_radius_m, packing_fraction=packing_fraction)
        xyz = insertion.place_without_overlap(rest, insertion.CylinderRegion(cylinder_radius_m, 0.0, height),
                                              seed=seed)
        if len(placed_r):
            gaps = np.linalg.norm(xyz[:, None, :] - centres[None, :, :], axis=2) - placed_r[None, :] - rest[:, None]
            inside = (gaps < 0.0).any(axis=1)
            top = max(float(np.max(xyz[~inside, 2] + rest[~inside], initial=0.0)),
                      float(np.max(centres[:, 2] + placed_r)))
            again = rest[inside]
            if len(again):
                extra = insertion.region_height_for(again, cylinder_radius_m,
                                                    packing_fraction=INSERTION_PACKING_FRACTION)
                xyz[inside] = insertion.place_without_overlap(
                    again, insertion.CylinderRegion(cylinder_radius_m, top, top + extra), seed=seed + 1)
        w.add_spheres(xyz, rest, material=material)
        w.dt_s = w.critical_dt_s()
        threshold = 0.5 * float(w.masses.mean()) * 1e-3**2  # the mean grain at 1 mm/s
        quiet, start = 0, w.time_s
        while quiet < 3:  # three checks in a row: one check can catch a bouncing grain at the top of its flight
            w.step(500)
            quiet = quiet + 1 if translational_kinetic_energy_j(w) / w.n_particles < threshold else 0
            # (the 3e4 bed's coarse and medium stages took 3.7 s of simulated time together)
            if w.time_s - start > STAGE_MAX_TIME_S:
                raise RuntimeError(f"place_trimodal: the {len(rest)} grains of {2e3 * rest[0]:g} mm did not settle "
                                   f"within {STAGE_MAX_TIME_S} s of simulated time")

    # 21 mm grains in a cylinder two of them wide jam random insertion well below 0.3 (3e4: 7 grains, 40 mm); a
    # lone one keeps the 0.3 band the committed 1e4 bed was built with
    pour_alone(coarse, seed=4, packing_fraction=0.1 if len(coarse) > 1 else INSERTION_PACKING_FRACTION)
    pour_alone(medium, seed=6)
    skeleton_top = float(np.max(np.asarray(w.positions)[:, 2] + w.radii))
    xyz = insertion.fill_from_below(float(fine[0]), len(fine),
                                    insertion.CylinderRegion(cylinder_radius_m, 0.0, skeleton_top + 0.1),
                                    np.array(w.positions), np.array(w.radii), seed=8)
    w.add_spheres(xyz, fine, material=material)
    w.sort_spatially()
    w.dt_s = w.critical_dt_s()


def copied_bed(kind: str, n: int, unit_path: Path, threads: int = 1):
    """n / STACK_UNIT_GRAINS copies of the settled unit bed, at rest: stacked in the same cylinder (is_stacked, see
    STACK_*), or each in its own cylinder side by side (is_side_by_side, cylinder_axes). Each copy keeps the unit's
    (Morton) numbering; copies are added in turn (stacked: bottom to top)."""
    import numpy as np
    import vtap_engine as ve

    unit = ve.World.load(str(unit_path))
    xyz, radii = np.array(unit.positions), np.array(unit.radii)
    radius, _ = bed_geometry(kind, n)
    axes = cylinder_axes(kind, n)
    if is_side_by_side(kind, n):
        offsets = [(x, y, 0.0) for x, y in axes]
    else:
        copy_height = float(np.max(xyz[:, 2] + radii) - np.min(xyz[:, 2] - radii)) + STACK_GAP_M
        offsets = [(0.0, 0.0, k * copy_height) for k in range(n // STACK_UNIT_GRAINS)]
    w, m = empty_bed(kind, radius, threads, axes)
    for offset in offsets:
        w.add_spheres(xyz + np.array(offset), radii, material=m)
    w.max_overlap_ratio = unit.max_overlap_ratio
    w.dt_s = unit.dt_s
    return w


def write_bed_file(w, kind: str, n: int, path: Path) -> None:
    """The settled bed's grains (centres and radii, float64, in the engine's numbering) to path (.npz)."""
    import numpy as np

    path.parent.mkdir(parents=True, exist_ok=True)
    np.savez_compressed(path, positions_m=np.asarray(w.positions), radii_m=np.asarray(w.radii),
                        about=np.array(json.dumps(dict(kind=kind, n=n, sim_time_s=w.time_s, dt_s=w.dt_s))))
    print(f"  wrote {path} ({path.stat().st_size / 1e6:.1f} MB)", flush=True)


def bed_from_file(kind: str, n: int, path: Path, threads: int):
    """The bench world of a committed bed file: its grains at rest in the bed's cylinder (the friction springs
    build up again in the first steps; pour() re-settles it)."""
    import numpy as np

    with np.load(path) as data:
        xyz, radii = data["positions_m"], data["radii_m"]
    if xyz.shape != (n, 3) or radii.shape != (n,):
        raise ValueError(f"{path}: {xyz.shape[0]} grains; allowed: {n} ({kind}_{n})")
    radius, _ = bed_geometry(kind, n)
    w, m = empty_bed(kind, radius, threads, cylinder_axes(kind, n))
    w.add_spheres(xyz, radii, material=m)
    w.dt_s = w.critical_dt_s()
    if kind == "trimodal":
        w.max_overlap_ratio = TRIMODAL_MAX_OVERLAP_RATIO
    return w


def renumber_bed(path: Path) -> None:
    """Rewrite a cached bed with its grains numbered along a Morton curve (World.sort_spatially), as vtap's
    insertion numbers them; beds poured before that, or mixed by a long pour, have touching grains far apart in
    memory (the 1e5 mono bed: median |i - j| 31 108), which slows the step and makes two threads take the
    all-slots schedule. The whole state moves with the grains (springs included): the bed stays settled."""
    import vtap_engine as ve

    w = ve.World.load(str(path))
    w.sort_spatially()
    w.save(str(path))
    print(f"  renumbered {path.name} along a Morton curve", flush=True)


def pour(kind: str, n: int, path: Path, budget_s: float, threads: int, save_every_s: float) -> None:
    """Pour (or, if a cached unsettled bed exists, keep settling it; or, if a committed bed file exists, settle
    that) for at most budget_s of wall time. Settled: the translational kinetic energy per grain is below that of
    the mean grain at 1 mm/s at two checks in a row, 2000 steps apart."""
    import vtap_engine as ve

    radius, _ = bed_geometry(kind, n)
    committed = BEDS_DIR / f"{kind}_{n}.npz"
    if path.exists():
        w = ve.World.load(str(path))
        w.threads = threads
    elif committed.exists():
        print(f"  from {committed}", flush=True)
        w = bed_from_file(kind, n, committed, threads)
    elif is_stacked(kind, n) or is_side_by_side(kind, n):
        unit_path = path.with_name(f"{kind}_{STACK_UNIT_GRAINS}.vtap")
        if not unit_path.exists():
            print(f"  copies of the {kind} {STACK_UNIT_GRAINS} bed: that bed first ...", flush=True)
            pour(kind, STACK_UNIT_GRAINS, unit_path, budget_s, threads, save_every_s)
        w = copied_bed(kind, n, unit_path, threads)
    else:
        w = new_bed(kind, n, threads)
    if kind == "mono":
        w.max_overlap_ratio = MONO_POUR_MAX_OVERLAP_RATIO
        w.rebuild_fraction = MONO_POUR_REBUILD_FRACTION
    grain_ke = 0.5 * float(w.masses.mean()) * 1e-3**2  # mean grain at 1 mm/s
    t0 = time.time()
    settled = False
    quiet = 0
    last_status = last_save = t0

    def save() -> None:
        path.parent.mkdir(parents=True, exist_ok=True)
        w.save(str(path))
        meta = dict(kind=kind, n=n, settled=settled, sim_time_s=w.time_s, wall_s=time.time() - t0, dt_s=w.dt_s,
                    cylinder_radius_m=radius, max_overlap_ratio=max_overlap_ratio(w),
                    grains_per_diameter=grains_per_diameter(w))
        path.with_suffix(".json").write_text(json.dumps(meta))

    while time.time() - t0 < budget_s:
        w.step(2000)
        ke_per_grain = translational_kinetic_energy_j(w) / w.n_particles
        quiet = quiet + 1 if ke_per_grain < grain_ke else 0
        if quiet == 2:
            settled = True
            w.sort_spatially()  # the pour mixed the insertion's numbering (see renumber_bed)
            if not committed.exists() and not is_side_by_side(kind, n):  # copies of the unit re-settle in a minute
                write_bed_file(w, kind, n, committed)
            break
        if time.time() - last_save > save_every_s:
            last_save = time.time()
            save()
        if time.time() - last_status > 60.0:  # a pour of 1e5 grains takes tens of minutes: show it moves
            last_status = time.time()
            print(f"    t = {w.time_s:.3f} s simulated, {last_status - t0:.0f} s wall, kinetic energy per grain "
                  f"{ke_per_grain / grain_ke:.3g} x the settle threshold, max speed {w.max_speed_mps():.3g} m/s",
                  flush=True)
    save()
    print(f"  poured {kind} {n}: settled={settled} after {w.time_s:.3f} s simulated, {time.time() - t0:.0f} s wall",
          flush=True)


def translational_kinetic_energy_j(w) -> float:
    """The settle test's energy: translation only. Without rolling or twisting resistance (the peers' decks have
    none) a fine spun up by its landing can keep spinning in place about its contact normals: at 0.97 s six fines of
    the trimodal 1e4 bed spun at 400-1000 rad/s and held 87 % of its kinetic energy while every centre was at rest
    (translational energy 0.28 x the threshold). A spin moves no centre and triggers no rebuild."""
    import numpy as np

    v = np.asarray(w.velocities)
    return 0.5 * float(np.dot(np.asarray(w.masses), np.einsum("ij,ij->i", v, v)))


def max_overlap_ratio(w) -> float:
    """Largest grain-grain overlap of the last force evaluation, as a fraction of the smaller radius."""
    import numpy as np

    c = w.contacts()
    if len(c["i"]) == 0:
        return 0.0
    r = w.radii
    return float(np.max(c["overlap_m"] / np.minimum(r[c["i"]], r[c["j"]])))


def grains_per_diameter(w) -> dict:
    """Realized count per diameter (sampling n grains by mass fractions rounds the rare coarse ones)."""
    import numpy as np

    d, count = np.unique(np.round(2.0 * w.radii, 9), return_counts=True)
    return {f"{1e3 * di:g} mm": int(ci) for di, ci in zip(d, count, strict=True)}


def bed_packing_fraction(positions_m, radii_m, cylinder_radius_m: float, axes=((0.0, 0.0),)) -> float:
    """Exact bulk packing fraction away from the wall, the base and the free surface (2 mean diameters each): the
    number vtap and the peers must agree on for the same bed. Side by side: the mean over the cylinders (each
    grain belongs to the nearest axis)."""
    import numpy as np
    from vtap_engine import measure as vm

    xyz, r = np.asarray(positions_m), np.asarray(radii_m)
    d = 2.0 * float(np.mean(r))
    centres = np.array([[x, y, 0.0] for x, y in axes])
    nearest = np.argmin(np.linalg.norm(xyz[:, None, :2] - centres[None, :, :2], axis=2), axis=1)
    return float(np.mean([vm.bulk_packing_fraction(xyz[nearest == k] - centres[k], r[nearest == k],
                                                   cylinder_radius_m, wall_gap_m=2 * d, bottom_gap_m=2 * d,
                                                   top_gap_m=2 * d) for k in range(len(centres))]))


def measure(path: str, threads: int, steps: int) -> dict:
    """Runs in a subprocess: load the bed, step, report."""
    import vtap_engine as ve

    meta = json.loads(Path(path).with_suffix(".json").read_text())
    base = rss_bytes()
    w = ve.World.load(path)
    w.threads = threads
    w.rebuild_fraction = ENGINE_DEFAULT_REBUILD_FRACTION  # measure the engine as users run it, not the pour's policy
    w.step(20)  # warm-up: first build, first force evaluation
    s0 = w.detector_stats()
    # A settled bed may not rebuild in the measured window: then report the warm-up's build (one full build of
    # the loaded bed), so that the triangulation cost is always measured.
    first_build_s, first_extract_s, first_rebuilds = s0["build_s"], s0["extract_s"], s0["rebuilds"]
    t0 = time.perf_counter()
    w.step(steps)
    wall = time.perf_counter() - t0
    s1 = w.detector_stats()
    rebuilds = s1["rebuilds"] - s0["rebuilds"]
    n = w.n_particles
    return dict(
        ns_per_particle_step=wall / (steps * n) * 1e9,
        build_s_per_rebuild=((s1["build_s"] - s0["build_s"]) / rebuilds if rebuilds
                             else first_build_s / max(first_rebuilds, 1)),
        extract_s_per_rebuild=((s1["extract_s"] - s0["extract_s"]) / rebuilds if rebuilds
                               else first_extract_s / max(first_rebuilds, 1)),
        rebuilds_per_1000=1000.0 * rebuilds / steps,
        bytes_per_particle=(rss_bytes() - base) / n,
        contacts_per_grain=w.coordination_number(),
        candidates_per_grain=s1["candidates_per_grain"],
        n=n, dt_s=w.dt_s, wall_s=wall,
        packing_fraction=bed_packing_fraction(w.positions, w.radii, meta["cylinder_radius_m"],
                                              cylinder_axes(meta["kind"], meta["n"])))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--quick", action="store_true", help="only the 1e4 beds, fewer steps")
    ap.add_argument("--steps", type=int, default=None, help="measured steps per run")
    ap.add_argument("--cache", type=Path, default=DEFAULT_CACHE)
    ap.add_argument("--pour-budget-s", type=float, default=None, help="wall-clock budget per bed pour")
    ap.add_argument("--kinds", default="mono,trimodal")
    ap.add_argument("--sizes", default=None, help="comma-separated grain counts (default 10000,100000; --quick 10000)")
    ap.add_argument("--pour-threads", type=int, default=1,
                    help="threads while pouring (default 1: safe on a shared machine; 0 = all cores)")
    ap.add_argument("--resume", action="store_true", help="keep settling cached beds that are not settled yet")
    ap.add_argument("--pour-only", action="store_true", help="only pour / settle the beds, measure nothing")
    ap.add_argument("--save-every-s", type=float, default=600.0, help="checkpoint a running pour this often (wall)")
    ap.add_argument("--omp-passive", action="store_true",
                    help="force OMP_WAIT_POLICY=PASSIVE (vtap_engine's default unless the variable is set; "
                         "run with OMP_WAIT_POLICY=ACTIVE to measure spinning threads)")
    ap.add_argument("--renumber", action="store_true",
                    help="rewrite the cached beds with Morton numbering (beds poured before insertion did it)")
    ap.add_argument("--_measure", nargs=3, help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args._measure:
        path, threads, steps = args._measure
        print(json.dumps(measure(path, int(threads), int(steps))))
        return

    sizes = ([int(x) for x in args.sizes.split(",")] if args.sizes
             else [10_000] if args.quick else [10_000, 100_000])
    steps = args.steps or (500 if args.quick else 2000)
    budget = args.pour_budget_s or (300.0 if args.quick else 3600.0)
    rows = []
    for kind in args.kinds.split(","):
        for n in sizes:
            path = args.cache / f"{kind}_{n}.vtap"
            meta_path = path.with_suffix(".json")
            if not path.exists() or (args.resume and not json.loads(meta_path.read_text())["settled"]):
                print(f"pouring {kind} bed of {n} grains (cached at {path}) ...", flush=True)
                pour(kind, n, path, budget, args.pour_threads, args.save_every_s)
            if args.renumber:
                renumber_bed(path)
            meta = json.loads(meta_path.read_text())
            if args.pour_only:
                continue
            for threads in (1, 2):
                env = dict(os.environ)
                if args.omp_passive:
                    env["OMP_WAIT_POLICY"] = "PASSIVE"
                out = subprocess.run([sys.executable, __file__, "--_measure", str(path), str(threads), str(steps)],
                                     capture_output=True, text=True, check=True, env=env)
                r = json.loads(out.stdout.strip().splitlines()[-1])
                r.update(kind=kind, threads=threads, settled=meta["settled"])
                rows.append(r)
                print(f"  {kind} {n} threads={threads}: {r['ns_per_particle_step']:.0f} ns/particle-step", flush=True)

    print()
    print(f"{'bed':<9} {'grains':>7} {'thr':>3} {'ns/p-step':>9} {'build ms':>9} {'extract ms':>10} "
          f"{'rebuild/1k':>10} {'B/grain':>8} {'Z':>5} {'cand/g':>6} {'dt s':>8} settled")
    for r in rows:
        print(f"{r['kind']:<9} {r['n']:>7} {r['threads']:>3} {r['ns_per_particle_step']:>9.0f} "
              f"{1e3 * r['build_s_per_rebuild']:>9.1f} {1e3 * r['extract_s_per_rebuild']:>10.1f} "
              f"{r['rebuilds_per_1000']:>10.1f} {r['bytes_per_particle']:>8.0f} {r['contacts_per_grain']:>5.2f} "
              f"{r['candidates_per_grain']:>6.2f} {r['dt_s']:>8.2g} {r['settled']}")
    print(f"({steps} measured steps per run after 20 warm-up steps; build / extract: mean per rebuild "
          "(the warm-up's first build when none happened while measuring); "
          "B/grain: RSS delta / N after malloc_trim; Z: contacts per grain; OMP_WAIT_POLICY="
          f"{'PASSIVE' if args.omp_passive else os.environ.get('OMP_WAIT_POLICY', 'PASSIVE (vtap_engine default)')}; "
          f"load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} CPUs)")


if __name__ == "__main__":
    main()
