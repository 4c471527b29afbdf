"""The numbers a tapped-density tester prints at the end (USP <616>, Ph. Eur. 2.9.34; flow scale of USP <1174>).

    bulk density     m / V0, V0 = the volume read before the first tap (the reading at tap 0)
    tapped density   m / Vf, Vf = the last reading
    Hausner ratio    V0 / Vf
    Carr index       100 (V0 - Vf) / V0  [%]  (compressibility index)
    flow character   from the Carr index, USP <1174> table 2
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Sequence, Tuple

# USP <1174> table 2: compressibility index (%) upper bound -> flow character (Hausner 1.00-1.11 ... > 1.60).
FLOW_SCALE: Tuple[Tuple[float, str], ...] = (
    (10.0, "excellent"), (15.0, "good"), (20.0, "fair"), (25.0, "passable"), (31.0, "poor"), (37.0, "very poor"),
    (math.inf, "very, very poor"),
)


def flowability_class(compressibility_index_percent: float) -> str:
    """The flow character of a Carr index (ranges 1-10 excellent, 11-15 good, ... > 38 very, very poor; a value
    between two integer ranges goes to the better class up to the next integer, e.g. 10.4 -> good)."""
    ci = compressibility_index_percent
    if not math.isfinite(ci):
        return "unknown"
    for upper, name in FLOW_SCALE:
        if ci <= upper:
            return name
    return FLOW_SCALE[-1][1]


@dataclass(frozen=True)
class ReportNumbers:
    initial_volume_m3: float
    final_volume_m3: float
    bulk_density_kgpm3: float
    tapped_density_kgpm3: float
    hausner_ratio: float
    compressibility_index_percent: float
    flowability_class: str


def report_numbers(mass_kg: float, initial_volume_m3: float, final_volume_m3: float) -> ReportNumbers:
    v0, vf = float(initial_volume_m3), float(final_volume_m3)
    if not (v0 > 0 and vf > 0 and mass_kg > 0):
        raise ValueError(f"volumes {v0!r}, {vf!r} m^3 and mass {mass_kg!r} kg; allowed: > 0")
    ci = 100.0 * (v0 - vf) / v0
    return ReportNumbers(initial_volume_m3=v0, final_volume_m3=vf, bulk_density_kgpm3=mass_kg / v0,
                         tapped_density_kgpm3=mass_kg / vf, hausner_ratio=v0 / vf, compressibility_index_percent=ci,
                         flowability_class=flowability_class(ci))


def volume_m3(total_mass_kg: float, apparent_density_kgpm3: float) -> float:
    """The volume read on the cylinder, from a PackingMetrics (mass / apparent density = pi R^2 h)."""
    return total_mass_kg / apparent_density_kgpm3 if apparent_density_kgpm3 > 0 else math.nan


def readings_at(taps: Sequence[int], volumes: Sequence[float], wanted: Sequence[int]) -> Tuple[list, list]:
    by_tap = dict(zip(taps, volumes, strict=True))
    keep = [t for t in wanted if t in by_tap]
    return keep, [by_tap[t] for t in keep]
