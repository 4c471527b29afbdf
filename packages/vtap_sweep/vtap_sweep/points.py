"""The points of a sweep: every combination (or zip) of the parameter values, times the seeds.

A point's id is a hash of its changes, its seed, the sweep's fixed changes (`set:`) and the base scenario's normal
form, so the same point keeps its id (and its output directory) when the sweep file is edited around it, which is
what makes a rerun skip the finished points, and an edit of the base scenario (or of `set:`) makes every point new.
"""
from __future__ import annotations

import hashlib
import itertools
import json
from dataclasses import dataclass, field
from typing import Any, Dict, List

from vtap_sweep.sweep_file import SweepFile


@dataclass(frozen=True)
class Point:
    changes: Dict[str, Any]   # dotted path -> value, the varied parameters
    seed: int
    fixed: Dict[str, Any] = field(default_factory=dict)   # the sweep's `set:` changes, the same for every point
    base_key: str = ""        # hash of the base scenario's normal form: editing the base makes new points

    @property
    def point_id(self) -> str:
        data: Dict[str, Any] = {"changes": self.changes, "seed": self.seed}
        if self.fixed:
            data["fixed"] = self.fixed
        if self.base_key:
            data["base"] = self.base_key
        key = json.dumps(data, sort_keys=True, default=str)
        return hashlib.sha256(key.encode()).hexdigest()[:12]

    @property
    def all_changes(self) -> Dict[str, Any]:
        return {**self.fixed, **self.changes}


def base_key(base: Any) -> str:
    """The base scenario's identity: its normal form (defaults filled, comments gone), hashed."""
    return hashlib.sha256(base.to_yaml().encode()).hexdigest()[:16]


def expand(sweep: SweepFile, base: str = "") -> List[Point]:
    """The points; `base` is base_key() of the base scenario (empty: ids from the changes and seeds alone)."""
    paths = [p.path for p in sweep.parameters]
    if sweep.combine == "zip":
        combos = list(zip(*(p.values for p in sweep.parameters), strict=True))
    else:
        combos = list(itertools.product(*(p.values for p in sweep.parameters)))
    points = [Point(dict(zip(paths, combo, strict=True)), seed, dict(sweep.fixed), base)
              for combo in combos for seed in sweep.seeds]
    ids = [p.point_id for p in points]
    if len(set(ids)) != len(ids):
        raise ValueError("two points of the sweep are identical (a parameter lists a value twice?)")
    return points
