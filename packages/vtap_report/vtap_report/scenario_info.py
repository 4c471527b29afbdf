"""What a recording says about its experiment: the scenario text and the container it describes.

The recorder stores the scenario as MCAP metadata (a record named like 'vtap.scenario') or as an attachment; either
is accepted, under any key, as long as the text is a scenario YAML (it has a `container` mapping). CLI arguments
fill in what the bag does not say.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Dict, Optional

import yaml


@dataclass(frozen=True)
class ContainerGeometry:
    """The cylinder (closed bottom at the container frame's z = 0, axis along z through x = y = 0) [m]."""
    diameter_m: float
    height_m: float


def _as_scenario(text: str) -> Optional[Dict[str, Any]]:
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError:
        return None
    return data if isinstance(data, dict) and isinstance(data.get("container"), dict) else None


def find_scenario(metadata: Dict[str, Dict[str, str]], attachments: Dict[str, bytes]) -> Optional[Dict[str, Any]]:
    """The scenario mapping from the bag's metadata records or attachments, preferring names with 'scenario'."""
    candidates = []
    for name, record in metadata.items():
        for key, value in record.items():
            candidates.append(("scenario" in name.lower() or "scenario" in key.lower(), value))
    for name, data in attachments.items():
        try:
            candidates.append(("scenario" in name.lower(), data.decode("utf-8")))
        except UnicodeDecodeError:
            continue
    for _, text in sorted(candidates, key=lambda c: not c[0]):
        scenario = _as_scenario(text)
        if scenario is not None:
            return scenario
    return None


def container_geometry(scenario: Optional[Dict[str, Any]], diameter_m: Optional[float] = None,
                       height_m: Optional[float] = None) -> Optional[ContainerGeometry]:
    """CLI values win over the scenario's; None when neither gives a diameter."""
    c = (scenario or {}).get("container", {}) or {}
    d = diameter_m if diameter_m is not None else c.get("diameter_m")
    h = height_m if height_m is not None else c.get("height_m")
    if d is None:
        return None
    try:
        d = float(d)
        h = float(h) if h is not None else d
    except (TypeError, ValueError) as exc:
        raise ValueError(f"container.diameter_m / container.height_m: not numbers ({d!r}, {h!r})") from exc
    if not (d > 0 and h > 0):
        raise ValueError(f"container.diameter_m = {d!r}, container.height_m = {h!r}; allowed: > 0 [m]")
    return ContainerGeometry(diameter_m=d, height_m=h)
