"""The phase both sides of the ROS overhead benchmark step: a poured, settled bed tapped for a fixed number of taps.

    phase = prepare_tap_phase(scenario, taps=1, workdir=path)   # pours once (headless), saves the bed, plans chunks
    phase.checkpoint_path, phase.chunks, phase.start_time_s, phase.end_time_s, phase.dt_s, phase.steps

    phase.save(path); TapPhase.load(path)                          # the same phase in another process (JSON)

The bed is poured once with the simulation's own Experiment (vtap_bringup.headless_run.pour) and saved with the
engine's checkpoint, so the bare engine (Experiment.from_checkpoint) and the node (its load_checkpoint service) start
from the same bit-identical world. The taps are planned as the tapper plans them (vtap_tapper.plate_plan, chunks of
the tapper's default command horizon, the untapped reading at t0 and one reading per tap), and end with the tapper's
final message, so both sides take the same steps and the same readings.
"""
from __future__ import annotations

import json
import math
import pathlib
from dataclasses import dataclass
from typing import List

import numpy as np

import vtap_scenario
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
    scenario_path: pathlib.Path   # the scenario as YAML (what the node loads)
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

    def save(self, path: pathlib.Path) -> None:
        """The phase as JSON; the chunks are planned again from the scenario on load (deterministic)."""
        data = {"scenario_path": str(self.scenario_path), "checkpoint_path": str(self.checkpoint_path),
                "grains": self.grains, "taps": self.taps, "dt_s": self.dt_s, "start_time_s": self.start_time_s,
                "end_time_s": self.end_time_s}
        path.write_text(json.dumps(data, indent=1), encoding="utf-8")

    @classmethod
    def load(cls, path: pathlib.Path) -> "TapPhase":
        d = json.loads(path.read_text(encoding="utf-8"))
        scenario = vtap_scenario.load_file(d["scenario_path"])
        return cls(scenario=scenario, scenario_path=pathlib.Path(d["scenario_path"]),
                   checkpoint_path=pathlib.Path(d["checkpoint_path"]), grains=d["grains"], taps=d["taps"],
                   dt_s=d["dt_s"], start_time_s=d["start_time_s"], end_time_s=d["end_time_s"],
                   chunks=plan_taps(scenario, clock_time_s(d["start_time_s"]), d["taps"]))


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
    """Pour and settle the scenario's fill (no ROS), save the scenario and the bed in workdir, plan the taps."""
    workdir.mkdir(parents=True, exist_ok=True)
    scenario_path = workdir / "scenario.yaml"
    scenario_path.write_text(scenario.to_yaml(), encoding="utf-8")
    scenario = vtap_scenario.load_file(scenario_path)  # exactly what the node and a bare process load
    exp = Experiment(scenario, threads=threads)
    poured = pour(exp)
    if not poured.settled:
        raise RuntimeError(f"the bench bed did not settle: {poured.message}")
    path = workdir / f"{scenario.name or 'scenario'}_settled.vtap"
    exp.world.save(str(path))
    t0 = clock_time_s(exp.time_s)  # the program start as the tapper reads it from /clock
    chunks = plan_taps(scenario, t0, taps)
    end = max(c.horizon_s for c in chunks if c.has_knots)
    return TapPhase(scenario=scenario, scenario_path=scenario_path, checkpoint_path=path,
                    grains=int(exp.world.n_particles), taps=int(taps),
                    dt_s=float(exp.world.dt_s), start_time_s=exp.time_s, end_time_s=end, chunks=chunks)
