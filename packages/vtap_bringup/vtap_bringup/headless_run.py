"""A whole tap test from a scenario without ROS: the steps the node set takes, in one process.

    result = run_headless(vtap_scenario.load_file("scenarios/tiny.yaml"))
    result.bulk.apparent_packing_fraction, result.readings[-1].state.bulk_packing_fraction, result.report

It drives the same pieces the nodes drive, in the same order and with the same numbers, so its readings are the
ones `vtap run` reports for the scenario (tests/test_headless_run.py compares them):

- pour: vtap_sim.experiment.Experiment (the simulation node's pour, settle test and measurements);
- tap program: vtap_tapper.tap_program.TapProgram from the scenario's `tap` section (schedule, extension rule,
  cap), each step cut into chunks of whole taps (plate_plan.taps_per_chunk of the tapper's command_horizon_s)
  planned by plate_plan.plan_step from the program start t0, which is the simulation's idle time rounded to the
  nanosecond as the tapper reads it from /clock, with the scenario's tap.rest_before_reading_s before each of the
  program's readings (as `vtap run` asks the tapper for);
- readings: the Experiment's Reading events at the commanded times; the program's volume = mass / apparent
  density (vtap_tapper.tap_report.volume_m3), the numbers of the TapReport from tap_report.report_numbers.

A pour-only scenario (`tap.schedule: []`) stops after the pour: result.readings is empty, result.report None.

A run can be kept part-way and go on later, bit for bit (vtap_validate.kept_run does, for runs of hours): pour() and
run_taps() call checkpoint(...) after every batch of steps; a pour restored by
Experiment.from_checkpoint goes on where it was, and run_taps(resume=TapsUnderWay) goes on with the program.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, Callable, Dict, List, Optional, Tuple

import numpy as np

from vtap_scenario import Scenario
from vtap_sim.experiment import POURING, BedState, Experiment, PourFinished, ProgramFinished, Reading
from vtap_sim.plate_commands import PlateChunk
from vtap_tapper import tap_report
from vtap_tapper.plate_plan import plan_step, taps_per_chunk
from vtap_tapper.tap_program import Done, RunTaps, TapProgram

COMMAND_HORIZON_S = 0.5      # the tapper node's default (msgs_config/params/vtap_tapper.yaml): sets the chunk size
ADVANCE_STEPS = 20000        # engine steps per advance() call; batching never changes the physics
PROGRAM_ID = "headless"

# progress(tap_index, taps_planned, apparent_density_kgpm3, packing_fraction), as vtap_bringup.progress.TapProgress
ProgressCallback = Callable[[int, int, float, float], None]
# (sim time since the pour started [s], kinetic energy per grain [J], grain speed of the settle test [m/s])
PourProgress = Callable[[float, float, float], None]


@dataclass
class TapsUnderWay:
    """What run_taps needs, beside the experiment (whose plate queue holds the chunks already sent), to go on with a
    program part-way through: the program's start time, the next chunk's index, the readings taken so far and the
    (taps, volume) readings the program has decided on."""

    t0_s: float
    next_chunk_index: int
    readings: List[Reading]
    program_readings: List[Tuple[int, float]]

    def to_json(self) -> Dict[str, Any]:
        return {"t0_s": self.t0_s, "next_chunk_index": self.next_chunk_index,
                "readings": [{"tap_index": r.tap_index, "t_s": r.t_s, "program_id": r.program_id,
                              "state": r.state.to_json()} for r in self.readings],
                "program_readings": [list(r) for r in self.program_readings]}

    @classmethod
    def from_json(cls, d: Dict[str, Any]) -> "TapsUnderWay":
        readings = [Reading(tap_index=int(r["tap_index"]), t_s=float(r["t_s"]), program_id=r["program_id"],
                            state=BedState.from_json(r["state"])) for r in d["readings"]]
        return cls(t0_s=float(d["t0_s"]), next_chunk_index=int(d["next_chunk_index"]), readings=readings,
                   program_readings=[(int(k), float(v)) for k, v in d["program_readings"]])


# checkpoint(experiment, the tap program under way or None while pouring): called where the run can be kept
Checkpoint = Callable[[Experiment, Optional[TapsUnderWay]], None]


@dataclass
class HeadlessResult:
    """What a tap test gave: the poured bed, one reading per tap (tap 0 = the untapped bed), the tester's report."""

    scenario: Scenario
    pour_settled: bool
    pour_message: str
    bulk: BedState
    readings: List[Reading] = field(default_factory=list)
    program_message: str = ""
    report: Optional[tap_report.ReportNumbers] = None
    program_readings: List[tuple] = field(default_factory=list)  # (taps, volume m^3) the program decided on

    @property
    def taps(self) -> List[int]:
        return [r.tap_index for r in self.readings]

    def to_dict(self) -> Dict[str, Any]:
        """The figures, JSON-ready (the keys of `vtap run`'s report.json where they mean the same)."""
        b = self.bulk
        out: Dict[str, Any] = {
            "scenario": self.scenario.name,
            "pour": {"success": self.pour_settled, "message": self.pour_message, "particle_count": b.particle_count,
                     "total_mass_kg": b.total_mass_kg, "bed_height_m": b.bed_height_m,
                     "bulk_volume_m3": b.volume_m3, "bulk_density_kgpm3": b.apparent_density_kgpm3,
                     "apparent_packing_fraction": b.apparent_packing_fraction,
                     "bulk_packing_fraction": b.bulk_packing_fraction, "sim_time_s": b.time_s},
            "taps": {"message": self.program_message, "tap_index": self.taps,
                     "apparent_density_kgpm3": [r.state.apparent_density_kgpm3 for r in self.readings],
                     "packing_fraction": [r.state.apparent_packing_fraction for r in self.readings],
                     "bulk_packing_fraction": [r.state.bulk_packing_fraction for r in self.readings],
                     "bed_height_m": [r.state.bed_height_m for r in self.readings]},
            "report": None,
        }
        if self.report is not None:
            r = self.report
            out["report"] = {"total_taps": self.taps[-1], "initial_volume_m3": r.initial_volume_m3,
                             "final_volume_m3": r.final_volume_m3, "bulk_density_kgpm3": r.bulk_density_kgpm3,
                             "tapped_density_kgpm3": r.tapped_density_kgpm3, "hausner_ratio": r.hausner_ratio,
                             "compressibility_index_percent": r.compressibility_index_percent,
                             "flowability_class": r.flowability_class,
                             "reading_taps": [t for t, _ in self.program_readings],
                             "reading_volumes_m3": [v for _, v in self.program_readings],
                             "bulk_packing_fraction": self.readings[0].state.bulk_packing_fraction,
                             "tapped_packing_fraction": self.readings[-1].state.bulk_packing_fraction}
        return out


