"""The tapped runs several checks share: the two USP <616> methods (low and high drop) on the same bed of equal
spheres, scaled in quick mode, full size in full mode; and the tap curve of a run record."""
from __future__ import annotations

from typing import Dict, Tuple

import numpy as np

from vtap_validate.registry import QUICK, Context
from vtap_validate.run_cache import require_ok

METHODS = (("usp616_method2", "3 mm drop (USP method 2)"), ("usp616_method1", "14 mm drop (USP method 1)"))


def scenario_name(base: str, mode: str) -> str:
    return f"{base}_scaled" if mode == QUICK else base


def usp_runs(ctx: Context) -> Dict[str, Tuple[str, dict]]:
    """{base name: (label, run record)} for both methods."""
    return {base: (label, run_named(ctx, base)) for base, label in METHODS}


def run_named(ctx: Context, base: str) -> dict:
    """The record of scenarios/<base>[_scaled].yaml (RuntimeError if the engine stopped it)."""
    return require_ok(ctx.cache.run(ctx.scenario(scenario_name(base, ctx.mode))))


def curve(record: dict, key: str = "packing_fraction") -> Tuple[np.ndarray, np.ndarray]:
    """(tap counts, values) of a run: key packing_fraction (apparent, what the cylinder reads) or
    bulk_packing_fraction (exact, away from wall, floor and surface)."""
    t = record["taps"]
    return np.asarray(t["tap_index"], dtype=np.float64), np.asarray(t[key], dtype=np.float64)


def r_squared(y: np.ndarray, predicted: np.ndarray) -> float:
    ss_res = float(np.sum((y - predicted) ** 2))
    ss_tot = float(np.sum((y - np.mean(y)) ** 2))
    return 1.0 - ss_res / ss_tot if ss_tot > 0 else float("nan")
