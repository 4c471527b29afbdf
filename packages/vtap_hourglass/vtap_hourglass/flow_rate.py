"""Mass flow rate from the counting plane's record: the mass a phase has discharged from its feeding bulb, the flow
rate in time bins (the plot), and the steady rate fitted over the window in which the fill height changes.

The steady window runs from the passage of steady_from_fraction of the feeding bulb's mass (the start-up transient
is over) to the passage of steady_to_fraction (the bed is still about as deep as the glass is wide: Janssen
screening holds), or to the end of the phase when the run ends first (a slow orifice); `complete` says which.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Optional, Tuple

import numpy as np

MIN_WINDOW_SAMPLES = 8     # fewer records than this in the window: no fit
STEADINESS_PARTS = 4       # the window is cut into this many equal-time parts for the steadiness test


@dataclass(frozen=True)
class SteadyFit:
    """W (kg/s) = slope of a least-squares line through discharged mass vs time in [start_s, end_s]; part_rates_kgps
    the slopes of its STEADINESS_PARTS parts; level_* the feeding bed's surface above the orifice at both ends."""

    rate_kgps: float
    r_squared: float
    start_s: float
    end_s: float
    discharged_fraction: Tuple[float, float]
    complete: bool
    part_rates_kgps: Tuple[float, ...]
    level_start_m: float
    level_end_m: float
    samples: int

    @property
    def max_relative_deviation(self) -> float:
        """max |W_part - W| / W: 0 for a perfectly steady flow."""
        parts = np.asarray(self.part_rates_kgps)
        return float(np.max(np.abs(parts - self.rate_kgps)) / self.rate_kgps) if parts.size else float("nan")


def discharged_mass_kg(t_s: np.ndarray, net_mass_kg: np.ndarray, start_s: float, end_s: float,
                       direction: int) -> Tuple[np.ndarray, np.ndarray]:
    """(t, m): the records of [start_s, end_s], m = mass out of the feeding bulb since start_s (direction +1: down
    through the plane, -1: up, after a turn)."""
    sel = (t_s >= start_s - 1e-12) & (t_s <= end_s + 1e-12)
    t = t_s[sel]
    m = direction * (net_mass_kg[sel] - (net_mass_kg[sel][0] if t.size else 0.0))
    return t, m


def binned_rate(t_s: np.ndarray, m_kg: np.ndarray, bin_s: float) -> Tuple[np.ndarray, np.ndarray]:
    """Mean flow rate (kg/s) in consecutive bins of bin_s: (bin centres, rates), from the discharged mass at the
    bin edges (interpolated in the records)."""
    if t_s.size < 2:
        return np.zeros(0), np.zeros(0)
    edges = np.arange(t_s[0], t_s[-1] + 1e-12, bin_s)
    if edges.size < 2:
        return np.zeros(0), np.zeros(0)
    m = np.interp(edges, t_s, m_kg)
    return 0.5 * (edges[1:] + edges[:-1]), np.diff(m) / bin_s


def _line(t: np.ndarray, m: np.ndarray) -> Tuple[float, float]:
    a, b = np.polyfit(t, m, 1)
    pred = a * t + b
    ss_res = float(np.sum((m - pred) ** 2))
    ss_tot = float(np.sum((m - m.mean()) ** 2))
    return float(a), (1.0 - ss_res / ss_tot) if ss_tot > 0 else float("nan")


def steady_rate(t_s: np.ndarray, m_kg: np.ndarray, level_m: np.ndarray, feed_mass_kg: float,
                from_fraction: float, to_fraction: float) -> Optional[SteadyFit]:
    """The steady-flow fit of one phase (t, m from discharged_mass_kg, level the feeding bed's surface at the same
    records), or None when the window holds fewer than MIN_WINDOW_SAMPLES records."""
    if feed_mass_kg <= 0 or t_s.size < MIN_WINDOW_SAMPLES:
        return None
    frac = m_kg / feed_mass_kg
    after = np.flatnonzero(frac >= from_fraction)
    if after.size == 0:
        return None
    i0 = int(after[0])
    beyond = np.flatnonzero(frac >= to_fraction)
    complete = beyond.size > 0
    i1 = int(beyond[0]) if complete else t_s.size - 1
    if i1 - i0 + 1 < MIN_WINDOW_SAMPLES:
        return None
    t, m = t_s[i0:i1 + 1], m_kg[i0:i1 + 1]
    rate, r2 = _line(t, m)
    parts = []
    edges = np.linspace(t[0], t[-1], STEADINESS_PARTS + 1)
    for a, b in zip(edges[:-1], edges[1:], strict=True):
        ma, mb = np.interp([a, b], t, m)
        parts.append(float((mb - ma) / (b - a)))
    return SteadyFit(rate_kgps=rate, r_squared=r2, start_s=float(t[0]), end_s=float(t[-1]),
                     discharged_fraction=(float(frac[i0]), float(frac[i1])), complete=complete,
                     part_rates_kgps=tuple(parts), level_start_m=float(level_m[i0]), level_end_m=float(level_m[i1]),
                     samples=int(t.size))
