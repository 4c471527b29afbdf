"""The scenario: one experiment (container, materials, PSD, fill, tap program, measurement, outputs), validated.

    >>> import vtap_scenario
    >>> s = vtap_scenario.load("scenarios/default.yaml")
    >>> s.fill.mass_kg, s.tap_profile().frequency_hz
    >>> text = s.to_yaml()          # normal form: every default filled in; load(text) == s

Every number is SI and says its unit in its name. Defaults are filled in at load, so the normalised text is the
complete experiment (what a report and a recording store).
"""
from __future__ import annotations

import os
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any, Dict, Mapping, Optional, Union

from vtap_scenario import feasibility
from vtap_scenario.errors import ScenarioError
from vtap_scenario.psd_schema import Psd, parse_psd
from vtap_scenario.schema_fields import Choice, Number, Text, custom, parse_dataclass, section, spec, to_plain
from vtap_scenario.sections import (NAME, Container, Fill, Material, Measurement, Outputs, Tap, TimeStep)
from vtap_scenario.tap_profile import GRAVITY, STANDARD_GRAVITY_MPS2, TapProfile, resolve_profile
from vtap_scenario.yaml_io import dump_yaml, parse_yaml

CONTACT_MODELS = ("hertz_mindlin", "linear")


def parse_materials(data: Any, path: str) -> Dict[str, Material]:
    if not isinstance(data, Mapping) or not data:
        raise ScenarioError(path, data, "a non-empty mapping of material name -> material fields")
    out = {}
    for name, fields in data.items():
        NAME.parse(name, f"{path}.{name}")
        out[name] = parse_dataclass(Material, fields, f"{path}.{name}")
    return out


@dataclass(frozen=True, kw_only=True)
class Scenario:
    """A validated experiment. Build it with load(); every field is filled (no None left except alternatives not
    chosen: fill.mass_kg / fill.count, fill.column.height_m / packing_fraction, time_step.dt_s / critical_fraction)."""

    name: Optional[str] = spec(NAME, "identifier of the experiment (reports, recordings)", default=None,
                               nullable=True, default_doc="the file name without .yaml ('scenario' for text)")
    description: str = spec(Text(), "what the experiment is, for people", default="")
    seed: int = spec(Number(ge=0, lt=2**63, integer=True), "random seed: same scenario + seed = same results",
                     default=1)
    gravity_mps2: float = spec(GRAVITY, "magnitude of gravity, along -z (the tapper's free fall uses the same g)",
                               default=STANDARD_GRAVITY_MPS2)
    contact_model: str = spec(Choice(CONTACT_MODELS), "grain contact law", default="hertz_mindlin")
    materials: Dict[str, Material] = custom(parse_materials, "named materials, referenced by name",
                                            "a non-empty mapping of material name -> material fields")
    container: Container = section(Container, "the graduated cylinder", required=True)
    psd: Psd = custom(parse_psd, "particle-size distribution of the fill (vtap_engine.psd kinds)",
                      "a mapping with kind and the kind's fields")
    fill: Fill = section(Fill, "the pour", required=True)
    tap: Tap = section(Tap, "the tap program")
    measurement: Measurement = section(Measurement, "how the bed is read")
    outputs: Outputs = section(Outputs, "publishing periods")
    time_step: TimeStep = section(TimeStep, "integration time step")

    def finish(self, path: str) -> "Scenario":
        del path
        feasibility.check_material_references(self)
        s = replace(self, tap=_resolved_tap(self.tap, self.gravity_mps2), measurement=_measurement(self))
        feasibility.check_all(s)
        return s

    # ---- conveniences for the nodes ---------------------------------------------------------------------------
    def tap_profile(self) -> TapProfile:
        """The machine's cycle, validated (vtap_tapper.tap_profiles turns it into container motion)."""
        t = self.tap
        return resolve_profile(t.profile, amplitude_m=t.amplitude_m, frequency_hz=t.frequency_hz,
                               lift_shape=t.lift_shape, lift_fraction=t.lift_fraction,
                               impact_duration_s=t.impact_duration_s, gravity_mps2=self.gravity_mps2,
                               field_prefix="tap.")

    @property
    def pour_only(self) -> bool:
        """tap.schedule is empty: pour, settle and read the bulk volume; no tap program."""
        return self.tap.pour_only

    @property
    def grain_material(self) -> Material:
        return self.materials[self.fill.material]

    @property
    def wall_material(self) -> Material:
        return self.materials[self.container.material]

    @property
    def fill_seed(self) -> int:
        """Seed for sampling and placing the grains."""
        return self.seed + self.fill.seed_offset

    def to_dict(self) -> Dict[str, Any]:
        return {name: to_plain(getattr(self, name)) for name in _FIELD_ORDER}

    def to_yaml(self) -> str:
        """The normal form: all fields, defaults filled, fixed order; load(to_yaml()) == self."""
        return dump_yaml(self.to_dict())


