"""One hourglass run: fill the upper bulb (pour + settle on the plate), open the orifice, record the counting plane
every sample_period_s, detect clogs, optionally turn the glass over (rotating gravity) and record the flow after.

    run = run_hourglass(vtap_scenario.load_hourglass("scenarios/hourglass/uniform.yaml"), threads=0)
    run.records["t_s"], run.records["net_mass_kg"], run.clog_events, run.end_reason

Phases (sim time from the opening): "discharge" until duration_s (or reversal.at_time_s), ending early when the
upper bulb is empty or a clog has lasted clog.give_up_after_s; with a reversal then "turn" (rotation_time_s, no clog
detection while the glass is sideways) and "after_turn" (run_after_s, same early ends, the lower bulb now feeding).
Everything is decided on step counts and engine state, never on wall time: same scenario + seed, same run.
"""
from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import Any, Callable, Dict, List, Optional

import numpy as np

from vtap_hourglass.clogs import ClogDetector, ClogEvent
from vtap_hourglass.filling import FilledBed, fill_upper_bulb
from vtap_hourglass.opening import open_orifice
from vtap_hourglass.reversal import gravity_at, turn_angle_rad
from vtap_scenario.hourglass import HourglassScenario

DISCHARGE, TURN, AFTER_TURN = "discharge", "turn", "after_turn"
GRAVITY_UPDATES_PER_TURN = 200  # gravity changes in this many steps per turn (smooth for the grains)
RECORD_FIELDS = ("t_s", "turn_angle_rad", "net_count", "net_mass_kg", "upper_count", "upper_mass_kg",
                 "feed_level_m")

ProgressFn = Callable[[str, float, float], None]  # (phase, sim time done in the phase, planned)


@dataclass(frozen=True)
class Phase:
    """A stretch of the run: name, sim-time span, the bulb feeding the orifice (upper/lower), the mass in it at the
    start, the sign of its flow through the counting plane (+1 down, -1 up) and why it ended."""

    name: str
    start_s: float
    end_s: float
    feeding_bulb: str
    feed_mass_kg: float
    direction: int
    end_reason: str


@dataclass
class HourglassRun:
    scenario: HourglassScenario
    bed: FilledBed
    dt_s: float
    records: Dict[str, np.ndarray]
    clog_events: List[ClogEvent]
    phases: List[Phase] = field(default_factory=list)
    wall_time_s: float = 0.0

    @property
    def mean_diameter_m(self) -> float:
        return self.bed.mean_diameter_m

    @property
    def orifice_to_grain_ratio(self) -> float:
        return self.scenario.hourglass.glass.orifice_diameter_m / self.bed.mean_diameter_m

    @property
    def end_reason(self) -> str:
        return self.phases[-1].end_reason if self.phases else "not run"

    @property
    def clogged(self) -> bool:
        """The run's verdict for the clogging probability: it ended jammed, i.e. a phase ended on a lasting clog, or
        a detected clog had not resumed when the run ended (duration_s came first)."""
        return any(p.end_reason == "clogged" for p in self.phases) or (
            bool(self.clog_events) and self.clog_events[-1].resumed_s is None)

    def phase(self, name: str) -> Optional[Phase]:
        return next((p for p in self.phases if p.name == name), None)


class _Recorder:
    def __init__(self, world: Any, walls: Any) -> None:
        self.world = world
        self.walls = walls
        self.rows: List[tuple] = []
        self.masses = np.array(world.masses)
        self.radii = np.array(world.radii)

    def sample(self, angle: float, feeding: str) -> tuple:
        import vtap_engine

        w = self.world
        z = np.asarray(w.positions)[:, 2]
        up = z > 0.0
        feed = up if feeding == "upper" else ~up
        xyz = np.array(np.asarray(w.positions)[feed])
        if feeding == "lower":
            xyz[:, 2] = -xyz[:, 2]  # the lower bulb in its own upright frame
        level = (vtap_engine.measure.free_surface_level_m(xyz, self.radii[feed], self.walls.radius_m, base_z_m=0.0)
                 if xyz.shape[0] else 0.0)
        row = (float(w.time_s), float(angle), int(w.flux_count(self.walls.flux_plane)),
               float(w.flux_mass_kg(self.walls.flux_plane)), int(np.count_nonzero(up)),
               float(np.sum(self.masses[up])), float(level))
        self.rows.append(row)
        return row

    def arrays(self) -> Dict[str, np.ndarray]:
        cols = list(zip(*self.rows, strict=True)) if self.rows else [[] for _ in RECORD_FIELDS]
        out = {}
        for name, col in zip(RECORD_FIELDS, cols, strict=True):
            out[name] = np.asarray(col, dtype=np.int64 if name.endswith("_count") else np.float64)
        return out


