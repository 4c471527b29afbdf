"""The tap program as a pure state machine: what to do next, given the volume readings so far.

A tapped-density test (USP <616>, Ph. Eur. 2.9.34) reads the volume after cumulative tap counts (e.g. 10, 500,
1250), then applies the extension rule: while the last two readings differ by more than a tolerance (2 %), tap
another 1250 times and read again. Here both are configurable and capped by max_taps. The node drives it:

    program = TapProgram(schedule=(10, 500, 1250), extension_taps=1250, extension_tolerance_percent=2.0)
    step = program.next_step()                 # RunTaps(taps=10, reading_at=10, phase="schedule")
    ...run step.taps taps, read the volume...
    step = program.record_reading(10, volume_m3)   # the next RunTaps, or Done(reason=...)

No clock, no I/O: the same readings always give the same decisions.

The difference is 100 |V_prev - V| / V_prev [%]; "differ by more than the tolerance" extends, "at or below" ends.
With a one-reading schedule the first comparison needs a second reading, so one extension always runs.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, List, Optional, Sequence, Tuple, Union

from vtap_scenario.errors import FieldError
from vtap_scenario.schema_fields import AscendingCounts, Number

DONE_SCHEDULE = "schedule complete"        # no extension rule
DONE_CONVERGED = "converged"               # last two readings within the tolerance
DONE_MAX_TAPS = "max_taps reached"         # still changing, but the cap is reached
DONE_CANCELLED = "cancelled"


@dataclass(frozen=True)
class RunTaps:
    """Run `taps` more taps, then take a reading (at cumulative tap count `reading_at`)."""

    taps: int
    reading_at: int
    phase: str  # "schedule" or "extension"


@dataclass(frozen=True)
class Done:
    reason: str
    total_taps: int
    converged: Optional[bool]  # None when the extension rule was off (or the program cancelled)


Step = Union[RunTaps, Done]


def relative_change_percent(previous_m3: float, current_m3: float) -> float:
    return 100.0 * abs(previous_m3 - current_m3) / previous_m3


class TapProgram:
    """Schedule of readings + pharmacopoeia extension rule + cap. Invalid arguments raise FieldError naming them
    (with field_prefix, e.g. "tap.")."""

    def __init__(self, schedule: Sequence[int] = (10, 500, 1250), extension_taps: int = 1250,
                 extension_tolerance_percent: float = 2.0, max_taps: int = 10000, field_prefix: str = "") -> None:
        f = field_prefix
        self.schedule: Tuple[int, ...] = AscendingCounts().parse(schedule, f + "schedule")
        self.extension_taps: int = Number(ge=0, le=10**6, integer=True).parse(extension_taps, f + "extension_taps")
        self.extension_tolerance_percent: float = Number("%", gt=0.0, le=100.0).parse(
            extension_tolerance_percent, f + "extension_tolerance_percent")
        self.max_taps: int = Number(ge=1, le=10**7, integer=True).parse(max_taps, f + "max_taps")
        if self.max_taps < self.schedule[-1]:
            raise FieldError(f + "max_taps", max_taps, f">= the last scheduled reading ({self.schedule[-1]} taps)")
        self.readings: List[Tuple[int, float]] = []  # (cumulative taps, volume m^3)
        self._done: Optional[Done] = None

    @classmethod
    def from_tap_section(cls, tap: Any) -> "TapProgram":
        """From a scenario's `tap` section (vtap_scenario.Tap)."""
        return cls(schedule=tap.schedule, extension_taps=tap.extension_taps,
                   extension_tolerance_percent=tap.extension_tolerance_percent, max_taps=tap.max_taps,
                   field_prefix="tap.")

    @property
    def taps_done(self) -> int:
        """Taps covered by the readings so far (the program only advances by readings)."""
        return self.readings[-1][0] if self.readings else 0

    @property
    def done(self) -> bool:
        return self._done is not None

    def next_step(self) -> Step:
        if self._done is not None:
            return self._done
        done_taps = self.taps_done
        upcoming = [n for n in self.schedule if n > done_taps]
        if upcoming:
            return RunTaps(taps=upcoming[0] - done_taps, reading_at=upcoming[0], phase="schedule")
        if self.extension_taps == 0:
            return self._finish(DONE_SCHEDULE, None)
        if len(self.readings) >= 2:
            (_, previous), (_, current) = self.readings[-2], self.readings[-1]
            if relative_change_percent(previous, current) <= self.extension_tolerance_percent:
                return self._finish(DONE_CONVERGED, True)
        room = self.max_taps - done_taps
        if room <= 0:
            return self._finish(DONE_MAX_TAPS, False)
        taps = min(self.extension_taps, room)
        return RunTaps(taps=taps, reading_at=done_taps + taps, phase="extension")

    def record_reading(self, tap_index: int, volume_m3: float) -> Step:
        """The volume read after `tap_index` cumulative taps (must be the step's reading_at); returns the next step."""
        step = self.next_step()
        if not isinstance(step, RunTaps):
            raise FieldError("tap_index", tap_index, "no further reading (the program is done: " + step.reason + ")")
        if isinstance(tap_index, bool) or tap_index != step.reading_at:
            raise FieldError("tap_index", tap_index, f"{step.reading_at} (the reading the program asked for)")
        if isinstance(volume_m3, bool) or not isinstance(volume_m3, (int, float)) or not math.isfinite(volume_m3) \
                or volume_m3 <= 0:
            raise FieldError("volume_m3", volume_m3, "a finite volume > 0 m^3")
        self.readings.append((int(tap_index), float(volume_m3)))
        return self.next_step()

    def cancel(self) -> Done:
        """Stop here (a cancelled RunTaps goal); later calls report the cancellation."""
        if self._done is None:
            self._done = Done(DONE_CANCELLED, self.taps_done, None)
        return self._done

    def _finish(self, reason: str, converged: Optional[bool]) -> Done:
        self._done = Done(reason, self.taps_done, converged)
        return self._done
