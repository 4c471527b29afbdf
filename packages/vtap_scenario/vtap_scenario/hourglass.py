"""The hourglass scenario kind: a glass of two cylinders joined by two cones at a circular orifice, filled from the
top, opened, and watched while it discharges (optionally turned over part way: rotating gravity).

    >>> import vtap_scenario
    >>> s = vtap_scenario.load_hourglass("scenarios/hourglass/uniform.yaml")
    >>> s.hourglass.glass.orifice_diameter_m, s.hourglass.glass.orifice_to_grain_ratio(s.psd.mean_diameter_m)

A file is an hourglass scenario when it has a top-level `hourglass:` section (is_hourglass_mapping); it shares the
materials, psd, fill and time_step sections with the tap scenarios (sections.py) and adds the glass, the discharge
record, the clog detector and the reversal. The same field declarations parse, normalise and document it
(docs/scenario-schema.md, "Hourglass scenarios").

Container frame: z = 0 at the orifice; the upper cone rises from the orifice to the upper cylinder, the lower bulb is
the mirror image (the glass is symmetric, so it can be turned over).
"""
from __future__ import annotations

import math
import os
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any, Dict, Mapping, Optional, Tuple, Union

from vtap_scenario.errors import ScenarioError, did_you_mean
from vtap_scenario.psd_schema import Psd, parse_psd
from vtap_scenario.scenario import CONTACT_MODELS, parse_materials
from vtap_scenario.schema_fields import (Choice, Number, Text, custom, parse_dataclass, section, spec, to_plain)
from vtap_scenario.sections import NAME, Fill, TimeStep
from vtap_scenario.tap_profile import GRAVITY, STANDARD_GRAVITY_MPS2
from vtap_scenario.yaml_io import dump_yaml, parse_yaml

MIN_HALF_ANGLE_DEG = 5.0   # steeper is a tube, not a funnel
MAX_HALF_ANGLE_DEG = 85.0  # flatter leaves a cone too short for the engine's frustum (z_top > z_bottom)


@dataclass(frozen=True, kw_only=True)
class Glass:
    """The glass: a cylinder of cylinder_diameter_m above a cone (half-angle from the vertical axis) that narrows to
    the orifice, and the mirror image below. Grains are poured into the upper cylinder with the orifice shut."""

    cylinder_diameter_m: float = spec(Number("m", gt=0.0, le=10.0), "inner diameter of both cylinders (the bulbs)")
    cone_half_angle_deg: float = spec(Number("deg", ge=MIN_HALF_ANGLE_DEG, le=MAX_HALF_ANGLE_DEG),
                                      "half-angle of the cones, measured from the vertical axis (90 would be a flat "
                                      "bottom)")
    orifice_diameter_m: float = spec(Number("m", gt=0.0, le=10.0), "diameter of the circular orifice (the neck)")
    cylinder_height_m: Optional[float] = spec(Number("m", gt=0.0, le=100.0), "height of each cylinder", default=None,
                                              nullable=True,
                                              default_doc="the fill's insertion column plus one largest grain")
    material: str = spec(NAME, "wall material (a key of materials)")

    def finish(self, path: str) -> "Glass":
        if not self.orifice_diameter_m < self.cylinder_diameter_m:
            raise ScenarioError(f"{path}.orifice_diameter_m", self.orifice_diameter_m,
                                f"< cylinder_diameter_m = {self.cylinder_diameter_m:g} m")
        return self

    @property
    def cone_height_m(self) -> float:
        """Height of each cone, from the orifice to the cylinder."""
        return 0.5 * (self.cylinder_diameter_m - self.orifice_diameter_m) / math.tan(
            math.radians(self.cone_half_angle_deg))

    def orifice_to_grain_ratio(self, grain_diameter_m: float) -> float:
        """D0 / d."""
        return self.orifice_diameter_m / grain_diameter_m


