"""Side A of the ROS overhead benchmark: the tap phase on the bare engine, no ROS in the process.

The World is built exactly as the node builds it (vtap_sim.experiment.Experiment.from_checkpoint, the node's
load_checkpoint path), the same plate chunks are submitted and it is advanced in large batches (the headless
runner's batch size), so what is timed is the engine's stepping plus the same commanded readings the node takes.
"""
from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Callable, Optional

from vtap_bringup.headless_run import ADVANCE_STEPS
from vtap_bringup.ros_bench.tap_phase import TapPhase
from vtap_sim.experiment import Experiment, ProgramFinished

# on_progress(steps done, steps planned)
ProgressCallback = Callable[[int, int], None]


@dataclass(frozen=True)
class BareResult:
    steps: int
    wall_s: float
    cpu_s: float          # CPU time of this process (all its threads) while stepping
    end_time_s: float

    @property
    def steps_per_s(self) -> float:
        return self.steps / self.wall_s


def run_bare(phase: TapPhase, threads: int, on_progress: Optional[ProgressCallback] = None) -> BareResult:
    """Step the phase from its settled bed to the end of its taps; the steps taken and the wall time they took."""
    exp = Experiment.from_checkpoint(phase.scenario, str(phase.checkpoint_path), threads=threads)
    for chunk in phase.chunks:
        exp.plate.submit(chunk, exp.time_s)
    first = int(exp.world.step_count)
    start = time.perf_counter()
    cpu = time.process_time()
    while True:
        result = exp.advance(ADVANCE_STEPS)
        if on_progress is not None:
            on_progress(int(exp.world.step_count) - first, phase.steps)
        if result.steps == 0 or any(isinstance(ev, ProgramFinished) for ev in result.events):
            break
    wall = time.perf_counter() - start
    cpu = time.process_time() - cpu
    steps = int(exp.world.step_count) - first
    if exp.time_s < phase.end_time_s - 0.5 * phase.dt_s:
        raise RuntimeError(f"the bare run stopped at t = {exp.time_s!r} s before the phase's end "
                           f"{phase.end_time_s!r} s ({exp.plate.describe()})")
    return BareResult(steps=steps, wall_s=wall, cpu_s=cpu, end_time_s=exp.time_s)
