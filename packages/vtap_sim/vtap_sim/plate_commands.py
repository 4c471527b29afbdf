"""The simulation's side of the plate command protocol (vtap_interfaces/PlateTrajectory), without ROS.

A tap program arrives as chunks of container-motion knots stamped in sim time. The rules that make the physics
independent of message timing:

1. The simulation steps only while a program is active (or while it pours); idle, it does not step at all, so a
   program always starts from the same state at the same sim time.
2. While a program is active it never steps past the horizon of the chunks installed so far: it waits there.
3. A chunk is installed (World.set_container_trajectory) only at deterministic sim times: the first chunk at once,
   at the idle time the program starts from; every later chunk when the simulation's time reaches the previous
   chunk's horizon, never earlier, however early it arrived. (Installing knots makes the engine recompute the
   forces of the current state, so *when* it happens matters; here it happens at the same step every time.)
4. Readings are taken at the first step whose time is >= the commanded reading time and stamped with that time.
5. A final message ends the program at the last commanded horizon; the last knot of every chunk is at rest, so the
   container then holds at rest (the engine holds the last knot's position outside the knots).

PlateQueue.submit() validates a chunk (FieldError naming the PlateTrajectory field) and queues it; the stepping
loop asks install_due(), step_limit_s(), next_reading_s(), pop_due_readings() and end_if_done(). state() /
PlateQueue.from_state() carry the queue into a checkpoint (JSON-ready; floats round-trip exactly).
"""
from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass, field
from typing import Any, Deque, Dict, List, Optional, Tuple

import numpy as np

from vtap_scenario import FieldError

START_TOLERANCE_S = 1e-6  # a first knot this far before the sim time is accepted (the /clock is in nanoseconds)
JOIN_TOLERANCE_S = 1e-9   # chunk k + 1 must start where chunk k ends, to this tolerance


@dataclass(frozen=True)
class PlateChunk:
    """One PlateTrajectory message, as plain data."""

    program_id: str
    chunk_index: int
    t_s: np.ndarray
    z_m: np.ndarray
    vz_mps: np.ndarray
    horizon_s: float
    reading_tap_index: Tuple[int, ...] = ()
    reading_t_s: Tuple[float, ...] = ()
    final: bool = False

    @property
    def has_knots(self) -> bool:
        return self.t_s.size > 0

    def to_json(self) -> Dict[str, Any]:
        return {"program_id": self.program_id, "chunk_index": self.chunk_index, "t_s": self.t_s.tolist(),
                "z_m": self.z_m.tolist(), "vz_mps": self.vz_mps.tolist(), "horizon_s": self.horizon_s,
                "reading_tap_index": list(self.reading_tap_index), "reading_t_s": list(self.reading_t_s),
                "final": self.final}

    @classmethod
    def from_json(cls, d: Dict[str, Any]) -> "PlateChunk":
        return cls(program_id=d["program_id"], chunk_index=int(d["chunk_index"]),
                   t_s=np.asarray(d["t_s"], dtype=float), z_m=np.asarray(d["z_m"], dtype=float),
                   vz_mps=np.asarray(d["vz_mps"], dtype=float), horizon_s=float(d["horizon_s"]),
                   reading_tap_index=tuple(int(k) for k in d["reading_tap_index"]),
                   reading_t_s=tuple(float(t) for t in d["reading_t_s"]), final=bool(d["final"]))


@dataclass
class _Program:
    program_id: str
    received: int = 0                       # chunks accepted
    last_horizon_s: Optional[float] = None  # horizon of the last accepted chunk with knots
    installed_horizon_s: Optional[float] = None
    pending: Deque[PlateChunk] = field(default_factory=deque)
    readings: Deque[Tuple[float, int]] = field(default_factory=deque)
    last_reading_tap: int = -1
    final: bool = False

    def to_json(self) -> Dict[str, Any]:
        return {"program_id": self.program_id, "received": self.received, "last_horizon_s": self.last_horizon_s,
                "installed_horizon_s": self.installed_horizon_s, "pending": [c.to_json() for c in self.pending],
                "readings": [list(r) for r in self.readings], "last_reading_tap": self.last_reading_tap,
                "final": self.final}

    @classmethod
    def from_json(cls, d: Dict[str, Any]) -> "_Program":
        return cls(program_id=d["program_id"], received=int(d["received"]), last_horizon_s=d["last_horizon_s"],
                   installed_horizon_s=d["installed_horizon_s"],
                   pending=deque(PlateChunk.from_json(c) for c in d["pending"]),
                   readings=deque((float(t), int(k)) for t, k in d["readings"]),
                   last_reading_tap=int(d["last_reading_tap"]), final=bool(d["final"]))


