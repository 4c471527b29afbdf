"""A scenario with some fields changed by dotted path: the variants validation sweeps and experiment sweeps run."""
from __future__ import annotations

import copy
from typing import Any, Mapping

from vtap_scenario.scenario import Scenario, from_mapping


def with_changes(scenario: Scenario, name: str, changes: Mapping[str, Any]) -> Scenario:
    """The scenario with dotted-path changes ({"container.diameter_m": 0.014, ...}) under a new name, validated.
    Setting fill.count clears fill.mass_kg and the other way round (the fill is given by one of them)."""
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
    return from_mapping(data)
