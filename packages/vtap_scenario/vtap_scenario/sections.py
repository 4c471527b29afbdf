"""The sections of a scenario, as frozen dataclasses whose fields declare their own unit, range, default and doc.

Rules that involve more than one section (a material that must exist, a fill that must fit the container, tap
values taken from a preset) live in feasibility.py and scenario.py; here each section checks only itself.
"""
from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Optional, Tuple

from vtap_scenario.errors import ScenarioError
from vtap_scenario.schema_fields import AscendingCounts, Choice, Number, Text, exactly_one, section, spec
from vtap_scenario.tap_profile import (AMPLITUDE, FREQUENCY, IMPACT_DURATION, LIFT_FRACTION, LIFT_SHAPES,
                                       PROFILE_NAMES)

NAME = Text(pattern=r"[A-Za-z][A-Za-z0-9_.-]*", max_length=64)
DEFAULT_INSERTION_PACKING_FRACTION = 0.25  # random insertion jams near 0.38 and slows well before (vtap_engine)
MAX_INSERTION_PACKING_FRACTION = 0.5       # the engine's insertion refuses more
MAX_STAGES = 1000                          # batches of a pour (fill.stages.count)
# The machine stops and the plate rests this long before each scheduled volume reading, as a person reads the cylinder
# after the tester has stopped. Measured (session 5, 300 soft 2 mm glass spheres, e = 0.5, in a 16 mm cylinder): the
# read bed height came within 1e-3 grain diameters of its final level 0.26 s after the end of the cycle for the
# USP <616> 14 mm drop (1.7 diameters too high at the end of the cycle; kinetic energy below 1e-10 J per grain after
# 0.19 s) and 0.11 s after it for the 3 mm drops. 0.5 s is about twice the worst of these; it costs little in a
# real program (3-5 readings against 1250+ taps). Shallow test scenarios set their own, measured, shorter rests.
DEFAULT_REST_BEFORE_READING_S = 0.5
REST_BEFORE_READING = Number("s", ge=0.0, le=60.0)  # a minute: far beyond any bed's settling, still affordable


@dataclass(frozen=True, kw_only=True)
class Material:
    """Bulk material of the grains or of the container wall (named, referenced by name)."""

    density_kgpm3: float = spec(Number("kg/m^3", gt=0.0, le=1e5), "solid (true) density")
    youngs_modulus_pa: float = spec(Number("Pa", gt=0.0, le=1e13),
                                    "Young's modulus E; DEM often softens it (1e7..1e8 Pa) for a larger stable dt")
    poisson_ratio: float = spec(Number(gt=-1.0, lt=0.5), "Poisson's ratio")
    restitution: float = spec(Number(gt=0.0, le=1.0), "normal coefficient of restitution (rebound / impact speed)")
    friction: float = spec(Number(ge=0.0, le=10.0), "Coulomb sliding friction coefficient")
    rolling_friction: float = spec(Number(ge=0.0, le=1.0), "rolling resistance coefficient (0 = off)", default=0.0)


@dataclass(frozen=True, kw_only=True)
class Container:
    """The graduated cylinder: vertical, closed bottom at z = 0, open top."""

    diameter_m: float = spec(Number("m", gt=0.0, le=10.0), "inner diameter")
    height_m: float = spec(Number("m", gt=0.0, le=100.0), "wall height")
    material: str = spec(NAME, "wall material (a key of materials)")


@dataclass(frozen=True, kw_only=True)
class FillColumn:
    """The column above the base in which grains are placed without overlap before they fall (the pour)."""

    z_bottom_m: float = spec(Number("m", ge=0.0, le=100.0),
                             "bottom of the insertion column above the container base (the pour height)", default=0.0)
    height_m: Optional[float] = spec(Number("m", gt=0.0, le=100.0),
                                     "height of the column; null: from packing_fraction", default=None, nullable=True)
    packing_fraction: Optional[float] = spec(
        Number(gt=0.0, le=MAX_INSERTION_PACKING_FRACTION),
        "solid fraction of the column (its height then follows from the grains' volume, plus one largest diameter)",
        default=None, nullable=True, default_doc=f"{DEFAULT_INSERTION_PACKING_FRACTION} when height_m is null")

    def finish(self, path: str) -> "FillColumn":
        if self.height_m is not None and self.packing_fraction is not None:
            raise ScenarioError(f"{path}.packing_fraction", self.packing_fraction,
                                "null when height_m is given (give one of height_m or packing_fraction)")
        if self.height_m is None and self.packing_fraction is None:
            return replace(self, packing_fraction=DEFAULT_INSERTION_PACKING_FRACTION)
        return self


