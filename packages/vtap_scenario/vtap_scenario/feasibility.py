"""Checks across sections that need no engine: references resolve, grains fit the container, the fill fits its
insertion column. The engine checks the same things again (with the exact sampled grains) when it builds the world;
these catch the mistakes at load time, naming the field to change.
"""
from __future__ import annotations

import math
from typing import TYPE_CHECKING

from vtap_scenario.errors import ScenarioError, did_you_mean
from vtap_scenario.sections import MAX_INSERTION_PACKING_FRACTION, MAX_STAGES

if TYPE_CHECKING:
    from vtap_scenario.scenario import Scenario

_PSD_MAX_FIELD = {"normal": "max_m", "uniform": "max_m", "lognormal": "max_m", "multimodal": "diameters_m",
                  "sieve": "edges_m"}


def check_material_references(s: "Scenario") -> None:
    for field, name in (("container.material", s.container.material), ("fill.material", s.fill.material)):
        if name not in s.materials:
            hint = did_you_mean(name, s.materials)
            raise ScenarioError(field, name, "a key of materials: " + ", ".join(s.materials),
                                f"unknown material, did you mean {hint!r}" if hint else "unknown material")


def check_grains_fit_container(s: "Scenario") -> None:
    d_max = s.psd.max_diameter_m
    if not d_max < s.container.diameter_m:
        raise ScenarioError(f"psd.{_PSD_MAX_FIELD[s.psd.kind]}", d_max,
                            f"largest grain < container.diameter_m = {s.container.diameter_m:g} m",
                            "the largest grain is wider than the cylinder")


def check_measurement(s: "Scenario") -> None:
    radius_m = s.container.diameter_m / 2
    m = s.measurement
    if m.wall_exclusion_m is not None and not m.wall_exclusion_m < radius_m:
        raise ScenarioError("measurement.wall_exclusion_m", m.wall_exclusion_m,
                            f"< the container radius {radius_m:g} m (something must remain to measure)")
    if m.layer_thickness_m is not None and not m.layer_thickness_m <= s.container.height_m:
        raise ScenarioError("measurement.layer_thickness_m", m.layer_thickness_m,
                            f"<= container.height_m = {s.container.height_m:g} m")


def fill_solid_volume_m3(s: "Scenario") -> float:
    """Solid volume of the fill: exact for a mass, the PSD's mean grain volume times the count otherwise."""
    if s.fill.mass_kg is not None:
        return s.fill.mass_kg / s.materials[s.fill.material].density_kgpm3
    return s.fill.count * math.pi / 6.0 * s.psd.mean_cube_diameter_m3


