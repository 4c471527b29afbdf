"""The demo that exists before the node set does: pour a small bed with the engine and read its packing.

Grains of 2 ± 0.2 mm (glass-like, softened so that a 2-core machine finishes in about a minute) are placed without
overlap in a tall column inside a 24 mm cylinder (D/d = 12), fall under gravity and settle; then the bed is read
like a graduated cylinder (free-surface level, apparent density) and measured exactly (bulk and per-layer packing).
"""
import sys
import time

import numpy as np
from tqdm import tqdm

CYLINDER_RADIUS_M = 0.012
CYLINDER_HEIGHT_M = 0.12
GRAIN_DENSITY_KGPM3 = 2500.0
SETTLED_KINETIC_ENERGY_PER_GRAIN_J = 1e-10  # ~1e-4 of m g d for a 2 mm grain: nothing visibly moves any more
SETTLED_MAX_SPEED_MPS = 0.005               # and no single grain still bouncing (a mean can hide one)
SETTLED_CHECKS_IN_A_ROW = 3                 # the bed passes through quiet instants while the pour still goes on
MAX_POUR_TIME_S = 3.0
BATCH_STEPS = 500


def run_small_pour(grains: int, seed: int) -> int:
    import vtap_engine as ve
    from vtap_engine import insertion, measure, psd

    world = ve.World(contact_model="hertz_mindlin", gravity_mps2=(0.0, 0.0, -9.81), seed=seed, threads=0)
    glass = world.add_material(density_kgpm3=GRAIN_DENSITY_KGPM3, youngs_modulus_pa=5e7, poisson_ratio=0.3,
                               restitution=0.5, friction=0.5)
    world.add_cylinder(radius_m=CYLINDER_RADIUS_M, z_bottom_m=0.0, height_m=CYLINDER_HEIGHT_M, closed_bottom=True,
                       material=glass)
    distribution = psd.NormalTruncated(mean_m=2e-3, std_m=0.2e-3, min_m=1.6e-3, max_m=2.4e-3)
    diameters = distribution.sample_diameters_m(count=grains, seed=seed)
    column_height_m = insertion.region_height_for(diameters / 2, radius_m=CYLINDER_RADIUS_M, packing_fraction=0.25)
    if column_height_m > CYLINDER_HEIGHT_M:
        most = int(grains * CYLINDER_HEIGHT_M / column_height_m)
        raise SystemExit(f"--grains {grains}: the pour column would be {column_height_m:.3f} m, taller than the "
                         f"{CYLINDER_HEIGHT_M} m cylinder; allowed: up to about {most}")
    column = insertion.CylinderRegion(CYLINDER_RADIUS_M, 0.0, column_height_m)
    positions = insertion.place_without_overlap(diameters / 2, column, seed=seed)
    world.add_spheres(positions, diameters / 2, material=glass)
    world.dt_s = world.critical_dt_s()  # the largest accepted step: restitution still within 1 % there
    print(f"vtap demo: pouring {grains} grains of 2 ± 0.2 mm into a {2 * CYLINDER_RADIUS_M * 1e3:.0f} mm cylinder "
          f"(dt = {world.dt_s:.2e} s)")

    started = time.perf_counter()
    quiet_checks = 0
    bar_format = "{l_bar}{bar}| {n:.2f}/{total:.1f} sim s {postfix}"
    # In a log (no terminal) a status line every 10 s instead of a redrawn bar.
    interval_s = 0.5 if sys.stderr.isatty() else 10.0
    with tqdm(total=MAX_POUR_TIME_S, unit="sim s", bar_format=bar_format, mininterval=interval_s) as bar:
        while world.time_s < MAX_POUR_TIME_S:
            world.step(BATCH_STEPS)
            ke_per_grain = world.kinetic_energy_j() / grains
            bar.set_postfix_str(f"KE/grain {ke_per_grain:.1e} J, max speed {world.max_speed_mps():.3f} m/s",
                                refresh=False)
            bar.update(world.time_s - bar.n)
            quiet = ke_per_grain < SETTLED_KINETIC_ENERGY_PER_GRAIN_J and world.max_speed_mps() < SETTLED_MAX_SPEED_MPS
            quiet_checks = quiet_checks + 1 if quiet else 0
            if quiet_checks >= SETTLED_CHECKS_IN_A_ROW:
                break
    wall_s = time.perf_counter() - started
    settled = quiet_checks >= SETTLED_CHECKS_IN_A_ROW

    pos, radii = world.positions, world.radii
    mean_d = float(np.mean(2 * radii))
    level_m = measure.free_surface_level_m(pos, radii, CYLINDER_RADIUS_M)
    mass_kg = float(np.sum(world.masses))
    bulk = measure.bulk_packing_fraction(pos, radii, CYLINDER_RADIUS_M, wall_gap_m=2 * mean_d, bottom_gap_m=2 * mean_d,
                                         top_gap_m=2 * mean_d, free_surface_z_m=level_m)
    edges = np.arange(0.0, level_m + 2e-3, 2e-3)
    profile = world.packing_profile(edges, CYLINDER_RADIUS_M)
    stats = world.detector_stats()
    steps = world.step_count

    print(f"\n{'settled' if settled else 'NOT settled'} after {world.time_s:.3f} s of sim time "
          f"({steps} steps, {wall_s:.1f} s wall, {1e9 * wall_s / (steps * grains):.0f} ns per particle-step, "
          f"{stats['rebuilds']} triangulation rebuilds)")
    print(f"bed height (free surface)   {level_m * 1e3:8.2f} mm")
    apparent_kgpm3 = measure.apparent_density_kgpm3(mass_kg, CYLINDER_RADIUS_M, level_m)
    print(f"apparent (poured) density   {apparent_kgpm3:8.1f} kg/m³")
    print(f"bulk packing fraction       {bulk:8.4f}   (core of the bed, 2 d from wall, bottom and surface)")
    print(f"mean coordination number    {world.coordination_number():8.2f}")
    print("layer packing fraction (2 mm slabs, from the bottom):")
    for z0, z1, phi in zip(edges[:-1], edges[1:], profile, strict=True):
        print(f"  {z0 * 1e3:5.1f}–{z1 * 1e3:5.1f} mm  {phi:6.3f}  {'#' * int(round(phi * 50))}")
    return 0 if settled else 1
