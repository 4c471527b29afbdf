"""Clog events: the orifice passes no grain (no change of the counting plane's net count) for no_flow_time_s while
grains remain in the bulb that feeds it; the clog resumes when the count changes again.

ClogDetector is fed one record at a time (the runner stops on a lasting clog); detect_clogs runs the same rule over
a whole recorded series (tests, re-analysis).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import List, Optional, Sequence


@dataclass
class ClogEvent:
    """start_s: last crossing before the stop; detected_s: start_s + no_flow_time_s; resumed_s: first crossing
    after it (None: still clogged when the run ended). grains_above: grains left in the feeding bulb."""

    start_s: float
    detected_s: float
    grains_above: int
    resumed_s: Optional[float] = None

    def duration_s(self, end_of_run_s: float) -> float:
        return (self.resumed_s if self.resumed_s is not None else end_of_run_s) - self.start_s


@dataclass
class ClogDetector:
    no_flow_time_s: float
    events: List[ClogEvent] = field(default_factory=list)
    _last_count: Optional[int] = None
    _last_change_s: float = 0.0

    def reset(self, t_s: float, count: int) -> None:
        """Start watching afresh (the opening, the end of a turn): no clog counts from before t_s."""
        self._last_count = int(count)
        self._last_change_s = float(t_s)

    @property
    def clogged(self) -> bool:
        return bool(self.events) and self.events[-1].resumed_s is None

    def update(self, t_s: float, count: int, grains_above: int) -> None:
        if self._last_count is None:
            self.reset(t_s, count)
            return
        if int(count) != self._last_count:
            if self.clogged:
                self.events[-1].resumed_s = float(t_s)
            self._last_count = int(count)
            self._last_change_s = float(t_s)
            return
        if (not self.clogged and grains_above > 0 and t_s - self._last_change_s >= self.no_flow_time_s
                and not (self.events and self.events[-1].start_s == self._last_change_s)):
            self.events.append(ClogEvent(start_s=self._last_change_s,
                                         detected_s=self._last_change_s + self.no_flow_time_s,
                                         grains_above=int(grains_above)))

    def clogged_for_s(self, t_s: float) -> float:
        """How long the current clog has lasted (0 when flowing)."""
        return t_s - self.events[-1].start_s if self.clogged else 0.0


def detect_clogs(t_s: Sequence[float], count: Sequence[int], grains_above: Sequence[int],
                 no_flow_time_s: float) -> List[ClogEvent]:
    """The clog events of a recorded series (the rule of ClogDetector)."""
    det = ClogDetector(no_flow_time_s)
    for t, c, g in zip(t_s, count, grains_above, strict=True):
        det.update(float(t), int(c), int(g))
    return det.events
