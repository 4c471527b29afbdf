"""Scenario -> engine World: materials, the cylinder, the sampled and placed fill, the time step.

Everything physical comes from the scenario (vtap_scenario.Scenario) and is done by the engine (vtap_engine):

    world, ids = build_world(scenario, threads=0)       # materials + cylinder, no grains yet
    fill = plan_fill(scenario)                          # sampled diameters + non-overlapping insertion column
                                                        # (the first batch of a pour in batches: plan_batch)
    add_fill(world, ids, fill)                          # grains added (at rest, in the air)
    set_time_step(world, scenario.time_step)            # fixed dt_s (checked) or a fraction of critical_dt_s()
    check_time_step(scenario)                           # at load: dt_s against the stable limit, no grains needed

Errors are vtap_scenario.FieldError naming the scenario field to change (fill.count, time_step.dt_s, ...).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Dict, Optional, Tuple

import numpy as np

from vtap_scenario import FieldError, Scenario
from vtap_scenario.psd_schema import Psd
from vtap_scenario.sections import Fill, TimeStep

SAMPLE_SEED_MIX = 0x9E3779B97F4A7C15  # placement seed derived from the sampling seed (independent-looking)


@dataclass(frozen=True)
class WorldIds:
    """Engine ids of what build_world created."""

    materials: Dict[str, int]
    cylinder: int
    radius_m: float


@dataclass(frozen=True)
class FillPlan:
    """The grains of one pour: radii (m) and their non-overlapping centres (m) in the insertion column."""

    radii_m: np.ndarray
    positions_m: np.ndarray
    material: str
    column_bottom_m: float
    column_top_m: float

    @property
    def count(self) -> int:
        return int(self.radii_m.size)


def _engine() -> Any:
    import vtap_engine

    return vtap_engine


def build_world(scenario: Scenario, threads: int = 0) -> tuple[Any, WorldIds]:
    """A World with the scenario's contact law, gravity (-z), seed, materials and cylinder (closed bottom at z = 0)."""
    ve = _engine()
    world = ve.World(contact_model=scenario.contact_model, gravity_mps2=(0.0, 0.0, -scenario.gravity_mps2),
                     seed=int(scenario.seed), threads=int(threads))
    ids = add_materials(world, scenario.materials)
    c = scenario.container
    radius_m = 0.5 * c.diameter_m
    cylinder = world.add_cylinder(radius_m=radius_m, z_bottom_m=0.0, height_m=c.height_m, closed_bottom=True,
                                  material=ids[c.material])
    return world, WorldIds(materials=ids, cylinder=cylinder, radius_m=radius_m)


def add_materials(world: Any, materials: Dict[str, Any]) -> Dict[str, int]:
    """Add the scenario's named materials to the world in their order; returns name -> engine material id."""
    ids: Dict[str, int] = {}
    for name, m in materials.items():
        try:
            ids[name] = world.add_material(density_kgpm3=m.density_kgpm3, youngs_modulus_pa=m.youngs_modulus_pa,
                                           poisson_ratio=m.poisson_ratio, restitution=m.restitution,
                                           friction=m.friction, rolling_friction=m.rolling_friction)
        except ValueError as exc:
            raise FieldError(f"materials.{name}", "...", "values the engine accepts", str(exc)) from None
    return ids


def sample_fill(scenario: Scenario, fill: Optional[Fill] = None,
                psd: Optional[Psd] = None) -> Tuple[np.ndarray, np.ndarray]:
    """The fill's grain diameters (m) as the pour samples them (scenario.fill_seed), and each grain's PSD class
    (mode or sieve class): what a bed is made of, before any placement."""
    ve = _engine()
    fill = fill or scenario.fill
    psd = psd or scenario.psd
    if fill.material not in scenario.materials:
        raise FieldError("fill.material", fill.material, "a key of materials: " + ", ".join(scenario.materials))
    seed = int(scenario.seed + fill.seed_offset)
    distribution = ve.psd.from_dict(psd.to_dict())
    per_class = fill.sampling == "per_class"
    if fill.count is not None:
        return distribution.sample_diameters_m(count=int(fill.count), seed=seed, return_classes=True,
                                               per_class=per_class)
    density = scenario.materials[fill.material].density_kgpm3
    return distribution.sample_diameters_m(mass_kg=float(fill.mass_kg), density_kgpm3=density, seed=seed,
                                           return_classes=True, per_class=per_class)