_FIELD_ORDER = ("name", "description", "seed", "gravity_mps2", "contact_model", "materials", "container", "psd",
                "fill", "tap", "measurement", "outputs", "time_step")


def _resolved_tap(tap: Tap, gravity_mps2: float) -> Tap:
    # Fill the preset's values in, so the normal form states the whole cycle; resolve_profile validates the cycle.
    p = resolve_profile(tap.profile, amplitude_m=tap.amplitude_m, frequency_hz=tap.frequency_hz,
                        lift_shape=tap.lift_shape, lift_fraction=tap.lift_fraction,
                        impact_duration_s=tap.impact_duration_s, gravity_mps2=gravity_mps2, field_prefix="tap.")
    return replace(tap, amplitude_m=p.amplitude_m, frequency_hz=p.frequency_hz, lift_shape=p.lift_shape,
                   lift_fraction=p.lift_fraction, impact_duration_s=p.impact_duration_s)


def _measurement(s: Scenario) -> Measurement:
    d = s.psd.mean_diameter_m
    m = s.measurement
    return replace(m,
                   layer_thickness_m=m.layer_thickness_m if m.layer_thickness_m is not None else d,
                   wall_exclusion_m=m.wall_exclusion_m if m.wall_exclusion_m is not None else 2 * d,
                   bottom_exclusion_m=m.bottom_exclusion_m if m.bottom_exclusion_m is not None else 2 * d,
                   surface_exclusion_m=m.surface_exclusion_m if m.surface_exclusion_m is not None else 2 * d)


def _is_path(source: Union[str, os.PathLike]) -> bool:
    """A PathLike, or a one-line string naming a .yaml/.yml or an existing file; anything else is YAML text."""
    return isinstance(source, os.PathLike) or (isinstance(source, str) and "\n" not in source and (
        source.endswith((".yaml", ".yml")) or os.path.isfile(source)))


def load(path_or_text: Union[str, os.PathLike]) -> Scenario:
    """Load and validate a scenario from a file path or from YAML text. Raises ScenarioError (a ValueError) naming
    the first bad field (dotted path), its value and what is allowed."""
    return load_file(path_or_text) if _is_path(path_or_text) else load_text(path_or_text)  # type: ignore[arg-type]


def load_file(path: Union[str, os.PathLike]) -> Scenario:
    """Load a scenario file (the LoadScenario service's scenario_path); the name defaults to the file's stem."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise ScenarioError("<file>", str(path), "a readable scenario file", exc.strerror or str(exc)) from None
    return from_mapping(parse_yaml(text), default_name=path.stem)


def load_text(text: str) -> Scenario:
    """Load a scenario from YAML text (the LoadScenario service's scenario_yaml), never treating it as a path."""
    if not isinstance(text, str):
        raise ScenarioError("<scenario>", text, "YAML text")
    return from_mapping(parse_yaml(text))


def from_mapping(data: Any, default_name: Optional[str] = None) -> Scenario:
    """Validate already-parsed YAML data (a mapping)."""
    if not isinstance(data, Mapping):
        raise ScenarioError("<scenario>", data, "a mapping with the scenario's sections (container, materials, psd, "
                                                "fill, ...)")
    s = parse_dataclass(Scenario, data, "")
    if s.name is None:
        name = default_name if default_name and _valid_name(default_name) else "scenario"
        s = replace(s, name=name)
    return s


def _valid_name(name: str) -> bool:
    try:
        NAME.parse(name, "name")
        return True
    except ScenarioError:
        return False


def parse_fill(data: Any, path: str = "fill") -> Fill:
    """A fill section on its own (the Pour action's fill_yaml): structure and ranges; the simulation checks that it
    fits its container."""
    if isinstance(data, str):
        data = parse_yaml(data)
    return parse_dataclass(Fill, data, path)


def load_psd(data: Any, path: str = "psd") -> Psd:
    """A psd section on its own (the Pour action's psd_yaml), text or mapping."""
    if isinstance(data, str):
        data = parse_yaml(data)
    return parse_psd(data, path)
