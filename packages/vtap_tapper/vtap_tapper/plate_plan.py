"""The tapper's side of the plate command protocol: a program's taps as PlateTrajectory chunks, in sim time.

A step of the tap program (n taps, then a reading that decides what comes next) is cut into chunks of at most
taps_per_chunk whole taps. Every chunk starts and ends at rest on a cycle boundary, carries a reading at the end
of every tap it covers (the feedback after every tap), and the first chunk of a program also carries the reading
of the untapped bed (tap 0) at the program's start t0_s. All knot times come from the program formula
t0_s + (i - 1) / f (vtap_tapper.tap_profiles.knots_for_taps), so how and when the chunks are sent cannot change
them; a chunk never crosses a program step, because what follows a step depends on its reading.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import List, Tuple

import numpy as np

from vtap_tapper.tap_profiles import TapProfile, knots_for_taps


@dataclass(frozen=True)
class PlannedChunk:
    first_tap: int          # 1-based
    n_taps: int
    t_s: np.ndarray
    z_m: np.ndarray
    vz_mps: np.ndarray
    reading_tap_index: Tuple[int, ...]
    reading_t_s: Tuple[float, ...]

    @property
    def horizon_s(self) -> float:
        return float(self.t_s[-1])

    @property
    def last_tap(self) -> int:
        return self.first_tap + self.n_taps - 1


def taps_per_chunk(profile: TapProfile, command_horizon_s: float) -> int:
    """Whole taps in one chunk: the command horizon's worth, at least one."""
    return max(1, int(command_horizon_s * profile.frequency_hz + 1e-9))


def split_step(first_tap: int, n_taps: int, per_chunk: int) -> List[Tuple[int, int]]:
    """(first tap, taps) of the chunks of one program step."""
    out = []
    tap, left = first_tap, n_taps
    while left > 0:
        n = min(per_chunk, left)
        out.append((tap, n))
        tap += n
        left -= n
    return out


def plan_chunk(profile: TapProfile, t0_s: float, first_tap: int, n_taps: int) -> PlannedChunk:
    """Knots and readings of taps first_tap .. first_tap + n_taps - 1 of a program whose tap 1 starts at t0_s."""
    k = knots_for_taps(profile, first_tap, n_taps, t0_s)
    taps = tuple(int(i) for i in k.tap_indices)
    times = tuple(float(t) for t in k.reading_t_s)
    if first_tap == 1:
        taps = (0,) + taps
        times = (float(k.t_s[0]),) + times
    return PlannedChunk(first_tap=first_tap, n_taps=n_taps, t_s=k.t_s, z_m=k.z_m, vz_mps=k.vz_mps,
                        reading_tap_index=taps, reading_t_s=times)