def run_hourglass(scenario: HourglassScenario, threads: int = 0, progress: Optional[ProgressFn] = None,
                  checkpoint_path: Optional[str] = None) -> HourglassRun:
    """Fill, open, discharge (and turn over); checkpoint_path: where to save the filled, still shut glass."""
    wall_start = time.monotonic()
    bed = fill_upper_bulb(scenario, threads=threads, progress=progress)
    if checkpoint_path is not None:
        bed.world.save(str(checkpoint_path))
    world, walls = open_orifice(bed, scenario, threads=threads)
    hg = scenario.hourglass
    dt = float(world.dt_s)
    n_sample = max(1, int(round(hg.discharge.sample_period_s / dt)))
    rec = _Recorder(world, walls)
    detector = ClogDetector(hg.clog.no_flow_time_s)
    total_n = int(world.n_particles)
    phases: List[Phase] = []

    def watch(name: str, length_s: float, feeding: str) -> None:
        start = float(world.time_s)
        row = rec.rows[-1] if rec.rows else rec.sample(0.0, feeding)
        feed_mass = row[5] if feeding == "upper" else float(np.sum(rec.masses)) - row[5]
        detector.reset(row[0], row[2])
        reason = "duration"
        while float(world.time_s) - start < length_s - 0.5 * dt:
            world.step(n_sample)
            row = rec.sample(0.0 if feeding == "upper" else np.pi, feeding)
            t, count, upper = row[0], row[2], row[4]
            feeding_n = upper if feeding == "upper" else total_n - upper
            detector.update(t, count, feeding_n)
            if progress is not None:
                progress(name, t - start, length_s)
            if feeding_n == 0:
                reason = "empty"
                break
            if detector.clogged_for_s(t) >= hg.clog.give_up_after_s:
                reason = "clogged"
                break
        phases.append(Phase(name=name, start_s=start, end_s=float(world.time_s), feeding_bulb=feeding,
                            feed_mass_kg=float(feed_mass), direction=1 if feeding == "upper" else -1,
                            end_reason=reason))

    rev = hg.reversal
    watch(DISCHARGE, rev.at_time_s if rev is not None else hg.discharge.duration_s, "upper")
    if rev is not None:
        start = float(world.time_s)
        n_turn = max(1, int(round(rev.rotation_time_s / GRAVITY_UPDATES_PER_TURN / dt)))
        next_sample = world.step_count + n_sample
        feed_mass = rec.rows[-1][5]
        while float(world.time_s) - start < rev.rotation_time_s - 0.5 * dt:
            angle = turn_angle_rad(float(world.time_s) - start, rev.rotation_time_s)
            world.gravity_mps2 = gravity_at(angle, scenario.gravity_mps2)
            world.step(n_turn)
            if world.step_count >= next_sample:
                next_sample = world.step_count + n_sample
                rec.sample(turn_angle_rad(float(world.time_s) - start, rev.rotation_time_s), "upper")
                if progress is not None:
                    progress(TURN, float(world.time_s) - start, rev.rotation_time_s)
        world.gravity_mps2 = gravity_at(np.pi, scenario.gravity_mps2)
        phases.append(Phase(name=TURN, start_s=start, end_s=float(world.time_s), feeding_bulb="upper",
                            feed_mass_kg=float(feed_mass), direction=1, end_reason="duration"))
        watch(AFTER_TURN, rev.run_after_s, "lower")
    return HourglassRun(scenario=scenario, bed=bed, dt_s=dt, records=rec.arrays(), clog_events=detector.events,
                        phases=phases, wall_time_s=time.monotonic() - wall_start)
