"""vtap_engine.insertion: non-overlapping placement through the Python API."""

import numpy as np
import pytest

from vtap_engine import insertion, psd


def pair_gaps(xyz, radii):
    """All pairwise surface gaps (brute force, independent of the engine's hash grid)."""
    diff = xyz[:, None, :] - xyz[None, :, :]
    dist = np.sqrt((diff ** 2).sum(axis=-1))
    gaps = dist - radii[:, None] - radii[None, :]
    return gaps[np.triu_indices(len(radii), k=1)]


def test_cylinder_placement_no_overlap_inside_in_order():
    mix = psd.Multimodal(diameters_m=[2e-3, 0.5e-3], mass_fractions=[0.6, 0.4], relative_std=0.1)
    radii = mix.sample_diameters_m(count=1500, seed=1) / 2
    radius = 0.01
    height = insertion.region_height_for(radii, radius)
    region = insertion.CylinderRegion(radius_m=radius, z_min_m=0.0, z_max_m=height)
    xyz = insertion.place_without_overlap(radii, region, seed=4, min_gap_m=1e-5)
    assert xyz.shape == (1500, 3)
    assert pair_gaps(xyz, radii).min() >= 1e-5 * (1 - 1e-9)
    assert np.all(np.hypot(xyz[:, 0], xyz[:, 1]) + radii <= radius * (1 + 1e-12))
    assert np.all(xyz[:, 2] - radii >= 0.0) and np.all(xyz[:, 2] + radii <= height)
    np.testing.assert_array_equal(xyz, insertion.place_without_overlap(radii, region, seed=4, min_gap_m=1e-5))


def test_box_placement_and_errors():
    radii = np.full(800, 1e-3)
    box = insertion.BoxRegion(lo_m=(0, 0, 0), hi_m=(0.02, 0.02, 0.04))
    xyz = insertion.place_without_overlap(radii, box, seed=2)
    assert pair_gaps(xyz, radii).min() >= 0.0
    assert np.all(xyz - 1e-3 >= 0) and np.all(xyz + 1e-3 <= np.array([0.02, 0.02, 0.04]))
    tiny = insertion.BoxRegion(lo_m=(0, 0, 0), hi_m=(0.02, 0.02, 0.005))
    with pytest.raises(ValueError, match="make the region taller"):
        insertion.place_without_overlap(radii, tiny, seed=2)
    with pytest.raises(ValueError, match="region"):
        insertion.place_without_overlap(radii, (0, 1), seed=2)
    with pytest.raises(ValueError, match="radii_m"):
        insertion.place_without_overlap(np.array([1e-3, -1e-3]), box)


def test_spatial_order_is_a_permutation_that_keeps_neighbours_close():
    radii = np.full(3000, 1e-3)
    xyz = insertion.place_without_overlap(radii, insertion.CylinderRegion(0.018, 0.0, 0.05), seed=2)
    order = insertion.spatial_order(xyz)
    assert np.array_equal(np.sort(order), np.arange(len(xyz)))
    assert np.array_equal(order, insertion.spatial_order(xyz))  # deterministic
    # Locality: consecutive grains along the curve are much closer than consecutive grains of the random
    # insertion order (for points filling a 3D region, Morton order's mean step is a few grain spacings; random
    # order's is a fraction of the region size). A factor 4 leaves room for the curve's long jumps.
    step_sorted = np.linalg.norm(np.diff(xyz[order], axis=0), axis=1).mean()
    step_random = np.linalg.norm(np.diff(xyz, axis=0), axis=1).mean()
    assert step_sorted < step_random / 4


def test_spatial_order_edge_cases_and_errors():
    assert insertion.spatial_order(np.zeros((0, 3))).size == 0
    assert np.array_equal(insertion.spatial_order(np.zeros((4, 3))), np.arange(4))  # ties keep their order
    with pytest.raises(ValueError, match=r"shape \(4, 2\)"):
        insertion.spatial_order(np.zeros((4, 2)))
    with pytest.raises(ValueError, match="non-finite"):
        insertion.spatial_order([[0.0, 0.0, np.nan]])


