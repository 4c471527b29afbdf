"""vtap_engine.measure: the Python API on known beds, and a Monte-Carlo cross-check of the exact volumes."""

import math

import numpy as np
import pytest

from vtap_engine import measure


def cubic_bed(r, radius_m, layers):
    """Simple cubic lattice of touching spheres on z = 0, centres within radius_m - r of the axis."""
    half = int(radius_m / (2 * r)) + 1
    idx = np.arange(-half, half + 1) * 2 * r
    x, y = np.meshgrid(idx, idx)
    keep = np.hypot(x, y) <= radius_m - r
    xy = np.column_stack([x[keep], y[keep]])
    xyz = np.vstack([np.column_stack([xy, np.full(len(xy), r + 2 * r * k)]) for k in range(layers)])
    return xyz, np.full(len(xyz), r)


def test_sphere_cylinder_slab_volume_matches_monte_carlo():
    # Random spheres cut by the wall and by a slab; each volume estimated from 200k uniform points in the sphere's
    # bounding box. Tolerance: 4 sigma of the MC estimate (binomial: sigma = V_box sqrt(p (1 - p) / n)),
    # plus 1e-12 relative for the exact side.
    rng = np.random.default_rng(7)
    n = 200_000
    radius = 1.0
    for _ in range(12):
        r = rng.uniform(0.1, 1.5)
        d = rng.uniform(max(0.0, radius - r), radius + r)
        zc = rng.uniform(-0.5, 0.5)
        z0 = zc + rng.uniform(-1.1, 0.5) * r
        z1 = z0 + rng.uniform(0.3, 2.0) * r
        exact = measure.sphere_cylinder_slab_volume(d, 0.0, zc, r, radius, z0, z1)
        p = rng.uniform(-r, r, size=(n, 3))
        inside = ((p ** 2).sum(axis=1) <= r * r) & ((p[:, 0] + d) ** 2 + p[:, 1] ** 2 <= radius ** 2)
        inside &= (p[:, 2] + zc >= z0) & (p[:, 2] + zc <= z1)
        frac = inside.mean()
        box = (2 * r) ** 3
        sigma = box * math.sqrt(max(frac * (1 - frac), 1.0 / n) / n)
        assert abs(exact - box * frac) <= 4 * sigma + 1e-12 * exact, (r, d, zc, z0, z1)


def test_packing_profile_of_a_lattice():
    r, radius = 1e-3, 20e-3
    xyz, radii = cubic_bed(r, radius, 4)
    per_layer = len(radii) // 4
    edges = np.arange(5) * 2 * r
    volumes = measure.slab_solid_volumes_m3(xyz, radii, edges, radius)
    # Exact apart from rounding: every grain lies wholly in one slab.
    np.testing.assert_allclose(volumes, per_layer * 4 / 3 * math.pi * r ** 3, rtol=1e-13)
    phi = measure.packing_profile(xyz, radii, edges, radius)
    np.testing.assert_allclose(phi, volumes / (math.pi * radius ** 2 * 2 * r), rtol=1e-14)
    # An off-axis container sees the same bed shifted.
    shifted = xyz + np.array([0.3, -0.1, 0.0])
    np.testing.assert_allclose(measure.packing_profile(shifted, radii, edges, radius, axis_xy_m=(0.3, -0.1)), phi,
                               rtol=1e-12)


def test_free_surface_bulk_and_apparent_density():
    r, radius = 1e-3, 30e-3
    xyz, radii = cubic_bed(r, radius, 6)
    level = measure.free_surface_level_m(xyz, radii, radius, wall_exclusion_m=2 * r)
    assert level == pytest.approx(12 * r, abs=1e-12)  # flat lattice: top-layer centres + r, exactly
    bulk = measure.bulk_packing_fraction(xyz, radii, radius, wall_gap_m=4 * r, bottom_gap_m=2 * r, top_gap_m=2 * r,
                                         free_surface_z_m=level)
    assert bulk == pytest.approx(math.pi / 6, abs=0.015)  # simple cubic, up to the lattice cut by the region edge
    rho = measure.apparent_density_kgpm3(0.05, radius, level)
    assert rho == pytest.approx(0.05 / (math.pi * radius ** 2 * level), rel=1e-14)


def test_species_and_segregation_index():
    xyz = np.array([[0, 0, 1e-3], [2e-3, 0, 1e-3], [0, 3e-3, 5e-3]])
    radii = np.array([0.5e-3, 0.5e-3, 1.5e-3])
    species = [0, 0, 1]
    prof = measure.species_profiles(xyz, radii, species, [0, 3e-3, 8e-3], 0.01)
    assert prof.shape == (2, 2)
    assert prof[0, 0] == pytest.approx(2 * 4 / 3 * math.pi * (0.5e-3) ** 3, rel=1e-12)
    assert prof[1, 0] == 0.0 and prof[0, 1] == 0.0
    heights = measure.species_mean_heights_m(xyz, radii, species)
    np.testing.assert_allclose(heights, [1e-3, 5e-3], rtol=1e-14)
    s = measure.segregation_index(xyz, radii, species, small_species=0, large_species=1)
    assert s == pytest.approx(2 * (5e-3 - 1e-3) / 6e-3, rel=1e-12)


def test_bad_arrays_raise_value_error_naming_the_argument():
    xyz, radii = cubic_bed(1e-3, 10e-3, 1)
    from vtap_engine import _core
    with pytest.raises(ValueError, match="positions_m"):
        _core.packing_profile(xyz[:, :2].copy(), radii, [0.0, 1.0], 0.01)
    with pytest.raises(ValueError, match="radii_m"):
        _core.packing_profile(xyz, radii[:-1].copy(), [0.0, 1.0], 0.01)
    with pytest.raises(ValueError, match="positions_m"):
        _core.packing_profile(xyz.astype(np.float32), radii, [0.0, 1.0], 0.01)
    with pytest.raises(ValueError, match="C-contiguous"):
        _core.packing_profile(np.asfortranarray(xyz), radii, [0.0, 1.0], 0.01)
    with pytest.raises(ValueError, match="z_edges_m"):
        measure.packing_profile(xyz, radii, [1.0, 0.0], 0.01)
    with pytest.raises(ValueError, match="species"):
        measure.species_profiles(xyz, radii, np.zeros(len(radii) + 1, dtype=int), [0, 1], 0.01)
    with pytest.raises(ValueError, match="top_gap_m|bulk region"):
        measure.bulk_packing_fraction(xyz, radii, 0.01, wall_gap_m=0, bottom_gap_m=0, top_gap_m=1.0,
                                      free_surface_z_m=2e-3)