def _check_chunk_fields(c: PlateChunk) -> None:
    if not c.program_id:
        raise FieldError("program_id", c.program_id, "a non-empty id")
    n = c.t_s.size
    if not (c.z_m.size == n and c.vz_mps.size == n):
        raise FieldError("z_m", f"{c.z_m.size} / vz_mps {c.vz_mps.size} values",
                         f"as many as t_s ({n})")
    if len(c.reading_t_s) != len(c.reading_tap_index):
        raise FieldError("reading_t_s", f"{len(c.reading_t_s)} values", f"as many as reading_tap_index "
                         f"({len(c.reading_tap_index)})")
    if n == 0:
        if not c.final:
            raise FieldError("t_s", "[]", "at least 2 knots (only a final message may have none)")
        if c.reading_t_s:
            raise FieldError("reading_t_s", list(c.reading_t_s), "empty in a final message without knots")
        return
    if n < 2:
        raise FieldError("t_s", list(c.t_s), "at least 2 knots")
    for name, a in (("t_s", c.t_s), ("z_m", c.z_m), ("vz_mps", c.vz_mps)):
        bad = np.flatnonzero(~np.isfinite(a))
        if bad.size:
            raise FieldError(f"{name}[{bad[0]}]", float(a[bad[0]]), "a finite number")
    steps = np.diff(c.t_s)
    bad = np.flatnonzero(~(steps > 0))
    if bad.size:
        i = int(bad[0]) + 1
        raise FieldError(f"t_s[{i}]", float(c.t_s[i]), f"> t_s[{i - 1}] = {c.t_s[i - 1]!r} (strictly increasing)")
    for end, k in (("first", 0), ("last", n - 1)):
        if c.vz_mps[k] != 0.0:
            raise FieldError(f"vz_mps[{k}]", float(c.vz_mps[k]), f"0 (the {end} knot of a chunk is at rest)")
    if not (math.isfinite(c.horizon_s) and c.horizon_s == float(c.t_s[-1])):
        raise FieldError("horizon_s", c.horizon_s, f"t_s[-1] = {float(c.t_s[-1])!r}")
    previous = -math.inf
    for k, (t, tap) in enumerate(zip(c.reading_t_s, c.reading_tap_index, strict=True)):
        if not (math.isfinite(t) and c.t_s[0] <= t <= c.t_s[-1]):
            raise FieldError(f"reading_t_s[{k}]", t, f"in [t_s[0], t_s[-1]] = [{c.t_s[0]!r}, {c.t_s[-1]!r}] s")
        if not t > previous:
            raise FieldError(f"reading_t_s[{k}]", t, "ascending")
        previous = t
        if tap < 0:
            raise FieldError(f"reading_tap_index[{k}]", tap, ">= 0")