def test_fill_from_below_fills_the_pores_around_obstacles_without_overlap():
    r, radius = 0.3e-3, 0.006
    obstacles = np.array([[0.0, 0.0, 0.004], [0.003, 0.002, 0.0015]])
    obstacle_r = np.array([0.004, 0.0015])
    region = insertion.CylinderRegion(radius_m=radius, z_min_m=0.0, z_max_m=0.05)
    xyz = insertion.fill_from_below(r, 1500, region, obstacles, obstacle_r, seed=3)
    radii = np.full(len(xyz), r)
    assert xyz.shape == (1500, 3)
    assert pair_gaps(xyz, radii).min() >= 0.0
    to_obstacles = np.linalg.norm(xyz[:, None, :] - obstacles[None, :, :], axis=2) - obstacle_r - r
    assert to_obstacles.min() >= 0.0
    assert np.all(np.hypot(xyz[:, 0], xyz[:, 1]) + r <= radius * (1 + 1e-12)) and np.all(xyz[:, 2] >= r)
    # from the base up: the grains reach under the 4 mm obstacle's overhang (its lower half), which a pour's random
    # insertion leaves to be filled by flow
    below_equator = (xyz[:, 2] < obstacles[0, 2]) & (np.hypot(xyz[:, 0], xyz[:, 1]) < obstacle_r[0])
    assert below_equator.sum() > 20
    np.testing.assert_array_equal(xyz, insertion.fill_from_below(r, 1500, region, obstacles, obstacle_r, seed=3))
    assert not np.array_equal(xyz, insertion.fill_from_below(r, 1500, region, obstacles, obstacle_r, seed=4))


def test_fill_from_below_packs_at_the_lattice_density_and_has_a_level_top():
    r, radius, n = 0.5e-3, 0.015, 12000
    xyz = insertion.fill_from_below(r, n, insertion.CylinderRegion(radius, 0.0, 0.1), seed=1)
    # The lattice puts 0.74 / 1.1**3 = 0.556 of the volume in grains (the jitter, <= 0.1 r, moves no grain out of
    # its cell). Counted in a core away from the wall, base and top by >= two diameters whose height spans whole
    # lattice layers (layer k at z = r + k h), ~4800 grains: the circle's cut through the lattice columns and the
    # counting leave ~2 %, so 4 %.
    top, h = xyz[:, 2].max(), r * 1.1 * np.sqrt(2)
    k0, k1 = 6, int((top - r) / h) - 6
    core = ((np.hypot(xyz[:, 0], xyz[:, 1]) < radius - 4 * r) & (xyz[:, 2] > r + (k0 - 0.5) * h)
            & (xyz[:, 2] < r + (k1 + 0.5) * h))
    volume = np.pi * (radius - 4 * r) ** 2 * (k1 - k0 + 1) * h
    assert core.sum() > 4500
    assert core.sum() * 4 / 3 * np.pi * r**3 / volume == pytest.approx(0.74048 / 1.1**3, rel=0.04)
    # a level top: the layers fill one by one (a layer is 0.78 r above the one below, the jitter moves a grain
    # by at most 0.1 r), so the highest grain of each quadrant is within one radius of the others'
    quadrant = (xyz[:, 0] > 0).astype(int) * 2 + (xyz[:, 1] > 0)
    tops = [xyz[quadrant == q, 2].max() for q in range(4)]
    assert max(tops) - min(tops) < r


def test_fill_from_below_errors():
    region = insertion.CylinderRegion(radius_m=0.005, z_min_m=0.0, z_max_m=0.004)
    with pytest.raises(ValueError, match=r"count = 100000; allowed: at most \d+ grains .*\(make the region taller\)"):
        insertion.fill_from_below(0.5e-3, 100_000, region)
    with pytest.raises(ValueError, match="radius_m"):
        insertion.fill_from_below(-1e-3, 10, region)
    with pytest.raises(ValueError, match="count"):
        insertion.fill_from_below(1e-3, -1, region)
    with pytest.raises(ValueError, match="spacing"):
        insertion.fill_from_below(1e-3, 10, region, spacing=0.9)
    with pytest.raises(ValueError, match="give both or neither"):
        insertion.fill_from_below(1e-3, 10, region, obstacle_positions_m=np.zeros((1, 3)))
    with pytest.raises(ValueError, match="obstacle_positions_m has shape"):
        insertion.fill_from_below(1e-3, 10, region, np.zeros((2, 3)), np.ones(3) * 1e-3)
    with pytest.raises(ValueError, match="region"):
        insertion.fill_from_below(1e-3, 10, insertion.BoxRegion((0, 0, 0), (1, 1, 1)))
    assert insertion.fill_from_below(1e-3, 0, region).shape == (0, 3)
