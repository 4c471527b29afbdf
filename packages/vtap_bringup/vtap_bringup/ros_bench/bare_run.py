"""Side A of the ROS overhead benchmark: the tap phase on the bare engine, no ROS in the process.

    python -m vtap_bringup.ros_bench.bare_run --phase phase.json [--threads 1]   # one JSON line: steps, wall_s, ...

The benchmark runs it as a fresh child process, like the node (same start from a checkpoint, no state left from
the pour in the measuring process).

The World is built exactly as the node builds it (vtap_sim.experiment.Experiment.from_checkpoint, the node's
load_checkpoint path), the same plate chunks are submitted and it is advanced in large batches (the headless
runner's batch size), so what is timed is the engine's stepping plus the same commanded readings the node takes.
"""
from __future__ import annotations

import argparse
import dataclasses
import json
import pathlib
import subprocess
import sys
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


def run_bare_subprocess(phase_file: pathlib.Path, threads: int, timeout_s: float = 3600.0) -> BareResult:
    """run_bare in a fresh child process (python -m vtap_bringup.ros_bench.bare_run)."""
    proc = subprocess.run([sys.executable, "-m", "vtap_bringup.ros_bench.bare_run", "--phase", str(phase_file),
                           "--threads", str(int(threads))], capture_output=True, text=True, timeout=timeout_s)
    lines = proc.stdout.strip().splitlines()
    if proc.returncode != 0 or not lines:
        raise RuntimeError(f"the bare run failed (exit code {proc.returncode}): {proc.stderr.strip()[-2000:]}")
    return BareResult(**json.loads(lines[-1]))


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description="One bare-engine run of a saved tap phase (prints JSON).")
    parser.add_argument("--phase", required=True, help="phase JSON written by TapPhase.save")
    parser.add_argument("--threads", type=int, default=1)
    args = parser.parse_args(argv)
    result = run_bare(TapPhase.load(pathlib.Path(args.phase)), args.threads)
    print(json.dumps(dataclasses.asdict(result)), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