@dataclass(frozen=True, kw_only=True)
class FillStages:
    """A pour in batches: the grains, sampled as for one column, split into count batches in their sampled order;
    the first is placed in the insertion column, each next one in a column of its own just above the bed once the
    one before has landed (each batch's column is fill.column.height_m tall, or holds the batch at its
    packing_fraction). A wide PSD of soft grains needs this at full size: poured from one tall column, its
    coarse grains land fast enough on fines to overlap them by a third of their radius (Hertz)."""

    count: int = spec(Number(ge=1, le=MAX_STAGES, integer=True),
                      "number of batches (1: the whole fill in one column, falling together)", default=1)
    gap_m: float = spec(Number("m", ge=0.0, le=10.0),
                        "bottom of a later batch's column above the top of the highest grain already poured",
                        default=0.005)
    release_speed_mps: float = spec(Number("m/s", gt=0.0, le=100.0),
                                    "the next batch is placed once the grain speed that settle.max_speed_mps bounds "
                                    "(settle.speed_quantile) is below this, and the batch before has had the time to "
                                    "fall its column's height and the gap", default=0.1)
    max_interval_s: float = spec(Number("s", gt=0.0, le=1e3),
                                 "and at the latest this long after the batch before (a bed that keeps a few grains "
                                 "rolling still gets the next batch)", default=0.5)


SAMPLINGS = ("mixture", "per_class")


@dataclass(frozen=True, kw_only=True)
class Settle:
    """When the poured bed counts as settled: after min_time_s, the mean kinetic energy per grain below a threshold
    and no grain faster than max_speed_mps (or all but the fastest 1 - speed_quantile of them), both at every check
    for hold_time_s."""

    kinetic_energy_per_grain_j: float = spec(Number("J", gt=0.0, le=1.0),
                                             "settled below this mean kinetic energy per grain", default=1e-10)
    max_speed_mps: float = spec(Number("m/s", gt=0.0, le=100.0),
                                "and no grain faster than this (a few grains still falling onto a quiet bed)",
                                default=0.05)
    speed_quantile: float = spec(Number(gt=0.0, le=1.0),
                                 "which grain max_speed_mps bounds: 1 = the fastest; 0.99 lets the fastest 1 % move "
                                 "(fines wedged in grooves of a multimodal bed roll undamped without rolling "
                                 "resistance, long after the bed is still)", default=1.0)
    hold_time_s: float = spec(Number("s", ge=0.0, le=100.0),
                              "both must hold at every check for this long (not a momentary lull on impact)",
                              default=0.05)
    min_time_s: float = spec(Number("s", ge=0.0, le=1e3),
                             "do not test before this sim time (the grains start at rest, in the air)", default=0.1)
    max_time_s: float = spec(Number("s", gt=0.0, le=1e4), "give up settling (and report it) after this sim time",
                             default=3.0)

    def finish(self, path: str) -> "Settle":
        if not self.max_time_s > self.min_time_s:
            raise ScenarioError(f"{path}.max_time_s", self.max_time_s, f"> min_time_s = {self.min_time_s:g} s")
        return self


@dataclass(frozen=True, kw_only=True)
class Fill:
    """What is poured: a mass or a count of grains of one material, sampled from the PSD."""

    material: str = spec(NAME, "grain material (a key of materials)")
    mass_kg: Optional[float] = spec(Number("kg", gt=0.0), "sample mass (give mass_kg or count)", default=None,
                                    nullable=True)
    count: Optional[int] = spec(Number(ge=1, le=10**8, integer=True), "number of grains (give mass_kg or count)",
                                default=None, nullable=True)
    seed_offset: int = spec(Number(ge=0, le=2**31, integer=True),
                            "added to the scenario seed for sampling and placing the grains (another pour, same rest)",
                            default=0)
    sampling: str = spec(Choice(SAMPLINGS),
                         "how the grains are drawn from a PSD of several modes or sieve classes: mixture (one by one "
                         "from the mix: a small fill holds the classes' fractions only to its sampling noise, +-0.1 "
                         "for ~50 coarse grains) or per_class (each class to its own share of the mass or count, "
                         "then shuffled)", default="mixture")
    column: FillColumn = section(FillColumn, "insertion column")
    stages: FillStages = section(FillStages, "a pour in batches, each placed just above the bed (settle.min_time_s "
                                 "and max_time_s then count from the last batch)")
    settle: Settle = section(Settle, "settle criterion")

    def finish(self, path: str) -> "Fill":
        exactly_one(self, path, "mass_kg", "count")
        return self


