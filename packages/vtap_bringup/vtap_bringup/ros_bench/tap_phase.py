"""The phase both sides of the ROS overhead benchmark step: a poured, settled bed tapped for a fixed number of taps.

    phase = prepare_tap_phase(scenario, taps=1, workdir=path)   # pours once (headless), saves the bed, plans chunks
    phase.checkpoint_path, phase.chunks, phase.start_time_s, phase.end_time_s, phase.dt_s, phase.steps

The bed is poured once with the simulation's own Experiment (vtap_bringup.headless_run.pour) and saved with the
engine's checkpoint, so the bare engine (Experiment.from_checkpoint) and the node (its load_checkpoint service) start
from the same bit-identical world. The taps are planned as the tapper plans them (vtap_tapper.plate_plan, chunks of
the tapper's default command horizon, the untapped reading at t0 and one reading per tap), and end with the tapper's
final message, so both sides take the same steps and the same readings.
"""
from __future__ import annotations

import math
import pathlib
from dataclasses import dataclass
from typing import List

import numpy as np

from vtap_bringup.headless_run import COMMAND_HORIZON_S, clock_time_s, pour
from vtap_scenario import FieldError, Scenario
from vtap_sim.experiment import Experiment
from vtap_sim.plate_commands import PlateChunk
from vtap_tapper.plate_plan import plan_chunk, split_step, taps_per_chunk

PROGRAM_ID = "bench_ros_overhead"


@dataclass(frozen=True)
class TapPhase:
    """A settled bed on disk and the plate commands that tap it; both sides step from start_time_s to end_time_s."""

    scenario: Scenario
    checkpoint_path: pathlib.Path
    grains: int
    taps: int
    dt_s: float
    start_time_s: float
    end_time_s: float
    chunks: List[PlateChunk]   # the knotted chunks, then the final message

    @property
    def steps(self) -> int:
        """Engine steps from the program start to the first step at or after its last horizon."""
        return math.ceil((self.end_time_s - self.start_time_s) / self.dt_s - 1e-9)


def plan_taps(scenario: Scenario, t0_s: float, taps: int) -> List[PlateChunk]:
    """taps taps from t0_s, as the tapper would command one program step of that many taps, then the final message."""
    if taps < 1:
        raise FieldError("taps", taps, ">= 1")
    profile = scenario.tap_profile()
    chunks = []
    for index, (first, n) in enumerate(split_step(1, taps, taps_per_chunk(profile, COMMAND_HORIZON_S))):
        c = plan_chunk(profile, t0_s, first, n)
        chunks.append(PlateChunk(PROGRAM_ID, index, c.t_s, c.z_m, c.vz_mps, c.horizon_s, c.reading_tap_index,
                                 c.reading_t_s))
    none = np.zeros(0)
    chunks.append(PlateChunk(PROGRAM_ID, len(chunks), none, none, none, 0.0, (), (), final=True))
    return chunks


def prepare_tap_phase(scenario: Scenario, taps: int, workdir: pathlib.Path, threads: int = 1) -> TapPhase:
    """Pour and settle the scenario's fill (no ROS), save the bed in workdir, plan the taps."""
    exp = Experiment(scenario, threads=threads)
    poured = pour(exp)
    if not poured.settled:
        raise RuntimeError(f"the bench bed did not settle: {poured.message}")
    workdir.mkdir(parents=True, exist_ok=True)
    path = workdir / f"{scenario.name or 'scenario'}_settled.vtap"
    exp.world.save(str(path))
    t0 = clock_time_s(exp.time_s)  # the program start as the tapper reads it from /clock
    chunks = plan_taps(scenario, t0, taps)
    end = max(c.horizon_s for c in chunks if c.has_knots)
    return TapPhase(scenario=scenario, checkpoint_path=path, grains=int(exp.world.n_particles), taps=int(taps),
                    dt_s=float(exp.world.dt_s), start_time_s=exp.time_s, end_time_s=end, chunks=chunks)
