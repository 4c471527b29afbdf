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
