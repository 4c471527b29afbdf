"""The glass as engine walls: two cylinders and two cones meeting at the orifice (z = 0), closed at both ends, with a
counting plane in the orifice and, while it is filled, a plate that shuts the orifice.

    world = new_world(scenario, threads)
    walls = add_glass(world, scenario, cylinder_height_m, with_plate=True)

The engine has no way to remove a wall, so "removing the plate" means building the same glass without it and moving
the grains over (opening.open_orifice).
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Dict

from vtap_scenario.hourglass import HourglassScenario
from vtap_sim import world_builder


@dataclass(frozen=True)
class GlassWalls:
    """Engine ids and the dimensions (container frame, m) of one glass."""

    materials: Dict[str, int]
    radius_m: float
    orifice_radius_m: float
    cone_height_m: float
    cylinder_height_m: float
    flux_plane: int
    plate: int  # -1 when the orifice is open

    @property
    def upper_cylinder_bottom_m(self) -> float:
        return self.cone_height_m

    @property
    def top_m(self) -> float:
        return self.cone_height_m + self.cylinder_height_m

    @property
    def bottom_m(self) -> float:
        return -self.top_m


def new_world(scenario: HourglassScenario, threads: int = 0, seed: int | None = None) -> Any:
    """An empty World with the scenario's contact law and gravity (-z)."""
    import vtap_engine

    return vtap_engine.World(contact_model=scenario.contact_model, gravity_mps2=(0.0, 0.0, -scenario.gravity_mps2),
                             seed=int(scenario.seed if seed is None else seed), threads=int(threads))


def add_glass(world: Any, scenario: HourglassScenario, cylinder_height_m: float, with_plate: bool) -> GlassWalls:
    """Materials (in the scenario's order, so ids agree between worlds), the six walls, the plate and the counting
    plane at the orifice."""
    glass = scenario.hourglass.glass
    ids = world_builder.add_materials(world, scenario.materials)
    wall = ids[glass.material]
    radius = 0.5 * glass.cylinder_diameter_m
    r0 = 0.5 * glass.orifice_diameter_m
    hc = glass.cone_height_m
    h = float(cylinder_height_m)
    world.add_cone(z_bottom_m=0.0, radius_bottom_m=r0, z_top_m=hc, radius_top_m=radius, material=wall)
    world.add_cylinder(radius_m=radius, z_bottom_m=hc, height_m=h, closed_bottom=False, material=wall)
    world.add_plane(point_m=(0.0, 0.0, hc + h), normal=(0.0, 0.0, -1.0), material=wall)  # the lid
    world.add_cone(z_bottom_m=-hc, radius_bottom_m=radius, z_top_m=0.0, radius_top_m=r0, material=wall)
    world.add_cylinder(radius_m=radius, z_bottom_m=-hc - h, height_m=h, closed_bottom=True, material=wall)
    plate = world.add_plane(point_m=(0.0, 0.0, 0.0), normal=(0.0, 0.0, 1.0), material=wall) if with_plate else -1
    flux = world.add_flux_plane(0.0)
    return GlassWalls(materials=ids, radius_m=radius, orifice_radius_m=r0, cone_height_m=hc, cylinder_height_m=h,
                      flux_plane=flux, plate=plate)


def fill_column_height_m(scenario: HourglassScenario, solid_volume_m3: float, d_max_m: float) -> float:
    """Height of the insertion column holding solid_volume_m3 at the fill's packing fraction, plus one largest
    grain (the tap scenarios' rule, vtap_engine.insertion.region_height_for)."""
    radius = 0.5 * scenario.hourglass.glass.cylinder_diameter_m
    column = scenario.fill.column
    if column.height_m is not None:
        return float(column.height_m)
    return solid_volume_m3 / (math.pi * radius**2 * float(column.packing_fraction)) + d_max_m