def settle_speed_mps(world: Any, speed_quantile: float = 1.0) -> float:
    """The grain speed a settle test compares with settle.max_speed_mps: the fastest grain's, or at speed_quantile
    < 1 that quantile of the grains' speeds (the fastest few, rattlers, left out)."""
    if speed_quantile >= 1.0:
        return float(world.max_speed_mps())
    speeds = np.linalg.norm(np.asarray(world.velocities), axis=1)
    return float(np.quantile(speeds, speed_quantile)) if speeds.size else 0.0


def settle_speed_name(speed_quantile: float = 1.0) -> str:
    """What settle_speed_mps measures, for messages."""
    return "max speed" if speed_quantile >= 1.0 else f"grain speed at the {speed_quantile:g} quantile"


def plan_fill(scenario: Scenario, fill: Optional[Fill] = None, psd: Optional[Psd] = None) -> FillPlan:
    """Sample the fill's grains from the PSD (scenario.fill_seed) and place them without overlap in its column.

    fill / psd override the scenario's sections (the Pour action's fill_yaml / psd_yaml). A pour in batches
    (fill.stages.count > 1) plans its first batch here and the others with plan_batch as the bed grows."""
    fill = fill or scenario.fill
    batches = sample_batches(scenario, fill, psd)
    return plan_batch(scenario, fill, batches[0], 0, float(fill.column.z_bottom_m))


def _amount(fill: Fill) -> Tuple[str, Any]:
    """The field that says how much to pour, and its value: what an error about the fill's size names."""
    return ("fill.count", fill.count) if fill.count is not None else ("fill.mass_kg", fill.mass_kg)


def sample_batches(scenario: Scenario, fill: Optional[Fill] = None, psd: Optional[Psd] = None) -> list[np.ndarray]:
    """The fill's grain radii (m) as sampled, split in their sampled order into fill.stages.count batches of
    (nearly) equal counts; one batch holding them all for a pour from one column."""
    fill = fill or scenario.fill
    diameters, _ = sample_fill(scenario, fill, psd)
    radii = 0.5 * np.asarray(diameters, dtype=np.float64)
    if 0 < radii.size < fill.stages.count:
        raise FieldError(*_amount(fill), f"enough for at least fill.stages.count = {fill.stages.count} grains",
                         f"{radii.size} sampled")
    return [np.ascontiguousarray(b) for b in np.array_split(radii, fill.stages.count)]


def plan_batch(scenario: Scenario, fill: Fill, radii_m: np.ndarray, index: int, bottom_m: float) -> FillPlan:
    """Place batch `index` of a pour (radii_m) without overlap in a column of the cylinder from bottom_m up: as
    tall as fill.column.height_m, or holding the batch at fill.column.packing_fraction. Batch 0 is the whole fill
    of a pour from one column."""
    ve = _engine()
    seed = int(scenario.seed + fill.seed_offset)  # the sampling's seed, mixed for the placement below
    amount_field, amount = _amount(fill)
    radii = np.asarray(radii_m, dtype=np.float64)
    if radii.size == 0:
        raise FieldError(amount_field, amount, "enough for at least one grain")
    container = scenario.container
    radius_m = 0.5 * container.diameter_m
    column = fill.column
    if column.height_m is not None:
        height = float(column.height_m)
    else:
        height = ve.insertion.region_height_for(radii, radius_m=radius_m, packing_fraction=column.packing_fraction)
    top = bottom_m + height
    if top > container.height_m:
        which = "insertion column" if index == 0 else f"column of batch {index + 1} (fill.stages)"
        raise FieldError(amount_field, amount, f"a fill whose {which} fits below container.height_m = "
                         f"{container.height_m:g} m", f"the sampled grains need a column up to {top:.4g} m")
    region = ve.insertion.CylinderRegion(radius_m, bottom_m, top)
    place_seed = (seed * SAMPLE_SEED_MIX + 1 + index) % 2**64
    try:
        positions = ve.insertion.place_without_overlap(radii, region, seed=place_seed)
    except (ValueError, RuntimeError) as exc:
        raise FieldError(amount_field, amount, "a fill that fits without overlap in its insertion column",
                         f"{exc} (raise fill.column.height_m or lower fill.column.packing_fraction)") from None
    order = ve.insertion.spatial_order(positions)  # neighbours in space become neighbours in memory (faster steps)
    return FillPlan(radii_m=radii[order], positions_m=positions[order], material=fill.material,
                    column_bottom_m=bottom_m, column_top_m=top)


