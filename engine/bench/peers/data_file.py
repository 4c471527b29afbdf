"""The bed as a LAMMPS/LIGGGHTS data file (atom style sphere / granular: id type diameter density x y z)."""
from __future__ import annotations

from pathlib import Path

from peers.problem import Bed

BOX_MARGIN_M = 1e-3


def box(bed: Bed) -> tuple[float, float, float]:
    """(xy half width, z low, z high) of a box holding the cylinder and room above the bed."""
    half = bed.cylinder_radius_m + BOX_MARGIN_M
    return half, -BOX_MARGIN_M, bed.top_m + 10 * float(bed.radii_m.max())


def write(bed: Bed, path: Path) -> None:
    half, zlo, zhi = box(bed)
    lines = [f"vtap bed: {bed.n} grains (written by engine/bench/peers)", "", f"{bed.n} atoms", "1 atom types", "",
             f"{-half:.9g} {half:.9g} xlo xhi", f"{-half:.9g} {half:.9g} ylo yhi", f"{zlo:.9g} {zhi:.9g} zlo zhi",
             "", "Atoms", ""]
    rho = bed.material.density_kgpm3
    for i, ((x, y, z), r) in enumerate(zip(bed.positions_m, bed.radii_m, strict=True), start=1):
        lines.append(f"{i} 1 {2 * r:.17g} {rho:.17g} {x:.17g} {y:.17g} {z:.17g}")
    lines += ["", "Velocities", ""]
    for i, (v, w) in enumerate(zip(bed.velocities_mps, bed.spins_radps, strict=True), start=1):
        lines.append(f"{i} {v[0]:.17g} {v[1]:.17g} {v[2]:.17g} {w[0]:.17g} {w[1]:.17g} {w[2]:.17g}")
    path.write_text("\n".join(lines) + "\n")