@dataclass(frozen=True, kw_only=True)
class Discharge:
    """How long the open glass is watched and how the discharge is recorded and fitted."""

    duration_s: float = spec(Number("s", gt=0.0, le=1e4),
                             "longest sim time after opening (the run also ends when the upper bulb is empty or "
                             "after a lasting clog)")
    sample_period_s: float = spec(Number("s", gt=0.0, le=1.0),
                                  "sim time between records of the counting plane (discharged mass vs time)",
                                  default=0.005)
    rate_bin_s: float = spec(Number("s", gt=0.0, le=10.0),
                             "width of the time bins of the plotted mass flow rate", default=0.05)
    steady_from_fraction: float = spec(Number(ge=0.0, lt=1.0),
                                       "the steady-rate fit starts when this fraction of the fill has passed (skips "
                                       "the start-up transient)", default=0.1)
    steady_to_fraction: float = spec(Number(gt=0.0, le=1.0),
                                     "and ends when this fraction has passed (before the bed gets shallower than the "
                                     "cylinder is wide, where Janssen screening fails)", default=0.6)
    max_speed_mps: float = spec(Number("m/s", gt=0.0, le=100.0),
                                "fastest impact expected (grains dropping into the lower bulb): sizes dt (the "
                                "engine's max_impact_speed_mps)", default=2.0)
    max_overlap_ratio: float = spec(Number(gt=0.0, le=0.5),
                                    "blow-up threshold of the engine: overlap / smaller radius", default=0.2)

    def finish(self, path: str) -> "Discharge":
        if not self.steady_to_fraction > self.steady_from_fraction:
            raise ScenarioError(f"{path}.steady_to_fraction", self.steady_to_fraction,
                                f"> steady_from_fraction = {self.steady_from_fraction:g}")
        return self


@dataclass(frozen=True, kw_only=True)
class Clog:
    """Clog detector: no grain crosses the orifice for no_flow_time_s while grains remain above it."""

    no_flow_time_s: float = spec(Number("s", gt=0.0, le=100.0),
                                 "a clog is this long without a net crossing of the orifice (grains remaining above)",
                                 default=0.2)
    give_up_after_s: float = spec(Number("s", gt=0.0, le=1e4),
                                  "end the run when a clog has lasted this long (no resumption without vibration)",
                                  default=0.5)

    def finish(self, path: str) -> "Clog":
        if not self.give_up_after_s >= self.no_flow_time_s:
            raise ScenarioError(f"{path}.give_up_after_s", self.give_up_after_s,
                                f">= no_flow_time_s = {self.no_flow_time_s:g} s")
        return self


@dataclass(frozen=True, kw_only=True)
class Reversal:
    """Turning the glass over: gravity rotates by 180 degrees about a horizontal axis (y) in rotation_time_s."""

    at_time_s: float = spec(Number("s", gt=0.0, le=1e4), "sim time after opening at which the turn starts")
    rotation_time_s: float = spec(Number("s", gt=0.0, le=100.0),
                                  "duration of the turn (fast: a flip; slow: the grains slide as it turns)")
    run_after_s: float = spec(Number("s", gt=0.0, le=1e4), "how long the flow is recorded after the turn")


SWEEP_RATIO = Number(ge=1.0, le=100.0)


def _parse_sweep(data: Any, path: str) -> Optional[Tuple[float, ...]]:
    """null, or a non-empty strictly ascending list of orifice / mean grain diameter ratios."""
    if data is None:
        return None
    allowed = "null or a non-empty, strictly ascending list of numbers in [1, 100]"
    if not isinstance(data, list) or not data:
        raise ScenarioError(path, data, allowed)
    out: list = []
    for i, v in enumerate(data):
        x = SWEEP_RATIO.parse(v, f"{path}[{i}]")
        if out and not x > out[-1]:
            raise ScenarioError(f"{path}[{i}]", v, f"> {out[-1]:g} (the list must be strictly ascending)")
        out.append(x)
    return tuple(out)


def _parse_reversal(data: Any, path: str) -> Optional[Reversal]:
    return None if data is None else parse_dataclass(Reversal, data, path)