def clock_time_s(t_s: float) -> float:
    """Sim time as the tapper sees it on /clock: rounded to the nanosecond (vtap_sim.ros_conversions.time_msg)."""
    return int(round(t_s * 1e9)) * 1e-9


def pour(exp: Experiment, progress: Optional[PourProgress] = None,
         checkpoint: Optional[Checkpoint] = None) -> PourFinished:
    """Pour and settle the scenario's fill (or go on with the pour of a restored experiment still pouring); the
    PourFinished event (settled or given up). progress is called after every batch of steps with (sim time since
    the pour started [s], mean kinetic energy per grain [J], the grain speed the settle test compares, the fastest's
    or settle.speed_quantile's [m/s]): Experiment.pour_progress; checkpoint(exp, None) after every batch of steps."""
    if exp.mode != POURING:
        exp.start_pour()
    while exp.mode == POURING:
        for ev in exp.advance(ADVANCE_STEPS).events:
            if isinstance(ev, PourFinished):
                return ev
        if progress is not None:
            progress(*exp.pour_progress())
        if checkpoint is not None:
            checkpoint(exp, None)
    raise RuntimeError("the pour ended without a PourFinished event")


def _run_chunks(exp: Experiment, readings: Dict[int, Reading], wanted: int, on_reading: Callable[[Reading], None],
                kept: Callable[[], None]) -> None:
    while wanted not in readings:
        result = exp.advance(ADVANCE_STEPS)
        for ev in result.events:
            if isinstance(ev, Reading):
                readings[ev.tap_index] = ev
                on_reading(ev)
        if result.steps == 0 and wanted not in readings:
            raise RuntimeError(f"the simulation stopped before the reading of tap {wanted} ({exp.plate.describe()})")
        kept()


