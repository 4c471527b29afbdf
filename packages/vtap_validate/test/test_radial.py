"""vtap_validate.radial: annuli of a bed add up to its whole section, and they see where the grains are."""
import numpy as np
import pytest

from vtap_engine import measure
from vtap_validate import radial

D = 2e-3
R = 10 * D


def column(max_axis_distance_m: float, layers: int = 10) -> tuple[np.ndarray, np.ndarray]:
    """Equal spheres on a simple cubic lattice (spacing D), centres within max_axis_distance_m of the axis."""
    g = np.arange(-R, R + 1e-12, D)
    x, y, z = np.meshgrid(g, g, D / 2 + D * np.arange(layers), indexing="ij")
    p = np.column_stack([x.ravel(), y.ravel(), z.ravel()])
    p = p[np.hypot(p[:, 0], p[:, 1]) <= max_axis_distance_m]
    return p, np.full(len(p), D / 2)


def profile(p, r):
    return radial.annulus_packing(p, r, R, base_z_m=0.0, bottom_gap_m=2 * D, top_gap_m=2 * D, diameter_m=D)


def test_the_annuli_add_up_to_the_whole_section():
    p, r = column(R - D / 2)
    out = profile(p, r)
    x, phi = np.array(out["distance_from_wall_d"]), np.array(out["packing_fraction"])
    assert x[0] == pytest.approx(0.25) and np.diff(x) == pytest.approx(np.full(len(x) - 1, radial.STEP_D))
    outer = R - (x + radial.STEP_D / 2) * D  # each annulus' inner and outer radius, from its midpoint
    area = (outer + radial.STEP_D * D) ** 2 - outer.clip(0.0) ** 2
    whole = measure.bulk_packing_fraction(p, r, R, wall_gap_m=0.0, bottom_gap_m=2 * D, top_gap_m=2 * D, base_z_m=0.0)
    assert np.sum(phi * area) / np.sum(area) == pytest.approx(whole, rel=1e-9)
    # a simple cubic lattice packs at pi/6 = 0.5236; its annuli scatter about it as lattice rows cross them
    assert whole == pytest.approx(np.pi / 6, abs=0.03)


def test_an_annulus_without_grains_reads_zero_and_one_with_them_does_not():
    # grains only near the axis, the outer half empty (tall enough that the surface level, taken from the solid
    # volume over the whole section, leaves a region between the floor and surface gaps)
    p, r = column(R / 2, layers=40)
    out = profile(p, r)
    x, phi = np.array(out["distance_from_wall_d"]), np.array(out["packing_fraction"])
    empty = x * D < R / 2 - D / 2 - radial.STEP_D * D / 2  # annuli entirely beyond the grains' reach
    assert empty.any() and phi[empty] == pytest.approx(np.zeros(empty.sum()), abs=1e-12)  # differences of equal sums
    assert np.all(phi[x * D > R / 2 + D] > 0.3)
