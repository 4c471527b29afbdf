"""The headless experiment: one World built from a scenario, poured, settled, tapped by plate commands, measured.

No ROS here (the node wraps it; tests and scripts use it directly):

    exp = Experiment(vtap_scenario.load("scenarios/smoke.yaml"))
    exp.start_pour()
    while exp.mode == POURING:
        exp.advance(max_steps=2000)          # events: PourFinished when settled (or given up)
    bulk = exp.measure(tap_index=0)          # BedState: the engine's measurements of the bed now
    exp.plate.submit(chunk, exp.time_s)      # a PlateChunk (vtap_sim.plate_commands) from the tapper
    events = exp.advance(max_steps=2000)     # Reading(tap_index, t_s, state) at the commanded times, ...

Stepping rules (why the physics does not depend on when anything is called, only on what was commanded):
- advance() steps only while pouring or while a plate program has an installed horizon ahead; idle it returns at once.
- Pour: the settle test runs every settle_check_steps steps counted from the start of the pour, so the pour ends
  at the same step whatever the batch sizes. Settled = after settle.min_time_s, mean kinetic energy per grain below
  its threshold and the fastest grain (or the settle.speed_quantile of the grains' speeds) below
  settle.max_speed_mps at every check for settle.hold_time_s (so a momentary lull on impact, or a few grains still
  falling onto a quiet bed, does not end the pour).
- Pour in batches (fill.stages.count > 1): at a settle check, the next batch is placed just above the bed once the
  one before has had its free-fall time and the grains are slower than stages.release_speed_mps (or
  stages.max_interval_s has passed); the settle test starts with the last batch. dt is set at the start for the
  smallest grain of all batches.
- Program: see plate_commands (install at deterministic times, never past the horizon, readings at the first step
  at or after the commanded time).
- until_s only splits batches (publishing times); it never changes the steps taken.
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import Any, List, Optional, Union

import numpy as np

from vtap_scenario import FieldError, Scenario
from vtap_scenario.psd_schema import Psd
from vtap_scenario.sections import Fill
from vtap_sim import world_builder
from vtap_sim.plate_commands import PlateQueue

EMPTY = "empty"        # world built, no grains
POURING = "pouring"    # grains falling / settling
READY = "ready"        # poured; idle or tapping
SETTLE_CHECK_STEPS = 500


@dataclass(frozen=True)
class BedState:
    """The engine's measurements of the bed at one instant (SI units; heights above the container base).

    bulk_packing_fraction is that of the scenario's bulk region (measurement exclusions); for a bed shallower than
    the bottom + surface exclusions, that of its whole height (still away from the wall)."""

    time_s: float
    tap_index: int
    particle_count: int
    total_mass_kg: float
    bulk_packing_fraction: float
    bed_height_m: float
    apparent_density_kgpm3: float
    apparent_packing_fraction: float
    layer_edges_m: np.ndarray
    layer_packing_fraction: np.ndarray
    kinetic_energy_j: float
    max_speed_mps: float
    mean_coordination_number: float

    @property
    def volume_m3(self) -> float:
        """The volume a person reads on the graduated cylinder: pi R^2 x bed height."""
        return self.total_mass_kg / self.apparent_density_kgpm3 if self.apparent_density_kgpm3 > 0 else math.nan

    def to_json(self) -> dict[str, Any]:
        return {k: (v.tolist() if isinstance(v, np.ndarray) else v) for k, v in self.__dict__.items()}

    @classmethod
    def from_json(cls, d: dict[str, Any]) -> "BedState":
        return cls(**{k: (np.asarray(v) if isinstance(v, list) else v) for k, v in d.items()})


@dataclass(frozen=True)
class Reading:
    """A commanded reading: the bed measured at the first step at or after t_s (stamped t_s)."""

    tap_index: int
    t_s: float
    state: BedState
    program_id: str


@dataclass(frozen=True)
class PourFinished:
    settled: bool
    message: str
    state: BedState


@dataclass(frozen=True)
class ProgramFinished:
    program_id: str
    time_s: float


Event = Union[Reading, PourFinished, ProgramFinished]


@dataclass
class AdvanceResult:
    steps: int = 0
    events: List[Event] = field(default_factory=list)


@dataclass
class _Pour:
    start_time_s: float
    start_step: int
    settle_ke_per_grain_j: float
    min_time_s: float
    max_time_s: float
    count: int
    max_speed_mps: float = math.inf
    speed_quantile: float = 1.0
    hold_time_s: float = 0.0
    quiet_since_s: Optional[float] = None  # sim time of the first check of the current run of quiet checks
    fill: Optional[Fill] = None
    pending: List[np.ndarray] = field(default_factory=list)  # radii of the batches still to place (fill.stages)
    batches: int = 1
    released_s: float = 0.0  # sim time the latest batch was placed (the settle test's min/max time count from it)
    fall_s: float = 0.0      # free-fall time over that batch's column and gap: the earliest the next one follows

    def to_json(self) -> dict[str, Any]:
        """JSON-ready; the fill is left out (a pour kept in a checkpoint is of the scenario's fill)."""
        out = {k: v for k, v in self.__dict__.items() if k not in ("fill", "pending")}
        out["pending"] = [b.tolist() for b in self.pending]
        return out

    @classmethod
    def from_json(cls, d: dict[str, Any], fill: Fill) -> "_Pour":
        values = {k: v for k, v in d.items() if k != "pending"}
        return cls(**values, fill=fill, pending=[np.asarray(b, dtype=float) for b in d["pending"]])


class Experiment:
    """One World and what is done to it. Not thread safe: the node serialises access with a lock."""

    def __init__(self, scenario: Scenario, threads: int = 0, settle_check_steps: int = SETTLE_CHECK_STEPS) -> None:
        self.scenario: Scenario = scenario
        self.world, self.ids = world_builder.build_world(scenario, threads=threads)
        self.mode: str = EMPTY
        self.plate: PlateQueue = PlateQueue()
        self.tap_index: int = 0
        self.settle_check_steps: int = int(settle_check_steps)
        self._pour: Optional[_Pour] = None
        self._solid_volume_m3: float = 0.0
        self._mass_kg: float = 0.0
        self.step_wall_s: float = 0.0  # wall time spent inside World.step (the node reports its share of wall time)

    @classmethod
    def from_checkpoint(cls, scenario: Scenario, path: str, threads: int = 0,
                        state: Optional[dict[str, Any]] = None) -> "Experiment":
        """An experiment whose world is restored from World.save(path): with the state() saved beside it, the
        experiment as it was (pouring, or tapping with the plate program's queue), stepping on bit for bit as the
        saved one would; without, a poured bed (mode READY, no program)."""
        import vtap_engine

        exp = cls(scenario, threads=threads)
        world = vtap_engine.World.load(path)
        world.threads = int(threads)
        exp.world = world
        exp.mode = READY if world.n_particles else EMPTY
        if state is not None:
            exp.mode, exp.tap_index = state["mode"], int(state["tap_index"])
            exp._pour = _Pour.from_json(state["pour"], scenario.fill) if state["pour"] is not None else None
            exp.plate = PlateQueue.from_state(state["plate"])
        exp._cache_totals()
        return exp

    def state(self) -> dict[str, Any]:
        """What the world's checkpoint (World.save) does not hold, JSON-ready: the mode, the pour under way and the
        plate program's queue (Experiment.from_checkpoint takes it back). ValueError for a pour of another fill than
        the scenario's (the node's Pour action can pour one; a checkpoint keeps only the scenario's)."""
        p = self._pour
        if p is not None and p.fill != self.scenario.fill:
            raise ValueError("a pour of another fill than the scenario's cannot be kept in a checkpoint")
        return {"mode": self.mode, "tap_index": self.tap_index, "pour": p.to_json() if p else None,
                "plate": self.plate.state()}

    # ---- state -------------------------------------------------------------------------------------------------
    @property
    def time_s(self) -> float:
        return float(self.world.time_s)

    @property
    def radius_m(self) -> float:
        return self.ids.radius_m

    @property
    def container_z_m(self) -> float:
        return float(self.world.container_offset_m[2])

    @property
    def container_vz_mps(self) -> float:
        return float(self.world.container_velocity_mps[2])

    def _cache_totals(self) -> None:
        r = np.asarray(self.world.radii)
        self._solid_volume_m3 = float(np.sum(4.0 / 3.0 * np.pi * r**3))
        self._mass_kg = float(np.sum(self.world.masses))

    # ---- pour --------------------------------------------------------------------------------------------------
    def start_pour(self, fill: Optional[Fill] = None, psd: Optional[Psd] = None,
                   settle_ke_per_grain_j: float = 0.0) -> int:
        """Sample the grains, place the first batch (all of them unless fill.stages.count > 1), set dt and start the
        fall. Returns the grain count of the whole fill (FieldError if bad)."""
        if self.mode != EMPTY:
            raise FieldError("fill", self.mode, "an empty container (reset or load the scenario again first)")
        fill = fill or self.scenario.fill
        batches = world_builder.sample_batches(self.scenario, fill, psd)
        plan = world_builder.plan_batch(self.scenario, fill, batches[0], 0, float(fill.column.z_bottom_m))
        world_builder.add_fill(self.world, self.ids, plan)
        limit_s = None
        if len(batches) > 1:  # a later batch may hold the smallest grain, which sets the stable limit
            d_min_m = 2.0 * min(float(b.min()) for b in batches)
            limit_s = world_builder.critical_dt_s(self.scenario, fill, d_min_m)
        world_builder.set_time_step(self.world, self.scenario.time_step, limit_s)
        settle = fill.settle
        ke = settle_ke_per_grain_j if settle_ke_per_grain_j > 0 else settle.kinetic_energy_per_grain_j
        self._pour = _Pour(start_time_s=self.time_s, start_step=int(self.world.step_count),
                           settle_ke_per_grain_j=ke, min_time_s=settle.min_time_s, max_time_s=settle.max_time_s,
                           count=sum(int(b.size) for b in batches), max_speed_mps=settle.max_speed_mps,
                           speed_quantile=settle.speed_quantile, hold_time_s=settle.hold_time_s, fill=fill,
                           pending=batches[1:], batches=len(batches), released_s=self.time_s,
                           fall_s=self._fall_time_s(plan, fill))
        self._cache_totals()
        self.mode = POURING
        return self._pour.count

    def _fall_time_s(self, plan: world_builder.FillPlan, fill: Fill) -> float:
        drop_m = plan.column_top_m - plan.column_bottom_m + float(fill.stages.gap_m)
        return math.sqrt(2.0 * drop_m / self.scenario.gravity_mps2) if self.scenario.gravity_mps2 > 0 else 0.0

    def pour_batches(self) -> tuple[int, int]:
        """(batches placed, batches in all) of the pour under way; (0, 0) when none is."""
        p = self._pour
        return (p.batches - len(p.pending), p.batches) if p else (0, 0)

    def pour_grains(self) -> tuple[int, int]:
        """(grains placed, grains of the whole fill) of the pour under way; (0, 0) when none is."""
        p = self._pour
        return (int(self.world.n_particles), p.count) if p else (0, 0)

    def _place_next_batch(self, p: _Pour) -> None:
        fill = p.fill
        assert fill is not None
        index = p.batches - len(p.pending)
        bottom_m = world_builder.next_batch_bottom_m(self.world, fill)
        plan = world_builder.plan_batch(self.scenario, fill, p.pending.pop(0), index, bottom_m)
        world_builder.add_fill(self.world, self.ids, plan)
        p.released_s = self.time_s
        p.fall_s = self._fall_time_s(plan, fill)
        p.quiet_since_s = None
        self._cache_totals()

    def cancel_pour(self) -> None:
        """Stop settling where the bed is (it counts as poured, not settled)."""
        if self.mode == POURING:
            self.mode = READY
            self._pour = None

    # ---- stepping ----------------------------------------------------------------------------------------------
    def _steps_to(self, t_s: float) -> int:
        """Steps until the first step whose time is >= t_s (0 if already there)."""
        if self.time_s >= t_s:
            return 0
        return max(1, math.ceil((t_s - self.time_s) / self.world.dt_s - 1e-9))

    def _step(self, n: int) -> None:
        if n > 0:
            start = time.perf_counter()
            self.world.step(int(n))
            self.step_wall_s += time.perf_counter() - start

    def advance(self, max_steps: int, until_s: Optional[float] = None) -> AdvanceResult:
        """Step at most max_steps (and not beyond the first step at or after until_s, if given); returns the steps
        taken and the events. Idle (no pour, no installed program horizon ahead): returns at once with 0 steps."""
        result = AdvanceResult()
        if self.mode == POURING:
            self._advance_pour(max_steps, until_s, result)
        elif self.mode == READY:
            self._advance_program(max_steps, until_s, result)
        return result

    def _advance_pour(self, max_steps: int, until_s: Optional[float], result: AdvanceResult) -> None:
        p = self._pour
        assert p is not None
        done = int(self.world.step_count) - p.start_step
        to_check = self.settle_check_steps - done % self.settle_check_steps
        n = min(max_steps, to_check)
        if until_s is not None:
            n = min(n, max(1, self._steps_to(until_s)))
        self._step(n)
        result.steps += n
        if (int(self.world.step_count) - p.start_step) % self.settle_check_steps:
            return
        elapsed = self.time_s - p.start_time_s
        speed = world_builder.settle_speed_mps(self.world, p.speed_quantile)
        if p.pending:  # a pour in batches: the next one once the last has fallen and the bed is (nearly) still
            stages = p.fill.stages
            since = self.time_s - p.released_s
            if since >= p.fall_s and (speed < stages.release_speed_mps or since >= stages.max_interval_s):
                self._place_next_batch(p)
            return
        settling = self.time_s - p.released_s  # the settle test's clock starts with the last batch
        ke = float(self.world.kinetic_energy_j()) / max(1, p.count)
        quiet = settling >= p.min_time_s and ke < p.settle_ke_per_grain_j and speed < p.max_speed_mps
        which = world_builder.settle_speed_name(p.speed_quantile)
        if not quiet:
            p.quiet_since_s = None
        elif p.quiet_since_s is None:
            p.quiet_since_s = elapsed
        staged = (f" ({settling:.4g} s after the last of {p.batches} batches, fill.stages)" if p.batches > 1 else "")
        if quiet and elapsed - p.quiet_since_s >= p.hold_time_s:
            message = (f"settled after {elapsed:.4g} s of sim time{staged}: kinetic energy per grain {ke:.3g} J < "
                       f"{p.settle_ke_per_grain_j:.3g} J and {which} {speed:.3g} m/s < {p.max_speed_mps:.3g} m/s "
                       f"since {p.quiet_since_s:.4g} s")
            self._finish_pour(True, message, result)
        elif settling >= p.max_time_s:
            # each criterion with its threshold: a bed can be still on average while one grain keeps rattling
            verdict = {True: "met", False: "not met"}
            message = (f"not settled after {elapsed:.4g} s{staged} (settle.max_time_s): kinetic energy per grain "
                       f"{ke:.3g} J "
                       f"(settle.kinetic_energy_per_grain_j {p.settle_ke_per_grain_j:.3g} J: "
                       f"{verdict[ke < p.settle_ke_per_grain_j]}), {which} {speed:.3g} m/s "
                       f"(settle.max_speed_mps {p.max_speed_mps:.3g} m/s: {verdict[speed < p.max_speed_mps]})")
            self._finish_pour(False, message, result)

    def _finish_pour(self, settled: bool, message: str, result: AdvanceResult) -> None:
        self.mode = READY
        self._pour = None
        self.tap_index = 0
        result.events.append(PourFinished(settled=settled, message=message, state=self.measure(0)))

    def pour_progress(self) -> tuple[float, float, float]:
        """(sim time since the pour started [s], kinetic energy per grain [J], grain speed [m/s]: the fastest's, or
        the settle.speed_quantile of them): the figures the settle test compares with its thresholds."""
        p = self._pour
        n = max(1, self.world.n_particles)
        return (self.time_s - p.start_time_s if p else 0.0, float(self.world.kinetic_energy_j()) / n,
                world_builder.settle_speed_mps(self.world, p.speed_quantile if p else 1.0))

    def _advance_program(self, max_steps: int, until_s: Optional[float], result: AdvanceResult) -> None:
        q = self.plate
        budget = int(max_steps)
        while True:
            self._take_readings(result)
            chunk = q.install_due(self.time_s)
            if chunk is not None:
                self.world.set_container_trajectory(chunk.t_s, chunk.z_m, chunk.vz_mps)
                continue
            finished = q.end_if_done(self.time_s)
            if finished is not None:
                result.events.append(ProgramFinished(program_id=finished, time_s=self.time_s))
                return
            limit = q.step_limit_s()
            if limit is None or budget <= 0 or self.time_s >= limit:
                return
            if until_s is not None and result.steps > 0 and self.time_s >= until_s:
                return
            stop = limit
            nxt = q.next_reading_s()
            if nxt is not None:
                stop = min(stop, nxt)
            if until_s is not None and until_s > self.time_s:
                stop = min(stop, until_s)
            n = min(budget, self._steps_to(stop))
            self._step(n)
            budget -= n
            result.steps += n

    def _take_readings(self, result: AdvanceResult) -> None:
        for t_s, tap in self.plate.pop_due_readings(self.time_s):
            self.tap_index = tap
            result.events.append(Reading(tap_index=tap, t_s=t_s, state=self.measure(tap),
                                         program_id=self.plate.program_id))

    # ---- measurement -------------------------------------------------------------------------------------------
    def measure(self, tap_index: Optional[int] = None) -> BedState:
        """The bed now, measured by the engine (vtap_engine.measure): free-surface level, bulk and per-layer
        packing, apparent density; heights are relative to the container base (it moves while tapping)."""
        from vtap_engine import measure

        w = self.world
        m = self.scenario.measurement
        tap = self.tap_index if tap_index is None else int(tap_index)
        n = int(w.n_particles)
        base = self.container_z_m
        if n == 0:
            empty = np.zeros(0)
            return BedState(self.time_s, tap, 0, 0.0, 0.0, 0.0, 0.0, 0.0, empty, empty, 0.0, 0.0, 0.0)
        pos, radii = w.positions, w.radii
        level = measure.free_surface_level_m(pos, radii, self.radius_m, base_z_m=base)
        height = level - base
        try:
            bulk = measure.bulk_packing_fraction(pos, radii, self.radius_m, wall_gap_m=m.wall_exclusion_m,
                                                 bottom_gap_m=m.bottom_exclusion_m, top_gap_m=m.surface_exclusion_m,
                                                 free_surface_z_m=level, base_z_m=base)
        except ValueError:  # a bed shallower than the bottom + surface exclusions: its whole height
            bulk = measure.bulk_packing_fraction(pos, radii, self.radius_m, wall_gap_m=m.wall_exclusion_m,
                                                 bottom_gap_m=0.0, top_gap_m=0.0, free_surface_z_m=level,
                                                 base_z_m=base) if height > 0 else 0.0
        apparent = measure.apparent_density_kgpm3(self._mass_kg, self.radius_m, height) if height > 0 else 0.0
        volume = np.pi * self.radius_m**2 * height
        layers = max(1, math.ceil(height / m.layer_thickness_m))
        edges = np.arange(layers + 1) * m.layer_thickness_m
        profile = np.asarray(w.packing_profile(edges + base, self.radius_m), dtype=np.float64)
        return BedState(
            time_s=self.time_s, tap_index=tap, particle_count=n, total_mass_kg=self._mass_kg,
            bulk_packing_fraction=float(bulk), bed_height_m=float(height), apparent_density_kgpm3=float(apparent),
            apparent_packing_fraction=float(self._solid_volume_m3 / volume) if volume > 0 else 0.0,
            layer_edges_m=edges, layer_packing_fraction=profile, kinetic_energy_j=float(w.kinetic_energy_j()),
            max_speed_mps=float(w.max_speed_mps()), mean_coordination_number=float(w.coordination_number()))

    def diagnostics(self) -> dict[str, Any]:
        """Engine figures for /diagnostics (contacts, rebuilds, max overlap ratio, energy)."""
        w = self.world
        out: dict[str, Any] = {"mode": self.mode, "sim_time_s": self.time_s, "steps": int(w.step_count),
                               "particles": int(w.n_particles), "dt_s": repr(float(w.dt_s)),  # exact (N dt)
                               "plate": self.plate.describe()}
        if w.n_particles:
            c = w.contacts()
            radii = np.asarray(w.radii)
            overlap = np.asarray(c["overlap_m"])
            if overlap.size:
                smaller = np.minimum(radii[np.asarray(c["i"])], radii[np.asarray(c["j"])])
                out["max_overlap_ratio"] = float(np.max(overlap / smaller))
            else:
                out["max_overlap_ratio"] = 0.0
            out["contacts"] = int(overlap.size)
            out["kinetic_energy_j"] = float(w.kinetic_energy_j())
            out["rebuilds"] = int(w.detector_stats()["rebuilds"])
        return out
