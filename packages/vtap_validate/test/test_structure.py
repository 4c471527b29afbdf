"""vtap_validate.structure: q6 and crystal-like grains tell a crystal from a random arrangement."""
import numpy as np
import pytest

from vtap_validate import structure

D = 2e-3


def fcc(cells: int) -> np.ndarray:
    a = D * np.sqrt(2.0)  # nearest neighbours touch
    basis = np.array([[0, 0, 0], [0.5, 0.5, 0], [0.5, 0, 0.5], [0, 0.5, 0.5]])
    grid = np.array([[i, j, k] for i in range(cells) for j in range(cells) for k in range(cells)], dtype=float)
    return ((grid[:, None, :] + basis[None, :, :]).reshape(-1, 3)) * a


def test_an_fcc_crystal_has_q6_0575_and_every_inner_grain_crystal_like():
    x = fcc(6)
    order = structure.bond_order(x, structure.NEIGHBOUR_CUTOFF_D * D)
    inner = order.neighbours == 12  # away from the block's faces
    assert inner.sum() > 100
    assert order.q6[inner] == pytest.approx(0.5745, abs=1e-3)  # Steinhardt et al. 1983
    assert order.crystal_like[inner].all()


def test_a_random_arrangement_has_almost_no_crystal_like_grains():
    rng = np.random.default_rng(5)
    x = rng.random((4000, 3)) * 16 * D  # a gas at the mean spacing of a dense bed: random directions
    order = structure.bond_order(x, structure.NEIGHBOUR_CUTOFF_D * D)
    assert order.neighbours.mean() > 3
    assert order.crystal_like.mean() < 0.02
    assert order.q6[order.neighbours >= 6].mean() < 0.45


def test_a_lattice_shaken_by_a_fifth_of_a_diameter_loses_its_order():
    rng = np.random.default_rng(6)
    x = fcc(6)
    cutoff = structure.NEIGHBOUR_CUTOFF_D * D
    shaken = structure.bond_order(x + rng.normal(0.0, 0.2 * D, x.shape), cutoff)
    assert shaken.crystal_like.mean() < 0.5 < structure.bond_order(x, cutoff).crystal_like.mean()