def next_batch_bottom_m(world: Any, fill: Fill) -> float:
    """Where a later batch's column starts: fill.stages.gap_m above the top of the highest grain poured, and not
    below fill.column.z_bottom_m (heights as plan_batch takes them: the container rests at z = 0 while pouring)."""
    xyz = np.asarray(world.positions)
    if xyz.size == 0:
        return float(fill.column.z_bottom_m)
    top = float(np.max(xyz[:, 2] + np.asarray(world.radii)))
    return max(float(fill.column.z_bottom_m), top + float(fill.stages.gap_m))


def add_fill(world: Any, ids: WorldIds, plan: FillPlan) -> np.ndarray:
    """Add the planned grains (at rest); returns their indices."""
    return world.add_spheres(plan.positions_m, plan.radii_m, material=ids.materials[plan.material])


def set_time_step(world: Any, time_step: TimeStep, limit_s: Optional[float] = None) -> float:
    """Set dt_s: the fixed value (rejected above the engine's stable limit, naming time_step.dt_s) or
    critical_fraction x the limit; and the blow-up threshold max_overlap_ratio. The limit is the world's
    critical_dt_s() (it depends on the smallest grain, so the grains must be in), or limit_s when grains still to
    come are smaller (a pour in batches: critical_dt_s(scenario, ...) of its smallest grain). Returns dt_s."""
    world.max_overlap_ratio = float(time_step.max_overlap_ratio)
    limit = float(world.critical_dt_s()) if limit_s is None else min(float(limit_s), float(world.critical_dt_s()))
    if time_step.dt_s is not None:
        if not time_step.dt_s <= limit:
            raise FieldError("time_step.dt_s", time_step.dt_s, f"<= {limit:.4g} s (the engine's stable limit "
                             "critical_dt_s() for these materials and the smallest grain)")
        world.dt_s = float(time_step.dt_s)
    else:
        world.dt_s = float(time_step.critical_fraction) * limit
    return float(world.dt_s)


def critical_dt_s(scenario: Scenario, fill: Optional[Fill] = None, min_diameter_m: Optional[float] = None) -> float:
    """The engine's stable limit for this scenario before any grain exists: a probe world with the scenario's
    materials, cylinder and one grain of the fill's material, as small as min_diameter_m or the PSD's smallest
    diameter (the limit's worst case)."""
    fill = fill or scenario.fill
    world, ids = build_world(scenario, threads=1)
    d_min = scenario.psd.min_diameter_m if min_diameter_m is None else float(min_diameter_m)
    world.add_sphere((0.0, 0.0, 0.5 * scenario.container.height_m), 0.5 * d_min, material=ids.materials[fill.material])
    return float(world.critical_dt_s())


def check_time_step(scenario: Scenario) -> None:
    """Reject a fixed dt_s above the stable limit at load time (FieldError naming time_step.dt_s)."""
    if scenario.time_step.dt_s is None:
        return
    limit = critical_dt_s(scenario)
    if not scenario.time_step.dt_s <= limit:
        raise FieldError("time_step.dt_s", scenario.time_step.dt_s,
                         f"<= {limit:.4g} s (the engine's stable limit critical_dt_s() for these materials and the "
                         "smallest grain of the PSD)")
