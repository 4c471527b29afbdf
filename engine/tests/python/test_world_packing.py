"""A poured monodisperse bed: its bulk packing fraction, and the exact volume measurement against Monte Carlo.

Random packings of frictional equal spheres settle between random loose (~0.55-0.58 for mu ~ 0.5) and random
close packing (0.64): a poured bed away from the walls, floor and surface must read 0.57-0.63 (brief). A bed that
does not settle (wrong gravity / damping), grains that pass through each other (missed contacts, > 0.64) or
leave holes (spurious forces) fall outside this window.
"""

import math

import numpy as np
import pytest

import vtap_engine as ve
from vtap_engine import insertion, measure


def pour_bed(n_grains, diameter_m, cylinder_radius_m, seed=5, threads=0):
    w = ve.World(contact_model="hertz_mindlin", gravity_mps2=(0, 0, -9.81), seed=seed, threads=threads)
    m = w.add_material(density_kgpm3=2500.0, youngs_modulus_pa=1e7, poisson_ratio=0.3, restitution=0.5,
                       friction=0.5)
    w.add_cylinder(radius_m=cylinder_radius_m, z_bottom_m=0.0, height_m=0.3, closed_bottom=True, material=m)
    radii = np.full(n_grains, diameter_m / 2)
    height = insertion.region_height_for(radii, cylinder_radius_m, packing_fraction=0.3)
    xyz = insertion.place_without_overlap(radii, insertion.CylinderRegion(cylinder_radius_m, 0.0, height), seed=seed)
    w.add_spheres(xyz, radii, material=m)
    w.dt_s = w.critical_dt_s()
    grain_mass = float(w.masses[0])
    # settled: mean kinetic energy per grain below that of a grain moving at 1 mm/s
    w.settle(max_kinetic_energy_per_grain_j=0.5 * grain_mass * 1e-3**2, max_time_s=1.0, check_every_steps=2000)
    return w


def monte_carlo_fraction(xyz, radii, core_radius_m, z0, z1, n_points, seed):
    """Fraction of uniform random points of the region {rho <= core_radius, z0 <= z <= z1} inside any grain."""
    rng = np.random.default_rng(seed)
    rho = core_radius_m * np.sqrt(rng.uniform(0, 1, n_points))
    phi = rng.uniform(0, 2 * math.pi, n_points)
    pts = np.stack([rho * np.cos(phi), rho * np.sin(phi), rng.uniform(z0, z1, n_points)], axis=1)
    near = (xyz[:, 2] + radii > z0) & (xyz[:, 2] - radii < z1)
    c, r2 = xyz[near], radii[near] ** 2
    inside = 0
    for chunk in np.array_split(pts, max(1, n_points // 500)):
        d2 = ((chunk[:, None, :] - c[None, :, :]) ** 2).sum(-1)
        inside += int(np.any(d2 <= r2[None, :], axis=1).sum())
    p = inside / n_points
    return p, math.sqrt(p * (1 - p) / n_points)


def check_bed(w, cylinder_radius_m, diameter_m):
    xyz, radii = w.positions.copy(), w.radii.copy()
    surface = measure.free_surface_level_m(xyz, radii, cylinder_radius_m)
    wall_gap, bottom_gap, top_gap = 2 * diameter_m, 2 * diameter_m, 2 * diameter_m
    phi = measure.bulk_packing_fraction(xyz, radii, cylinder_radius_m, wall_gap_m=wall_gap, bottom_gap_m=bottom_gap,
                                        top_gap_m=top_gap, free_surface_z_m=surface)
    assert 0.57 <= phi <= 0.63, phi
    # The exact measurement vs Monte Carlo on the same region: within 3 sigma of the MC estimate (fails 0.3 % of
    # the time by chance for a correct measurement; the point set is seeded, so the outcome is fixed).
    p, sigma = monte_carlo_fraction(xyz, radii, cylinder_radius_m - wall_gap, bottom_gap, surface - top_gap,
                                    60_000, seed=11)
    assert abs(phi - p) <= 3 * sigma, (phi, p, sigma)
    # the World's own exact profile agrees with the measurement module on the same slab
    profile = w.packing_profile(np.array([bottom_gap, surface - top_gap]), cylinder_radius_m - wall_gap)
    assert profile[0] == pytest.approx(phi, rel=1e-9)
    return phi


def test_poured_monodisperse_bed_packing_fast():
    # 800 grains of 2 mm in a 20 mm-diameter cylinder: D/d = 10 (a bed ~18 mm tall, core ~10 mm)
    d, radius = 2e-3, 10e-3
    w = pour_bed(800, d, radius, threads=1)
    check_bed(w, radius, d)


@pytest.mark.slow
def test_poured_monodisperse_bed_packing_large():
    # 4000 grains of 2 mm in a 30 mm-diameter cylinder: D/d = 15
    d, radius = 2e-3, 15e-3
    w = pour_bed(4000, d, radius, threads=1)
    check_bed(w, radius, d)
