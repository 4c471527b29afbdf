"""The tapped runs several checks share: the two USP <616> methods (low and high drop) on the same bed of equal
spheres, scaled in quick mode, full size in full mode; their rested tap curves; and the tap curve of a run record.

A rested tap curve is the same bed and drop read still many times: the USP program reads the cylinder only at its
schedule (after tap.rest_before_reading_s of rest), and the reading after every other tap is taken at the end of
the tap's cycle, where a bed tapped at the scaled rates has not come to rest (at 8 Hz those readings lay 0.005-0.012
below the rested ones of the same run). A compaction law describes a bed at rest (Knight et al. read after every
tap, with the bed still), so the laws are fitted to rested readings: curve_variant reads the bed after a rest at
CURVE_READINGS tap counts spaced evenly in log(n) (fewer where rounding merges them: 13 for 40 taps), up to twice
the pharmacopoeia's last scheduled count.
"""
from __future__ import annotations

from typing import Dict, Tuple

import numpy as np

from vtap_validate.registry import QUICK, Context
from vtap_validate.run_cache import require_ok, variant

CURVE_READINGS = 16  # rested readings of a curve besides the poured one: enough for a 4-parameter law

METHODS = (("usp616_method2", "3 mm drop (USP method 2)"), ("usp616_method1", "14 mm drop (USP method 1)"))


def scenario_name(base: str, mode: str) -> str:
    return f"{base}_scaled" if mode == QUICK else base


def usp_runs(ctx: Context) -> Dict[str, Tuple[str, dict]]:
    """{base name: (label, run record)} for both methods."""
    return {base: (label, run_named(ctx, base)) for base, label in METHODS}


def run_named(ctx: Context, base: str) -> dict:
    """The record of scenarios/<base>[_scaled].yaml (RuntimeError if the engine stopped it)."""
    return require_ok(ctx.cache.run(ctx.scenario(scenario_name(base, ctx.mode))))


def curve_schedule(last_scheduled: int, max_taps: int, readings: int = CURVE_READINGS) -> Tuple[int, ...]:
    """Tap counts spaced evenly in log(n) from 1 to min(2 x last_scheduled, max_taps), distinct (so every count
    when there are fewer taps than readings)."""
    end = min(2 * int(last_scheduled), int(max_taps))
    counts = np.unique(np.rint(np.geomspace(1.0, end, readings)).astype(int))
    return tuple(int(c) for c in counts)


def curve_variant(scenario):
    """The scenario read after a rest at curve_schedule's counts (no extension rule: the schedule is the program)."""
    tap = scenario.tap
    schedule = curve_schedule(tap.schedule[-1], tap.max_taps)
    return variant(scenario, f"{scenario.name}_curve", {"tap.schedule": list(schedule), "tap.extension_taps": 0,
                                                         "tap.max_taps": schedule[-1]})


def curve_runs(ctx: Context) -> Dict[str, Tuple[str, dict]]:
    """{base name: (label, run record)} of both methods' rested tap curves."""
    return {base: (label, require_ok(ctx.cache.run(curve_variant(ctx.scenario(scenario_name(base, ctx.mode))))))
            for base, label in METHODS}


def rested_curve(record: dict, key: str = "packing_fraction") -> Tuple[np.ndarray, np.ndarray]:
    """(tap counts, values) of the bed at rest: the poured bed (tap 0) and the program's readings, which came after
    the scenario's rest."""
    n, values = curve(record, key)
    wanted = [0] + [int(t) for t in record["report"]["reading_taps"]]
    missing = sorted(set(wanted) - set(n.tolist()))
    if missing:
        raise ValueError(f"the run of {record['scenario']} lacks the readings of taps {missing}")
    index = np.searchsorted(n, wanted)
    return n[index], values[index]


def curve(record: dict, key: str = "packing_fraction") -> Tuple[np.ndarray, np.ndarray]:
    """(tap counts, values) of a run: key packing_fraction (apparent, what the cylinder reads) or
    bulk_packing_fraction (exact, away from wall, floor and surface)."""
    t = record["taps"]
    return np.asarray(t["tap_index"], dtype=np.float64), np.asarray(t[key], dtype=np.float64)


def r_squared(y: np.ndarray, predicted: np.ndarray) -> float:
    ss_res = float(np.sum((y - predicted) ** 2))
    ss_tot = float(np.sum((y - np.mean(y)) ** 2))
    return 1.0 - ss_res / ss_tot if ss_tot > 0 else float("nan")