@dataclass(frozen=True, kw_only=True)
class HourglassSection:
    """The glass, what is recorded, the clog detector and the optional reversal."""

    glass: Glass = section(Glass, "glass geometry", required=True)
    discharge: Discharge = section(Discharge, "discharge record", required=True)
    clog: Clog = section(Clog, "clog detector")
    reversal: Optional[Reversal] = custom(_parse_reversal, "turn the glass over part way (rotating gravity)",
                                          "null or a mapping with at_time_s, rotation_time_s, run_after_s",
                                          default=None, default_doc="null (no reversal)")
    orifice_sweep: Optional[Tuple[float, ...]] = custom(
        _parse_sweep, "orifice / mean grain diameter ratios D0/d to run one after the other (each a copy of this "
        "scenario with glass.orifice_diameter_m = ratio x the PSD's mean diameter), for the Beverloo fit",
        "null or a non-empty, strictly ascending list of numbers in [1, 100]", default=None,
        default_doc="null (one run at glass.orifice_diameter_m)")

    def to_dict(self) -> Dict[str, Any]:
        return {"glass": to_plain(self.glass), "discharge": to_plain(self.discharge), "clog": to_plain(self.clog),
                "reversal": to_plain(self.reversal) if self.reversal is not None else None,
                "orifice_sweep": list(self.orifice_sweep) if self.orifice_sweep is not None else None}


@dataclass(frozen=True, kw_only=True)
class HourglassScenario:
    """A validated hourglass experiment (load_hourglass). fill.column.z_bottom_m counts from the top of the upper
    cone (the cylinder's bottom)."""

    name: Optional[str] = spec(NAME, "identifier of the experiment (output files)", default=None, nullable=True,
                               default_doc="the file name without .yaml ('hourglass' for text)")
    description: str = spec(Text(), "what the experiment is, for people", default="")
    seed: int = spec(Number(ge=0, lt=2**63, integer=True), "random seed: same scenario + seed = same results",
                     default=1)
    gravity_mps2: float = spec(GRAVITY, "magnitude of gravity, along -z before any reversal",
                               default=STANDARD_GRAVITY_MPS2)
    contact_model: str = spec(Choice(CONTACT_MODELS), "grain contact law", default="hertz_mindlin")
    materials: Dict[str, Any] = custom(parse_materials, "named materials, referenced by name",
                                       "a non-empty mapping of material name -> material fields")
    psd: Psd = custom(parse_psd, "particle-size distribution of the fill (vtap_engine.psd kinds)",
                      "a mapping with kind and the kind's fields")
    fill: Fill = section(Fill, "the pour into the upper bulb", required=True)
    hourglass: HourglassSection = section(HourglassSection, "the glass and the discharge", required=True)
    time_step: TimeStep = section(TimeStep, "integration time step")

    def finish(self, path: str) -> "HourglassScenario":
        del path
        glass = self.hourglass.glass
        for field, name in (("hourglass.glass.material", glass.material), ("fill.material", self.fill.material)):
            if name not in self.materials:
                hint = did_you_mean(name, self.materials)
                raise ScenarioError(field, name, "a key of materials: " + ", ".join(self.materials),
                                    f"unknown material, did you mean {hint!r}" if hint else "unknown material")
        if self.time_step.max_overlap_ratio != TimeStep().max_overlap_ratio:
            # one threshold per run: the discharge's (the fill and the flow share the world)
            raise ScenarioError("time_step.max_overlap_ratio", self.time_step.max_overlap_ratio,
                                "left out in an hourglass scenario (set hourglass.discharge.max_overlap_ratio)")
        if self.fill.stages.count != 1:
            # the upper bulb is filled from one column (vtap_hourglass.filling); the batches are the tap pour's
            raise ScenarioError("fill.stages.count", self.fill.stages.count, "1 in an hourglass scenario (the glass "
                                "is filled in one column)")
        d_max = self.psd.max_diameter_m
        if not d_max < glass.cylinder_diameter_m:
            raise ScenarioError("hourglass.glass.cylinder_diameter_m", glass.cylinder_diameter_m,
                                f"> the largest grain ({d_max:g} m)")
        sweep = self.hourglass.orifice_sweep
        if sweep is not None:
            widest = sweep[-1] * self.psd.mean_diameter_m
            if not widest < glass.cylinder_diameter_m:
                raise ScenarioError(f"hourglass.orifice_sweep[{len(sweep) - 1}]", sweep[-1],
                                    f"< {glass.cylinder_diameter_m / self.psd.mean_diameter_m:.4g} (the orifice "
                                    "must stay narrower than the cylinder)")
        return self

    def sweep_points(self) -> Tuple["HourglassScenario", ...]:
        """One scenario per orifice_sweep ratio (named <name>_D0d<ratio>, no sweep left), or (self,) without one."""
        hg = self.hourglass
        if hg.orifice_sweep is None:
            return (self,)
        d = self.psd.mean_diameter_m
        out = []
        for ratio in hg.orifice_sweep:
            glass = replace(hg.glass, orifice_diameter_m=float(ratio) * d)
            out.append(replace(self, name=f"{self.name}_D0d{ratio:g}",
                               hourglass=replace(hg, glass=glass, orifice_sweep=None)))
        return tuple(out)

    @property
    def grain_material(self) -> Any:
        return self.materials[self.fill.material]

    @property
    def wall_material(self) -> Any:
        return self.materials[self.hourglass.glass.material]

    @property
    def fill_seed(self) -> int:
        return self.seed + self.fill.seed_offset

    @property
    def orifice_to_grain_ratio(self) -> float:
        """D0 / <d> with the PSD's number-mean diameter."""
        return self.hourglass.glass.orifice_to_grain_ratio(self.psd.mean_diameter_m)

    def with_seed(self, seed: int) -> "HourglassScenario":
        """The same experiment with another seed (a clogging-probability series)."""
        Number(ge=0, lt=2**63, integer=True).parse(seed, "seed")
        return replace(self, seed=int(seed))

    def to_dict(self) -> Dict[str, Any]:
        return {name: to_plain(getattr(self, name)) for name in _FIELD_ORDER}

    def to_yaml(self) -> str:
        """The normal form: all fields, defaults filled, fixed order; load_hourglass(to_yaml()) == self."""
        return dump_yaml(self.to_dict())


