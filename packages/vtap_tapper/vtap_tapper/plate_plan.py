"""The tapper's side of the plate command protocol: a program's taps as PlateTrajectory chunks, in sim time.

A step of the tap program (n taps, then a reading that decides what comes next) is cut into chunks of at most
taps_per_chunk whole taps. Every chunk starts and ends at rest on a cycle boundary, carries a reading at the end
of every tap it covers (the feedback after every tap), and the first chunk of a program also carries the reading
of the untapped bed (tap 0) at the program's start t0_s. A chunk never crosses a program step, because what follows
a step depends on its reading.

The rest before a scheduled reading: a person reads the cylinder after the machine has stopped, so the last chunk
of a step ends with the container held at rest for rest_s after the last tap's dwell, and the step's reading (the
program's volume reading) is taken at the end of that rest; the per-tap feedback readings are not delayed. Every
later tap starts that much later: tap i of a program whose k earlier steps each ended with a rest starts at

    t0_s + k * rest_s + (i - 1) / f         (step_origin_s, then vtap_tapper.tap_profiles.knots_for_taps)

All knot times come from that formula, so how and when the chunks are sent cannot change them, and the end of a
rest is the same float as the start of the next step's first tap. rest_s = 0 gives the plan without rests exactly.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Iterator, List, Tuple

import numpy as np

from vtap_scenario.errors import FieldError
from vtap_scenario.sections import REST_BEFORE_READING
from vtap_tapper.tap_profiles import TapProfile, knots_for_taps, tap_start_time_s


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


def step_origin_s(t0_s: float, rest_s: float, rests_before: int) -> float:
    """The time origin of a step's taps: the program start t0_s shifted by the rests already taken (tap i of the
    step starts at step_origin_s + (i - 1) / f)."""
    return t0_s + rests_before * rest_s


def plan_chunk(profile: TapProfile, t0_s: float, first_tap: int, n_taps: int, rest_s: float = 0.0,
               rests_before: int = 0, rest_after: bool = False) -> PlannedChunk:
    """Knots and readings of taps first_tap .. first_tap + n_taps - 1 of a program whose tap 1 starts at t0_s and
    which has rested rest_s before each of its rests_before readings so far; rest_after: this chunk ends its step,
    so it ends with the rest and the last reading is taken at the end of it (nothing added when rest_s is 0)."""
    rest = REST_BEFORE_READING.parse(rest_s, "rest_before_reading_s")
    if isinstance(rests_before, bool) or not isinstance(rests_before, (int, np.integer)) or rests_before < 0:
        raise FieldError("rests_before", rests_before, "an integer >= 0 (the readings the program has taken)")
    k = knots_for_taps(profile, first_tap, n_taps, step_origin_s(t0_s, rest, rests_before))
    t_s, z_m, vz_mps = k.t_s, k.z_m, k.vz_mps
    taps = tuple(int(i) for i in k.tap_indices)
    times = [float(t) for t in k.reading_t_s]
    # the end of the rest is where the next step's first tap starts: the same formula, one more rest taken
    end_s = tap_start_time_s(profile, step_origin_s(t0_s, rest, rests_before + 1), first_tap + n_taps)
    if rest_after and end_s > t_s[-1]:  # (a rest below the time's resolution adds nothing)
        t_s, z_m, vz_mps = np.append(t_s, end_s), np.append(z_m, z_m[-1]), np.append(vz_mps, 0.0)
        times[-1] = end_s
    if first_tap == 1:
        taps = (0,) + taps
        times = [float(k.t_s[0])] + times
    return PlannedChunk(first_tap=first_tap, n_taps=n_taps, t_s=t_s, z_m=z_m, vz_mps=vz_mps,
                        reading_tap_index=taps, reading_t_s=tuple(times))


def plan_step(profile: TapProfile, t0_s: float, first_tap: int, n_taps: int, per_chunk: int, rest_s: float = 0.0,
              rests_before: int = 0) -> Iterator[PlannedChunk]:
    """The chunks of one program step (n_taps taps from first_tap, then its reading after the rest), planned as they
    are taken (a step may be 10^6 taps): the tapper node and the headless runner both plan a step with this.
    rests_before = the readings the program has taken so far (TapProgram.readings): each came after a rest."""
    chunks = split_step(first_tap, n_taps, per_chunk)
    for i, (first, n) in enumerate(chunks):
        yield plan_chunk(profile, t0_s, first, n, rest_s, rests_before, rest_after=(i == len(chunks) - 1))