class PlateQueue:
    """Accepts PlateTrajectory chunks and says when to install them, where to stop and what to read."""

    def __init__(self) -> None:
        self._program: Optional[_Program] = None

    def state(self) -> Optional[Dict[str, Any]]:
        """The queue as JSON-ready data (None when idle): the program's pending chunks, readings and horizons."""
        return self._program.to_json() if self._program else None

    @classmethod
    def from_state(cls, state: Optional[Dict[str, Any]]) -> "PlateQueue":
        """The queue state() described (the chunks it had accepted are not checked again)."""
        q = cls()
        q._program = _Program.from_json(state) if state is not None else None
        return q

    # ---- state ------------------------------------------------------------------------------------------------
    @property
    def active(self) -> bool:
        return self._program is not None

    @property
    def program_id(self) -> str:
        return self._program.program_id if self._program else ""

    def describe(self) -> str:
        p = self._program
        if p is None:
            return "idle"
        return (f"program {p.program_id}: {p.received} chunks, horizon {p.installed_horizon_s}, "
                f"{len(p.pending)} pending, final {p.final}")

    # ---- from the tapper ---------------------------------------------------------------------------------------
    def submit(self, c: PlateChunk, sim_time_s: float) -> None:
        """Validate and queue a chunk; FieldError (naming the PlateTrajectory field) if it does not fit."""
        _check_chunk_fields(c)
        p = self._program
        if p is None:
            if c.chunk_index != 0:
                raise FieldError("chunk_index", c.chunk_index, "0 (no program is running: a program starts with "
                                 "chunk 0)")
            if not c.has_knots:
                raise FieldError("final", True, "false for chunk 0 without knots (no program is running)")
            if c.t_s[0] < sim_time_s - START_TOLERANCE_S:
                raise FieldError("t_s[0]", float(c.t_s[0]), f">= the simulation time {sim_time_s!r} s (a program "
                                 "cannot start in the past)")
            p = _Program(program_id=c.program_id)
        else:
            if c.program_id != p.program_id:
                raise FieldError("program_id", c.program_id, f"{p.program_id!r} (that program is running)")
            if p.final:
                raise FieldError("chunk_index", c.chunk_index, "none: this program's final chunk was received")
            if c.chunk_index != p.received:
                raise FieldError("chunk_index", c.chunk_index, f"{p.received} (chunks in order)")
            if c.has_knots and p.last_horizon_s is not None and abs(c.t_s[0] - p.last_horizon_s) > JOIN_TOLERANCE_S:
                raise FieldError("t_s[0]", float(c.t_s[0]), f"{p.last_horizon_s!r} s (the previous chunk's "
                                 "horizon_s)")
        if c.reading_tap_index and c.reading_tap_index[0] <= p.last_reading_tap:
            raise FieldError("reading_tap_index[0]", c.reading_tap_index[0],
                             f"> {p.last_reading_tap} (the last reading already commanded)")
        taps = list(c.reading_tap_index)
        if any(b <= a for a, b in zip(taps, taps[1:], strict=False)):
            raise FieldError("reading_tap_index", taps, "ascending")
        # accepted
        self._program = p
        p.received += 1
        if c.has_knots:
            p.pending.append(c)
            p.last_horizon_s = c.horizon_s
            p.readings.extend(zip(c.reading_t_s, c.reading_tap_index, strict=True))
            if c.reading_tap_index:
                p.last_reading_tap = c.reading_tap_index[-1]
        if c.final:
            p.final = True

    def abort(self) -> None:
        """Forget the program (reset, a new scenario, a tapper that went away)."""
        self._program = None

    # ---- from the stepping loop --------------------------------------------------------------------------------
    def install_due(self, sim_time_s: float) -> Optional[PlateChunk]:
        """The chunk whose knots must be installed now, or None. The first chunk is due at once; a later one when
        the sim time has reached the installed horizon."""
        p = self._program
        if p is None or not p.pending:
            return None
        if p.installed_horizon_s is not None and sim_time_s < p.installed_horizon_s:
            return None
        chunk = p.pending.popleft()
        p.installed_horizon_s = chunk.horizon_s
        return chunk

    def step_limit_s(self) -> Optional[float]:
        """Sim time the engine may step up to (None: it must not step for the program: nothing installed)."""
        return self._program.installed_horizon_s if self._program else None

    def next_reading_s(self) -> Optional[float]:
        p = self._program
        return p.readings[0][0] if p and p.readings else None

    def pop_due_readings(self, sim_time_s: float) -> List[Tuple[float, int]]:
        """Readings whose time has been reached: (commanded time, tap index), in order."""
        p = self._program
        out: List[Tuple[float, int]] = []
        while p and p.readings and p.readings[0][0] <= sim_time_s:
            out.append(p.readings.popleft())
        return out

    def waiting(self, sim_time_s: float) -> bool:
        """Active, at (or past) the installed horizon, with nothing more to install."""
        p = self._program
        return p is not None and not p.pending and (p.installed_horizon_s is None
                                                    or sim_time_s >= p.installed_horizon_s)

    def end_if_done(self, sim_time_s: float) -> Optional[str]:
        """If the final chunk was received and its horizon reached (all readings taken), end the program and return
        its id."""
        p = self._program
        if p is None or not p.final or p.pending or p.readings:
            return None
        if p.installed_horizon_s is not None and sim_time_s < p.installed_horizon_s:
            return None
        self._program = None
        return p.program_id