_FIELD_ORDER = ("name", "description", "seed", "gravity_mps2", "contact_model", "materials", "psd", "fill",
                "hourglass", "time_step")


def is_hourglass_mapping(data: Any) -> bool:
    """True for parsed YAML with a top-level hourglass section (the scenario kind run by `vtap hourglass`)."""
    return isinstance(data, Mapping) and "hourglass" in data


def hourglass_from_mapping(data: Any, default_name: Optional[str] = None) -> HourglassScenario:
    if not isinstance(data, Mapping):
        raise ScenarioError("<scenario>", data, "a mapping with the hourglass scenario's sections (materials, psd, "
                                                "fill, hourglass, ...)")
    s = parse_dataclass(HourglassScenario, data, "")
    if s.name is None:
        ok = default_name is not None
        if ok:
            try:
                NAME.parse(default_name, "name")
            except ScenarioError:
                ok = False
        s = replace(s, name=default_name if ok else "hourglass")
    return s


def load_hourglass(path_or_text: Union[str, os.PathLike]) -> HourglassScenario:
    """Load and validate an hourglass scenario (a file path, or YAML text when it has more than one line). Raises
    ScenarioError naming the first bad field (dotted path), its value and what is allowed."""
    if isinstance(path_or_text, os.PathLike) or (isinstance(path_or_text, str) and "\n" not in path_or_text):
        path = Path(path_or_text)
        try:
            text = path.read_text(encoding="utf-8")
        except OSError as exc:
            raise ScenarioError("<file>", str(path), "a readable scenario file", exc.strerror or str(exc)) from None
        return hourglass_from_mapping(parse_yaml(text), default_name=path.stem)
    if not isinstance(path_or_text, str):
        raise ScenarioError("<scenario>", path_or_text, "YAML text or a file path")
    return hourglass_from_mapping(parse_yaml(path_or_text))


def section_classes() -> Tuple[Tuple[str, type], ...]:
    """(prefix, class) of the hourglass section and its subsections, for the generated schema page."""
    return (("hourglass.", HourglassSection), ("hourglass.reversal.", Reversal))
