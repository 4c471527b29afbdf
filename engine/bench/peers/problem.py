"""One benchmark problem, defined once, from which vtap's run and the peers' input decks are all derived.

A problem is a bed saved by vtap (a checkpoint: positions, velocities, spins, radii, material, the cylinder) and its
time step; bench_peers.py gives the number of steps. Every code starts from exactly these grains and this material.
"""
from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np

GRAVITY_MPS2 = 9.81


@dataclass
class Material:
    density_kgpm3: float
    youngs_modulus_pa: float
    poisson_ratio: float
    restitution: float
    friction: float


@dataclass
class Bed:
    """The grains and their container, read from a vtap checkpoint."""
    positions_m: np.ndarray        # (N, 3)
    velocities_mps: np.ndarray     # (N, 3)
    spins_radps: np.ndarray        # (N, 3)
    radii_m: np.ndarray            # (N,)
    material: Material
    cylinder_radius_m: float
    dt_s: float                    # vtap's accepted time step for this material (all codes use it)

    @property
    def n(self) -> int:
        return len(self.radii_m)

    @property
    def top_m(self) -> float:
        return float(np.max(self.positions_m[:, 2] + self.radii_m))


def load_bed(checkpoint: Path) -> Bed:
    import vtap_engine as ve

    w = ve.World.load(str(checkpoint))
    if w.n_walls != 1:
        raise ValueError(f"{checkpoint}: expected one wall (the closed cylinder), found {w.n_walls}")
    materials = set(int(m) for m in np.unique(w.materials))
    if len(materials) != 1:
        raise ValueError(f"{checkpoint}: the peers' decks assume one material, found {sorted(materials)}")
    m = w.material(materials.pop())
    material = Material(m["density_kgpm3"], m["youngs_modulus_pa"], m["poisson_ratio"], m["restitution"],
                        m["friction"])
    xyz = np.array(w.positions)
    r = np.array(w.radii)
    # The cylinder's radius is not exposed by the World; the bench beds record it next to the checkpoint.
    meta = json.loads(checkpoint.with_suffix(".json").read_text())
    return Bed(xyz, np.array(w.velocities), np.array(w.angular_velocities), r, material,
               float(meta["cylinder_radius_m"]), float(w.dt_s))