def run_taps(exp: Experiment, program: Optional[TapProgram] = None, progress: Optional[ProgressCallback] = None,
             command_horizon_s: float = COMMAND_HORIZON_S, checkpoint: Optional[Checkpoint] = None,
             resume: Optional[TapsUnderWay] = None) -> tuple[List[Reading], Done, TapProgram]:
    """Run the scenario's tap program (or `program`) on a poured bed, as the tapper node does. checkpoint(exp,
    TapsUnderWay) is called after every batch of steps; resume: go on with the program it describes (exp restored
    from the checkpoint taken with it, `program` a fresh one: it is brought to the same point)."""
    s = exp.scenario
    profile = s.tap_profile()
    program = program or TapProgram.from_tap_section(s.tap)
    t0 = clock_time_s(exp.time_s) if resume is None else resume.t0_s
    per_chunk = taps_per_chunk(profile, command_horizon_s)
    readings: Dict[int, Reading] = {} if resume is None else {r.tap_index: r for r in resume.readings}
    index = 0 if resume is None else resume.next_chunk_index

    def on_reading(ev: Reading) -> None:
        if progress is not None:
            progress(ev.tap_index, planned, ev.state.apparent_density_kgpm3, ev.state.apparent_packing_fraction)

    def kept() -> None:
        if checkpoint is not None:
            checkpoint(exp, TapsUnderWay(t0, index, [readings[k] for k in sorted(readings)],
                                         list(program.readings)))

    step = program.next_step()
    for taps, volume_m3 in resume.program_readings if resume is not None else ():
        step = program.record_reading(taps, volume_m3)
    sent = resume is not None  # a resumed step's chunks are in the restored plate queue
    while isinstance(step, RunTaps):
        planned = step.reading_at
        if not sent:
            for c in plan_step(profile, t0, step.reading_at - step.taps + 1, step.taps, per_chunk,
                               s.tap.rest_before_reading_s, rests_before=len(program.readings)):
                exp.plate.submit(PlateChunk(PROGRAM_ID, index, c.t_s, c.z_m, c.vz_mps, c.horizon_s,
                                            c.reading_tap_index, c.reading_t_s), exp.time_s)
                index += 1
        elif readings:
            on_reading(readings[max(readings)])  # the progress bar from where the kept run was
        sent = False
        _run_chunks(exp, readings, step.reading_at, on_reading, kept)
        state = readings[step.reading_at].state
        step = program.record_reading(step.reading_at, tap_report.volume_m3(state.total_mass_kg,
                                                                            state.apparent_density_kgpm3))
    # the final message: the container rests at the last horizon, the program ends there
    none = np.zeros(0)
    exp.plate.submit(PlateChunk(PROGRAM_ID, index, none, none, none, 0.0, (), (), final=True), exp.time_s)
    while True:
        result = exp.advance(ADVANCE_STEPS)
        if any(isinstance(ev, ProgramFinished) for ev in result.events) or result.steps == 0:
            break
    assert isinstance(step, Done)
    return [readings[k] for k in sorted(readings)], step, program


def summarise(scenario: Scenario, poured: PourFinished,
              taps: Optional[tuple[List[Reading], Done, TapProgram]]) -> HeadlessResult:
    """The HeadlessResult of a pour and (unless None) the run_taps that followed it."""
    result = HeadlessResult(scenario=scenario, pour_settled=poured.settled, pour_message=poured.message,
                            bulk=poured.state)
    if taps is None:
        result.program_message = "pour only (tap.schedule is empty)" if scenario.pour_only else "no taps"
        return result
    readings, done, program = taps
    result.readings = readings
    result.program_message = f"{done.reason} after {done.total_taps} taps"
    result.program_readings = list(program.readings)
    first, last = readings[0].state, readings[-1].state
    v0 = tap_report.volume_m3(first.total_mass_kg, first.apparent_density_kgpm3)
    vf = tap_report.volume_m3(last.total_mass_kg, last.apparent_density_kgpm3)
    if v0 > 0 and vf > 0 and not math.isnan(v0 + vf):
        result.report = tap_report.report_numbers(first.total_mass_kg, v0, vf)
    return result


def run_headless(scenario: Scenario, threads: int = 1, progress: Optional[ProgressCallback] = None,
                 experiment: Optional[Experiment] = None) -> HeadlessResult:
    """Pour, read the bulk volume, run the tap program (unless the scenario is pour-only), compute the report.
    threads: engine threads (the simulation node's default is 1; results do not depend on it)."""
    exp = experiment or Experiment(scenario, threads=threads)
    poured = pour(exp)
    taps = None
    if not scenario.pour_only and poured.state.particle_count > 0:
        taps = run_taps(exp, progress=progress)
    return summarise(scenario, poured, taps)
