"""Open the orifice: the same glass without the plate, with the settled grains moved over.

The engine cannot remove a wall, so the opened glass is a new World with identical walls (minus the plate), the same
materials, time step and limits, and every grain's position, radius, material, species, velocity and spin copied in
index order. What does not carry over is the tangential spring of each contact (the friction history): the bed
starts with the normal forces of the settled packing and rebuilds its friction within a few contact times, a
disturbance far smaller than the discharge it starts (the grains above the orifice fall at once anyway).
"""
from __future__ import annotations

from typing import Any

import numpy as np

from vtap_hourglass.filling import FilledBed
from vtap_hourglass.glass import GlassWalls, add_glass, new_world
from vtap_scenario.hourglass import HourglassScenario


def open_orifice(bed: FilledBed, scenario: HourglassScenario, threads: int = 0) -> tuple[Any, GlassWalls]:
    """The opened glass (time starts again at 0: the moment of opening) and its wall ids."""
    old = bed.world
    world = new_world(scenario, threads)
    walls = add_glass(world, scenario, bed.walls.cylinder_height_m, with_plate=False)
    xyz = np.array(old.positions)
    r = np.array(old.radii)
    v = np.array(old.velocities)
    w = np.array(old.angular_velocities)
    material = np.array(old.materials)
    species = np.array(old.species)
    # add runs of equal (material, species) in index order, so grain i stays grain i
    key = material.astype(np.int64) * (1 << 32) + species.astype(np.int64)
    starts = np.flatnonzero(np.r_[True, key[1:] != key[:-1]])
    ends = np.r_[starts[1:], key.size]
    for a, b in zip(starts, ends, strict=True):
        world.add_spheres(xyz[a:b], r[a:b], material=int(material[a]), species=int(species[a]),
                          velocities_mps=v[a:b])
    np.asarray(world.angular_velocities)[:] = w
    world.max_impact_speed_mps = old.max_impact_speed_mps
    world.max_overlap_ratio = old.max_overlap_ratio
    world.dt_s = old.dt_s
    return world, walls