def check_fill_fits(s: "Scenario") -> None:
    """The grains must fit, without overlap, in the insertion column inside the cylinder (as vtap_engine.insertion
    places them: a column of the cylinder's radius holding the solid volume at the packing fraction, plus one largest
    diameter so that the biggest grains fit whole). A pour in batches (fill.stages) needs room for one batch's
    column at the base and for the last one above the bed of the others."""
    radius_m = s.container.diameter_m / 2
    area_m2 = math.pi * radius_m**2
    d_max = s.psd.max_diameter_m
    col = s.fill.column
    stages = s.fill.stages
    volume_m3 = fill_solid_volume_m3(s) / stages.count  # each batch has a column of its own
    if stages.count > 1:
        check_last_batch_fits(s)
    room_m = s.container.height_m - col.z_bottom_m  # the column must stay inside the wall, or grains spill
    amount_field = "fill.mass_kg" if s.fill.mass_kg is not None else "fill.count"
    amount = s.fill.mass_kg if s.fill.mass_kg is not None else s.fill.count
    if not room_m > d_max:
        raise ScenarioError("fill.column.z_bottom_m", col.z_bottom_m,
                            f"< container.height_m - largest grain = {s.container.height_m - d_max:g} m")
    if col.packing_fraction is not None:
        height_m = volume_m3 / (col.packing_fraction * area_m2) + d_max
        if height_m > room_m:
            max_volume_m3 = col.packing_fraction * area_m2 * (room_m - d_max) * stages.count
            if s.fill.mass_kg is not None:
                limit = f"<= {max_volume_m3 * s.materials[s.fill.material].density_kgpm3:.4g} kg"
            else:
                limit = f"<= about {int(max_volume_m3 / (math.pi / 6.0 * s.psd.mean_cube_diameter_m3))} grains"
            raise ScenarioError(
                amount_field, amount, f"{limit} at fill.column.packing_fraction = {col.packing_fraction:g}",
                f"the insertion column would be {height_m:.4g} m tall"
                + (f" and reach {col.z_bottom_m + height_m:.4g} m" if col.z_bottom_m > 0 else "")
                + f", above container.height_m = {s.container.height_m:g} m "
                "(raise packing_fraction, up to 0.5, make the container taller or pour less)")
        return
    height_m = col.height_m
    if col.z_bottom_m + height_m > s.container.height_m:
        raise ScenarioError("fill.column.height_m", height_m,
                            f"<= container.height_m - z_bottom_m = {room_m:g} m (the column must stay inside the wall)")
    if not height_m > d_max:
        raise ScenarioError("fill.column.height_m", height_m, f"> the largest grain diameter {d_max:g} m")
    needed = volume_m3 / (area_m2 * (height_m - d_max))
    if needed > MAX_INSERTION_PACKING_FRACTION:
        min_height_m = volume_m3 / (MAX_INSERTION_PACKING_FRACTION * area_m2) + d_max
        raise ScenarioError("fill.column.height_m", height_m,
                            f">= {min_height_m:.4g} m for this fill",
                            f"the grains would need a packing fraction of {needed:.3g} in the column; random "
                            f"insertion cannot place them above {MAX_INSERTION_PACKING_FRACTION}")


# A poured bed of spheres is denser than this (random loose packing ~0.55), so a bed estimated at it is never lower
# than the real one and the last batch's column is never placed higher than estimated.
LOOSEST_POURED_PACKING = 0.5


def last_batch_top_m(s: "Scenario", count: int) -> float:
    """Where the last of count batches' column would end: fill.stages.gap_m above the bed of the others (estimated at
    LOOSEST_POURED_PACKING, plus a largest grain on top)."""
    area_m2 = math.pi * (s.container.diameter_m / 2) ** 2
    d_max = s.psd.max_diameter_m
    col, stages = s.fill.column, s.fill.stages
    batch_volume_m3 = fill_solid_volume_m3(s) / count
    bed_m = (count - 1) * batch_volume_m3 / (LOOSEST_POURED_PACKING * area_m2) + d_max
    if col.height_m is not None:
        batch_m = col.height_m
    else:
        batch_m = batch_volume_m3 / (col.packing_fraction * area_m2) + d_max
    return max(col.z_bottom_m, bed_m + stages.gap_m) + batch_m


def check_last_batch_fits(s: "Scenario") -> None:
    """The last batch's column, placed above the bed of all the others, must stay inside the wall."""
    count, height_m = s.fill.stages.count, s.container.height_m
    top_m = last_batch_top_m(s, count)
    if top_m <= height_m:
        return
    fitting = [n for n in range(count + 1, MAX_STAGES + 1) if last_batch_top_m(s, n) <= height_m]
    allowed = f">= {fitting[0]}" if fitting else "none here: the bed alone nearly fills the container"
    raise ScenarioError("fill.stages.count", count, allowed,
                        f"the last batch's column would reach {top_m:.4g} m, above container.height_m = {height_m:g} m "
                        f"(the bed of the batches before it estimated at a packing of {LOOSEST_POURED_PACKING}; "
                        "more batches make each column shorter, or make the container taller, or pour less)")


def check_all(s: "Scenario") -> None:
    check_material_references(s)
    check_grains_fit_container(s)
    check_measurement(s)
    check_fill_fits(s)
