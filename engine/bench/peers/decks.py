"""Input decks for LAMMPS (GRANULAR package) and LIGGGHTS-PUBLIC from one bed: the same grains, material, walls,
gravity, time step and number of steps as vtap's run (see damping_map for how the damping is made equal).

Both decks run the warm-up and the measured steps as two `run` commands, so the second "Loop time" is the
measured one, and dump the final positions (id x y z radius) for the packing-fraction check.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from peers import damping_map
from peers.problem import GRAVITY_MPS2, Bed

# Neighbour skin: 0.1 grain diameter, checked every step (the peers' usual choice for dense granular beds).
SKIN_DIAMETERS = 0.1


def _skin_m(bed: Bed) -> float:
    return SKIN_DIAMETERS * 2.0 * float(bed.radii_m.min())


# Binning by the largest grain makes a 35:5:1 mix cost LAMMPS ~4 us per particle-step (hundreds of fines per bin);
# its `multi` neighbour style with one collection per size class (LAMMPS >= 2021, Shire et al.'s method) is what a
# LAMMPS user would run for such a bed, so P2 gets it. LIGGGHTS-PUBLIC 3.8's `multi` finds no contacts for
# granular pairs (performance-facts.md), so LIGGGHTS keeps `bin`.
MULTI_MIN_SIZE_RATIO = 3.0
MULTI_MAX_CLASSES = 8


def lammps_neighbor(bed: Bed) -> str:
    """The LAMMPS neighbor / neigh_modify lines: `bin`, or `multi` with radius-interval collections for a few
    discrete size classes spanning more than MULTI_MIN_SIZE_RATIO."""
    classes = np.unique(np.round(bed.radii_m, 12))
    check = "delay 0 every 1 check yes"
    if not (1 < len(classes) <= MULTI_MAX_CLASSES and classes[-1] / classes[0] > MULTI_MIN_SIZE_RATIO):
        return f"neighbor        {_skin_m(bed):.9g} bin\nneigh_modify    {check}"
    # a collection holds the grains whose interaction diameter (2 r) is below its cut; 0.1 % above each class
    cuts = " ".join(f"{2.0 * r * 1.001:.9g}" for r in classes)
    return (f"neighbor        {_skin_m(bed):.9g} multi\n"
            f"neigh_modify    {check} collection/interval {len(classes)} {cuts}")


def lammps(bed: Bed, data: Path, dump: Path, warmup_steps: int, steps: int) -> str:
    m = bed.material
    beta = damping_map.vtap_beta(m.restitution)
    e_tsuji = damping_map.lammps_tsuji_restitution(beta)
    x_t = damping_map.tangential_damping_scale(m.poisson_ratio)
    model = (f"hertz/material {m.youngs_modulus_pa:.9g} {e_tsuji:.9g} {m.poisson_ratio:.9g} "
             f"tangential mindlin NULL {x_t:.9g} {m.friction:.9g} damping tsuji")
    return f"""# vtap peers benchmark: LAMMPS deck, {bed.n} grains
# (restitution {m.restitution} in vtap = beta {beta:.6f}; Tsuji's alpha needs e = {e_tsuji:.6f} for the same dashpot)
units           si
atom_style      sphere
atom_modify     map array
boundary        f f m
newton          off
comm_modify     vel yes
read_data       {data}
{lammps_neighbor(bed)}
pair_style      granular
pair_coeff      * * {model}
fix             gravity all gravity {GRAVITY_MPS2} vector 0 0 -1
fix             integrate all nve/sphere
fix             base all wall/gran granular {model} zplane 0.0 NULL
fix             side all wall/gran granular {model} zcylinder {bed.cylinder_radius_m:.9g}
timestep        {bed.dt_s:.9g}
thermo          {max(steps, 1)}
run             {warmup_steps}
run             {steps}
write_dump      all custom {dump} id x y z radius modify sort id
"""


def liggghts(bed: Bed, data: Path, dump: Path, warmup_steps: int, steps: int) -> str:
    m = bed.material
    beta = damping_map.vtap_beta(m.restitution)
    e_lig = damping_map.liggghts_restitution(beta)
    walls = "model hertz tangential history primitive type 1"
    return f"""# vtap peers benchmark: LIGGGHTS deck, {bed.n} grains
# (restitution {m.restitution} in vtap = beta {beta:.6f}; textbook beta(e) needs e = {e_lig:.6f}: same dashpot)
atom_style      granular
atom_modify     map array
boundary        f f m
newton          off
communicate     single vel yes
units           si
read_data       {data}
neighbor        {_skin_m(bed):.9g} bin
neigh_modify    delay 0
fix             m1 all property/global youngsModulus peratomtype {m.youngs_modulus_pa:.9g}
fix             m2 all property/global poissonsRatio peratomtype {m.poisson_ratio:.9g}
fix             m3 all property/global coefficientRestitution peratomtypepair 1 {e_lig:.9g}
fix             m4 all property/global coefficientFriction peratomtypepair 1 {m.friction:.9g}
pair_style      gran model hertz tangential history
pair_coeff      * *
timestep        {bed.dt_s:.9g}
fix             gravity all gravity {GRAVITY_MPS2} vector 0.0 0.0 -1.0
fix             base all wall/gran {walls} zplane 0.0
fix             side all wall/gran {walls} zcylinder {bed.cylinder_radius_m:.9g} 0.0 0.0
fix             integrate all nve/sphere
thermo          {max(steps, 1)}
run             {warmup_steps}
dump            final all custom {max(steps, 1)} {dump} id x y z radius
dump_modify     final sort id
run             {steps}
"""