@dataclass(frozen=True, kw_only=True)
class Tap:
    """The tap program: the machine's cycle (a preset or custom) and the schedule of volume readings."""

    profile: str = spec(Choice(PROFILE_NAMES), "preset name or custom", default="paper_3mm_4hz")
    amplitude_m: Optional[float] = spec(AMPLITUDE, "drop height (free-fall distance)", default=None, nullable=True,
                                        default_doc="the preset's (required for custom)")
    frequency_hz: Optional[float] = spec(FREQUENCY, "tap rate", default=None, nullable=True,
                                         default_doc="the preset's (required for custom)")
    lift_shape: Optional[str] = spec(Choice(LIFT_SHAPES), "how the cam lifts the container", default=None,
                                     nullable=True, default_doc="the preset's (cosine for custom)")
    lift_fraction: Optional[float] = spec(LIFT_FRACTION, "part of the cycle spent lifting", default=None,
                                          nullable=True, default_doc="the preset's (0.75 for custom)")
    impact_duration_s: Optional[float] = spec(IMPACT_DURATION, "the anvil stops the container in this time",
                                              default=None, nullable=True, default_doc="the preset's (0.001)")
    schedule: Tuple[int, ...] = spec(AscendingCounts(allow_empty=True),
                                     "cumulative tap counts at which the volume is read; [] = a pour-only "
                                     "experiment (no taps: the bulk reading is the result; extension_taps must be 0)",
                                     default=(10, 500, 1250))
    extension_taps: int = spec(Number(ge=0, le=10**6, integer=True),
                               "pharmacopoeia rule: after the schedule, repeat this many taps while the last two "
                               "readings differ by more than extension_tolerance_percent (0 = off)", default=1250)
    extension_tolerance_percent: float = spec(Number("%", gt=0.0, le=100.0),
                                              "100 |V_prev - V| / V_prev at or below which the volume is final",
                                              default=2.0)
    max_taps: int = spec(Number(ge=1, le=10**7, integer=True), "never more taps than this in all", default=10000)
    rest_before_reading_s: float = spec(
        REST_BEFORE_READING, "the plate stays at rest this long after the last tap before each scheduled reading (the "
        "schedule's and the extension's; not the reading after every tap), so the bed is read still, as a person "
        "reads the cylinder after the machine has stopped; later taps start that much later (0 = no rest)",
        default=DEFAULT_REST_BEFORE_READING_S)

    @property
    def pour_only(self) -> bool:
        """No taps at all: the experiment ends with the poured (bulk) bed."""
        return not self.schedule

    def finish(self, path: str) -> "Tap":
        if self.pour_only:
            if self.extension_taps != 0:
                raise ScenarioError(f"{path}.extension_taps", self.extension_taps,
                                    "0 when tap.schedule is empty (a pour-only experiment has no taps to extend)")
            return self
        if self.max_taps < self.schedule[-1]:
            raise ScenarioError(f"{path}.max_taps", self.max_taps,
                                f">= the last scheduled reading ({self.schedule[-1]} taps)")
        return self


@dataclass(frozen=True, kw_only=True)
class Measurement:
    """How the bed is read: slabs for the layer profile, and the margins excluded from the bulk packing fraction."""

    layer_thickness_m: Optional[float] = spec(Number("m", gt=0.0, le=1.0), "thickness of the profile's slabs",
                                              default=None, nullable=True, default_doc="1 x mean grain diameter")
    wall_exclusion_m: Optional[float] = spec(Number("m", ge=0.0, le=10.0), "bulk region keeps this far from the wall",
                                             default=None, nullable=True, default_doc="2 x mean grain diameter")
    bottom_exclusion_m: Optional[float] = spec(Number("m", ge=0.0, le=10.0),
                                               "bulk region starts this far above the base", default=None,
                                               nullable=True, default_doc="2 x mean grain diameter")
    surface_exclusion_m: Optional[float] = spec(Number("m", ge=0.0, le=10.0),
                                                "bulk region ends this far below the free surface", default=None,
                                                nullable=True, default_doc="2 x mean grain diameter")


@dataclass(frozen=True, kw_only=True)
class Outputs:
    """What the simulation publishes while it runs (sim-time periods)."""

    particle_publish_period_s: float = spec(Number("s", ge=0.0, le=1e3),
                                            "sim time between particle clouds (0 = never)", default=0.02)
    metrics_period_s: float = spec(Number("s", ge=0.0, le=1e3),
                                   "sim time between packing metrics (0 = only after each tap and reading)",
                                   default=0.1)


@dataclass(frozen=True, kw_only=True)
class TimeStep:
    """The integration time step: fixed, or a fraction of the engine's critical (stable) time step."""

    dt_s: Optional[float] = spec(Number("s", gt=0.0, le=1e-2), "fixed time step (the engine rejects one above its "
                                 "stable limit)", default=None, nullable=True)
    critical_fraction: Optional[float] = spec(Number(gt=0.0, le=1.0), "dt = this x the engine's critical_dt_s",
                                              default=None, nullable=True, default_doc="0.5 when dt_s is null")
    max_overlap_ratio: float = spec(Number(gt=0.0, le=0.5),
                                    "blow-up threshold of the engine: a contact overlap above this fraction of the "
                                    "smaller radius stops the run (a large grain pressing on a small one overlaps it "
                                    "by a larger fraction of its radius; an hourglass sets "
                                    "hourglass.discharge.max_overlap_ratio instead)", default=0.1)

    def finish(self, path: str) -> "TimeStep":
        if self.dt_s is not None and self.critical_fraction is not None:
            raise ScenarioError(f"{path}.critical_fraction", self.critical_fraction,
                                "null when dt_s is given (give one of dt_s or critical_fraction)")
        if self.dt_s is None and self.critical_fraction is None:
            return replace(self, critical_fraction=0.5)
        return self
