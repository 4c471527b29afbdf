"""Progress of a tap program for `vtap run`: a tqdm bar on a terminal, periodic plain status lines otherwise.

A tqdm bar redraws itself with carriage returns; written into a log file or a CI log it becomes one long noisy line
(or hundreds of them). When the stream is not a terminal, TapProgress prints one status line at most every
period_s of wall time, plus one for the last tap, and nothing else."""
from __future__ import annotations

import sys
import time
from typing import Callable, Optional, TextIO

STATUS_PERIOD_S = 10.0


class TapProgress:
    """update(tap, planned, density, phi) after every tap's feedback; close() at the end (also a context manager)."""

    def __init__(self, total: int, stream: Optional[TextIO] = None, disable: bool = False,
                 period_s: float = STATUS_PERIOD_S, clock: Callable[[], float] = time.monotonic) -> None:
        self.stream = stream if stream is not None else sys.stderr
        self.total = int(total)
        self.disable = disable
        self.period_s = float(period_s)
        self._clock = clock
        self._last_line_s: Optional[float] = None
        self._last_tap = -1
        self._bar = None
        isatty = getattr(self.stream, "isatty", None)
        self.interactive = bool(isatty and isatty())
        if self.interactive and not disable:
            from tqdm import tqdm

            self._bar = tqdm(total=self.total, unit="tap", desc="tapping", file=self.stream)

    def update(self, tap_index: int, taps_planned: int, apparent_density_kgpm3: float, packing_fraction: float) -> None:
        if taps_planned > self.total:
            self.total = int(taps_planned)
        status = f"{apparent_density_kgpm3 / 1000:.4f} g/mL, phi {packing_fraction:.4f}"
        if self._bar is not None:
            self._bar.total = self.total
            self._bar.n = tap_index
            self._bar.set_postfix_str(status)
            self._bar.refresh()
            return
        if self.disable or tap_index == self._last_tap:
            return
        self._last_tap = tap_index
        now = self._clock()
        due = self._last_line_s is None or now - self._last_line_s >= self.period_s
        if due or tap_index >= self.total:
            self._last_line_s = now
            print(f"vtap run: tap {tap_index}/{self.total}: {status}", file=self.stream, flush=True)

    def close(self) -> None:
        if self._bar is not None:
            self._bar.close()
            self._bar = None

    def __enter__(self) -> "TapProgress":
        return self

    def __exit__(self, *exc) -> None:
        self.close()
