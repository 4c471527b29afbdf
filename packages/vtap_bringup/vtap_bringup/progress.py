"""Progress of long runs (a tap program for `vtap run`, an hourglass series): a tqdm bar on a terminal, periodic
plain status lines otherwise.

A tqdm bar redraws itself with carriage returns; written into a log file or a CI log it becomes one long noisy line
(or hundreds of them). When the stream is not a terminal, TapProgress prints one status line at most every
period_s of wall time, plus one for the last tap, and nothing else."""
from __future__ import annotations

import sys
import time
from typing import Callable, Optional, TextIO

STATUS_PERIOD_S = 10.0


class StatusProgress:
    """update(done, total, status) as work advances; close() at the end (also a context manager). A tqdm bar of
    `unit`s on a terminal; otherwise "<prefix>: <label> <done>/<total>: <status>" at most every period_s of wall
    time, plus one line when done reaches total, and (with repeat_s) again after repeat_s without progress."""

    def __init__(self, total: float, stream: Optional[TextIO] = None, disable: bool = False,
                 period_s: float = STATUS_PERIOD_S, clock: Callable[[], float] = time.monotonic, unit: str = "it",
                 desc: str = "", prefix: str = "vtap", label: str = "", repeat_s: Optional[float] = None) -> None:
        self.stream = stream if stream is not None else sys.stderr
        self.total = total
        self.disable = disable
        self.period_s = float(period_s)
        self.prefix = prefix
        self.label = label
        self.repeat_s = repeat_s  # a status line again after this long without progress (items that take minutes)
        self._clock = clock
        self._last_line_s: Optional[float] = None
        self._last_done: Optional[float] = None
        self._bar = None
        isatty = getattr(self.stream, "isatty", None)
        self.interactive = bool(isatty and isatty())
        if self.interactive and not disable:
            from tqdm import tqdm

            self._bar = tqdm(total=self.total, unit=unit, desc=desc, file=self.stream)

    def update(self, done: float, total: float, status: str, done_text: Optional[str] = None) -> None:
        if total > self.total:
            self.total = total
        if self._bar is not None:
            self._bar.total = self.total
            self._bar.n = done
            self._bar.set_postfix_str(status)
            self._bar.refresh()
            return
        if self.disable:
            return
        now = self._clock()
        if done == self._last_done and (self.repeat_s is None or self._last_line_s is None
                                        or now - self._last_line_s < self.repeat_s):
            return
        self._last_done = done
        due = self._last_line_s is None or now - self._last_line_s >= self.period_s
        if due or done >= self.total:
            self._last_line_s = now
            shown = done_text if done_text is not None else f"{done}/{self.total}"
            print(f"{self.prefix}: {self.label}{shown}: {status}", file=self.stream, flush=True)

    def close(self) -> None:
        if self._bar is not None:
            self._bar.close()
            self._bar = None

    def __enter__(self):
        return self

    def __exit__(self, *exc) -> None:
        self.close()


class TapProgress(StatusProgress):
    """update(tap, planned, density, phi) after every tap's feedback; close() at the end (also a context manager)."""

    def __init__(self, total: int, stream: Optional[TextIO] = None, disable: bool = False,
                 period_s: float = STATUS_PERIOD_S, clock: Callable[[], float] = time.monotonic,
                 prefix: str = "vtap run") -> None:
        super().__init__(int(total), stream=stream, disable=disable, period_s=period_s, clock=clock, unit="tap",
                         desc="tapping", prefix=prefix, label="tap ")

    def update(self, tap_index: int, taps_planned: int, apparent_density_kgpm3: float,  # type: ignore[override]
               packing_fraction: float) -> None:
        status = f"{apparent_density_kgpm3 / 1000:.4f} g/mL, phi {packing_fraction:.4f}"
        super().update(tap_index, int(taps_planned), status)
