"""The points of a sweep: every combination (or zip) of the parameter values, times the seeds.

A point's id is a hash of its changes and seed, so the same point keeps its id (and its output directory) when the
sweep file is edited around it: that is what makes a rerun skip the finished points.
"""
from __future__ import annotations

import hashlib
import itertools
import json
from dataclasses import dataclass
from typing import Any, Dict, List

from vtap_sweep.sweep_file import SweepFile


@dataclass(frozen=True)
class Point:
    changes: Dict[str, Any]   # dotted path -> value
    seed: int

    @property
    def point_id(self) -> str:
        key = json.dumps({"changes": self.changes, "seed": self.seed}, sort_keys=True, default=str)
        return hashlib.sha256(key.encode()).hexdigest()[:12]


def expand(sweep: SweepFile) -> List[Point]:
    paths = [p.path for p in sweep.parameters]
    if sweep.combine == "zip":
        combos = list(zip(*(p.values for p in sweep.parameters), strict=True))
    else:
        combos = list(itertools.product(*(p.values for p in sweep.parameters)))
    points = [Point(dict(zip(paths, combo, strict=True)), seed) for combo in combos for seed in sweep.seeds]
    ids = [p.point_id for p in points]
    if len(set(ids)) != len(ids):
        raise ValueError("two points of the sweep are identical (a parameter lists a value twice?)")
    return points
