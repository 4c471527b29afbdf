"""Fill the upper bulb with the orifice shut: grains sampled from the PSD, placed without overlap in the upper
cylinder, poured onto the plate and settled; then the packed bed is measured (its bulk density is Beverloo's rho_b).

    bed = fill_upper_bulb(scenario, threads=0)
    bed.bulk_density_kgpm3, bed.fill_height_m, bed.world, bed.walls
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Callable, Optional

import numpy as np

from vtap_hourglass.glass import GlassWalls, add_glass, fill_column_height_m, new_world
from vtap_scenario import FieldError
from vtap_scenario.hourglass import HourglassScenario
from vtap_sim import world_builder

SETTLE_CHECK_PERIOD_S = 0.01   # sim time between settle tests
BULK_GAP_GRAINS = 2.0          # the bulk region keeps 2 mean diameters from the cone top and from the surface

ProgressFn = Callable[[str, float, float], None]  # (phase, sim time done, sim time planned)


@dataclass
class FilledBed:
    """The settled bed in the shut glass (SI units; heights in the container frame, z = 0 at the orifice)."""

    world: Any
    walls: GlassWalls
    grain_count: int
    mass_kg: float
    solid_density_kgpm3: float
    mean_diameter_m: float
    surface_z_m: float
    bulk_packing_fraction: float
    settle_time_s: float
    settled: bool
    message: str

    @property
    def bulk_density_kgpm3(self) -> float:
        """rho_b = phi_bulk x solid density, over the whole cross-section of the upper cylinder (walls included: the
        bed's own average, as a silo's bulk density is measured)."""
        return self.bulk_packing_fraction * self.solid_density_kgpm3

    @property
    def fill_height_m(self) -> float:
        """Bed surface above the top of the upper cone (the height of the cylindrical part of the bed)."""
        return self.surface_z_m - self.walls.upper_cylinder_bottom_m


def _engine() -> Any:
    import vtap_engine

    return vtap_engine


def fill_upper_bulb(scenario: HourglassScenario, threads: int = 0,
                    progress: Optional[ProgressFn] = None) -> FilledBed:
    """Pour and settle the fill on the plate; raises FieldError naming the field when the fill does not fit."""
    ve = _engine()
    glass = scenario.hourglass.glass
    distribution = ve.psd.from_dict(scenario.psd.to_dict())
    density = scenario.grain_material.density_kgpm3
    fill = scenario.fill
    if fill.count is not None:
        solid_volume = fill.count * math.pi / 6.0 * distribution.moment(3)
    else:
        solid_volume = fill.mass_kg / density
    d_max = distribution.max_diameter_m
    column_h = fill_column_height_m(scenario, solid_volume, d_max)
    needed = fill.column.z_bottom_m + column_h + d_max
    cylinder_h = glass.cylinder_height_m if glass.cylinder_height_m is not None else needed
    if cylinder_h < needed:
        raise FieldError("hourglass.glass.cylinder_height_m", glass.cylinder_height_m,
                         f">= {needed:.4g} m (the fill's insertion column, from fill.column, plus one grain)")
    world = new_world(scenario, threads)
    walls = add_glass(world, scenario, cylinder_h, with_plate=True)
    discharge = scenario.hourglass.discharge
    world.max_impact_speed_mps = float(discharge.max_speed_mps)
    z0 = walls.upper_cylinder_bottom_m + fill.column.z_bottom_m
    region = ve.insertion.CylinderRegion(walls.radius_m, z0, z0 + column_h)
    amount = {"count": int(fill.count)} if fill.count is not None else {"mass_kg": float(fill.mass_kg)}
    try:
        world.insert_psd(distribution, material=walls.materials[fill.material], region=region, species="classes",
                         seed=int(scenario.fill_seed), per_class=fill.sampling == "per_class", **amount)
    except (ValueError, RuntimeError) as exc:
        field = "fill.count" if fill.count is not None else "fill.mass_kg"
        raise FieldError(field, fill.count if fill.count is not None else fill.mass_kg,
                         "a fill that fits without overlap in the upper cylinder",
                         f"{exc} (lower fill.column.packing_fraction or widen the glass)") from None
    world_builder.set_time_step(world, scenario.time_step)
    world.max_overlap_ratio = float(discharge.max_overlap_ratio)  # the discharge's threshold, not the tap default
    settle_time, settled, message = _settle(world, scenario, progress)
    xyz = np.asarray(world.positions)
    r = np.asarray(world.radii)
    surface = ve.measure.free_surface_level_m(xyz, r, walls.radius_m, base_z_m=walls.upper_cylinder_bottom_m)
    gap = BULK_GAP_GRAINS * distribution.mean_diameter_m
    if not surface - walls.upper_cylinder_bottom_m > 3 * gap:
        gap = 0.0  # a bed barely above the cone (the tiny tests): its whole cylindrical part
    phi = ve.measure.bulk_packing_fraction(xyz, r, walls.radius_m, wall_gap_m=0.0, bottom_gap_m=gap, top_gap_m=gap,
                                           free_surface_z_m=surface, base_z_m=walls.upper_cylinder_bottom_m)
    return FilledBed(world=world, walls=walls, grain_count=int(world.n_particles),
                     mass_kg=float(np.sum(world.masses)), solid_density_kgpm3=float(density),
                     mean_diameter_m=float(distribution.mean_diameter_m), surface_z_m=float(surface),
                     bulk_packing_fraction=float(phi), settle_time_s=settle_time, settled=settled, message=message)


def _settle(world: Any, scenario: HourglassScenario, progress: Optional[ProgressFn]) -> tuple[float, bool, str]:
    """The tap scenarios' settle rule (vtap_scenario.Settle): after min_time_s, mean kinetic energy per grain and the
    fastest grain (or the speed_quantile of the grains' speeds) below their thresholds at every check for
    hold_time_s; gives up after max_time_s."""
    s = scenario.fill.settle
    check = max(1, int(round(SETTLE_CHECK_PERIOD_S / world.dt_s)))
    start = float(world.time_s)
    quiet_since: Optional[float] = None
    while True:
        world.step(check)
        elapsed = float(world.time_s) - start
        if progress is not None:
            progress("fill", elapsed, s.max_time_s)
        ke = world.kinetic_energy_j() / world.n_particles
        speed = world_builder.settle_speed_mps(world, s.speed_quantile)
        quiet = elapsed >= s.min_time_s and ke < s.kinetic_energy_per_grain_j and speed < s.max_speed_mps
        if not quiet:
            quiet_since = None
        elif quiet_since is None:
            quiet_since = elapsed
        if quiet and elapsed - quiet_since >= s.hold_time_s:
            return elapsed, True, (f"settled after {elapsed:.4g} s: kinetic energy per grain {ke:.3g} J, "
                                   f"{world_builder.settle_speed_name(s.speed_quantile)} {speed:.3g} m/s")
        if elapsed >= s.max_time_s:
            return elapsed, False, (f"not settled after {elapsed:.4g} s (fill.settle.max_time_s): kinetic energy per "
                                    f"grain {ke:.3g} J, {world_builder.settle_speed_name(s.speed_quantile)} "
                                    f"{speed:.3g} m/s; opened anyway")
