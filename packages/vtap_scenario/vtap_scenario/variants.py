"""A scenario with some fields changed by dotted path: the variants validation sweeps and experiment sweeps run."""
from __future__ import annotations

import copy
from typing import Any, Mapping, TypeVar, Union

from vtap_scenario.hourglass import HourglassScenario, hourglass_from_mapping, is_hourglass_mapping
from vtap_scenario.scenario import Scenario, from_mapping
from vtap_scenario.yaml_io import parse_yaml

AnyScenario = TypeVar("AnyScenario", Scenario, HourglassScenario)


def with_changes(scenario: AnyScenario, name: str, changes: Mapping[str, Any]) -> AnyScenario:
    """The scenario (a tap test or an hourglass) with dotted-path changes ({"container.diameter_m": 0.014, ...})
    under a new name, validated as its kind. Setting fill.count clears fill.mass_kg and the other way round (the
    fill is given by one of them)."""
    data = copy.deepcopy(scenario.to_dict())
    for path, value in changes.items():
        node = data
        keys = path.split(".")
        for k in keys[:-1]:
            if not isinstance(node, dict) or k not in node:
                raise KeyError(f"{path}: the scenario has no field {k!r} there")
            node = node[k]
        node[keys[-1]] = value
    if "fill.mass_kg" in changes:
        data["fill"]["count"] = None
    if "fill.count" in changes:
        data["fill"]["mass_kg"] = None
    data["name"] = name
    return hourglass_from_mapping(data) if isinstance(scenario, HourglassScenario) else from_mapping(data)


def load_any(text: str) -> Union[Scenario, HourglassScenario]:
    """A tap-test scenario or an hourglass scenario (a top-level hourglass: section), from YAML text."""
    data = parse_yaml(text)
    return hourglass_from_mapping(data) if is_hourglass_mapping(data) else from_mapping(data)
