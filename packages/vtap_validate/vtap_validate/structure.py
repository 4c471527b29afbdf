"""Bond-orientational order of a packing: is a dense bed of equal spheres crystalline or random?

Steinhardt's q6 of a grain is built from the directions to its neighbours (centres closer than NEIGHBOUR_CUTOFF_D
mean diameters: past the first shell at 1 d, before the face-centred cubic second shell at 1.41 d). Two neighbours'
normalised q6 vectors align (dot product > SOLID_BOND_DOT) when both sit in the same crystal; a grain with at least
MIN_SOLID_BONDS such bonds is crystal-like (ten Wolde, Ruiz-Montero & Frenkel 1996, J. Chem. Phys. 104, 9932). A
perfect FCC crystal has q6 = 0.575 and every grain crystal-like; random packings have few crystal-like grains.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

NEIGHBOUR_CUTOFF_D = 1.2
SOLID_BOND_DOT = 0.7
MIN_SOLID_BONDS = 7
NO_INTERIOR = {"grains": 0, "crystal_like_fraction": float("nan"), "mean_q6": float("nan")}


@dataclass
class BondOrder:
    q6: np.ndarray            # per grain (0 for a grain without neighbours)
    solid_bonds: np.ndarray   # per grain: neighbours whose q6 vector aligns with its own
    neighbours: np.ndarray    # per grain

    @property
    def crystal_like(self) -> np.ndarray:
        return self.solid_bonds >= MIN_SOLID_BONDS


def bond_order(positions_m: np.ndarray, cutoff_m: float) -> BondOrder:
    """q6, solid-like bonds and neighbour counts of every grain (positions (n, 3); neighbours closer than cutoff_m)."""
    from scipy.spatial import cKDTree
    from scipy.special import sph_harm_y

    x = np.asarray(positions_m, dtype=np.float64).reshape(-1, 3)
    n = len(x)
    pairs = cKDTree(x).query_pairs(cutoff_m, output_type="ndarray")
    q = np.zeros((n, 13), dtype=np.complex128)
    neighbours = np.zeros(n, dtype=np.int64)
    for a, b in ((pairs[:, 0], pairs[:, 1]), (pairs[:, 1], pairs[:, 0])):
        v = x[b] - x[a]
        polar = np.arccos(np.clip(v[:, 2] / np.linalg.norm(v, axis=1), -1.0, 1.0))
        azimuth = np.arctan2(v[:, 1], v[:, 0])
        for k, m in enumerate(range(-6, 7)):
            np.add.at(q[:, k], a, sph_harm_y(6, m, polar, azimuth))
        np.add.at(neighbours, a, 1)
    q /= np.maximum(neighbours, 1)[:, None]
    norm = np.linalg.norm(q, axis=1)
    q6 = np.sqrt(4.0 * np.pi / 13.0) * norm
    unit = q / np.where(norm > 0, norm, 1.0)[:, None]
    aligned = pairs[np.real(np.sum(unit[pairs[:, 0]] * np.conj(unit[pairs[:, 1]]), axis=1)) > SOLID_BOND_DOT]
    solid = np.zeros(n, dtype=np.int64)
    np.add.at(solid, aligned[:, 0], 1)
    np.add.at(solid, aligned[:, 1], 1)
    return BondOrder(q6=q6, solid_bonds=solid, neighbours=neighbours)


def interior_order(exp) -> dict:
    """Bond order of the bed's interior now (the scenario's measurement region: wall, floor and surface gaps), with
    the whole bed as the neighbourhood: {grains, crystal_like_fraction, mean_q6}; grains 0 when the region is empty."""
    from vtap_engine import measure

    w, m = exp.world, exp.scenario.measurement
    if not w.n_particles:
        return dict(NO_INTERIOR)
    x = np.asarray(w.positions, dtype=np.float64).reshape(-1, 3)
    order = bond_order(x, NEIGHBOUR_CUTOFF_D * exp.scenario.psd.mean_diameter_m)
    base = exp.container_z_m
    level = measure.free_surface_level_m(w.positions, w.radii, exp.radius_m, base_z_m=base)
    inside = ((np.hypot(x[:, 0], x[:, 1]) < exp.radius_m - m.wall_exclusion_m) & (x[:, 2] > base + m.bottom_exclusion_m)
              & (x[:, 2] < level - m.surface_exclusion_m))
    if not inside.any():
        return dict(NO_INTERIOR)
    return {"grains": int(inside.sum()), "crystal_like_fraction": float(order.crystal_like[inside].mean()),
            "mean_q6": float(order.q6[inside].mean())}
