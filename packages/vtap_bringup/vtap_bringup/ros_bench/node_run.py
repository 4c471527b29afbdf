"""Side B of the ROS overhead benchmark: the same tap phase stepped by the real simulation node.

Three processes talk DDS: the vtap_sim node (`vtap node sim`, the checkout's params file: default publishing
periods, plus the scenario, threads and batch_steps given here), the subscriber process
(vtap_bringup.ros_bench.listener_node, which measures) and this one, which drives the node through the interfaces
the other nodes use: load_checkpoint (the settled bed) and the tapper's PlateTrajectory chunks, all sent at once
so the node never waits for a command and only its own stepping and publishing set the pace.
"""
from __future__ import annotations

import json
import pathlib
import subprocess
import sys
import time
from dataclasses import dataclass
from typing import Any, Dict, Optional

from vtap_interfaces.msg import PlateTrajectory

from vtap_bringup.experiment_client import DISCOVERY_SETTLE_S, ExperimentClient
from vtap_bringup.ros_bench.tap_phase import TapPhase
from vtap_bringup.ros_bench.thread_cpu import cpu_deltas, thread_cpu_s
from vtap_bringup.supervisor import NodeSet
from vtap_sim import ros_conversions as conv
from vtap_sim.simulation_node import QOS_PLATE

LISTENER_MODULE = "vtap_bringup.ros_bench.listener_node"


@dataclass(frozen=True)
class NodeResult:
    batch_steps: int
    figures: Dict[str, Any]   # the listener's summary (listener_node module docstring) and the node's CPU time

    @property
    def steps_per_s(self) -> float:
        """The node's rate from sim time advanced per wall second (the /clock seen by the subscriber)."""
        return float(self.figures["node_steps_per_s_clock"])


def _wait_for_line(proc: subprocess.Popen, expected: str) -> None:
    line = proc.stdout.readline().strip()  # the listener gives up by itself after its timeout
    if line != expected:
        raise RuntimeError(f"the bench listener said {line!r} instead of {expected!r} (exit code {proc.poll()})")


def _wait_for_subscriber(publisher, what: str, timeout_s: float, check) -> None:
    deadline = time.monotonic() + timeout_s
    while publisher.get_subscription_count() < 1:
        check()
        if time.monotonic() > deadline:
            raise RuntimeError(f"{what}: no subscriber within {timeout_s:g} s")
        time.sleep(0.05)


def run_node(phase: TapPhase, threads: int, batch_steps: int,
             log_dir: pathlib.Path, timeout_s: float = 900.0, parameters: Optional[Dict[str, object]] = None
             ) -> NodeResult:
    """Start the node and the subscriber, restore the bed, send the taps, return what the subscriber measured."""
    params = {"threads": int(threads), "batch_steps": int(batch_steps), **(parameters or {})}
    nodes = NodeSet(["sim"], scenario=str(phase.scenario_path), log_dir=log_dir, parameters={"sim": params}).start()
    client = listener = None
    try:
        client = ExperimentClient(check=nodes.check)
        client.wait_for_nodes(timeout_s=60.0, sim_only=True)
        restored = client.load_checkpoint(str(phase.checkpoint_path))
        if not restored.success:
            raise RuntimeError(f"load_checkpoint: {restored.message}")
        listener = subprocess.Popen(
            [sys.executable, "-m", LISTENER_MODULE, "--start-time-s", repr(phase.start_time_s),
             "--end-time-s", repr(phase.end_time_s), "--dt-s", repr(phase.dt_s), "--timeout-s", repr(timeout_s)],
            stdout=subprocess.PIPE, text=True)
        _wait_for_line(listener, "ready")
        plate = client.node.create_publisher(PlateTrajectory, "vtap/plate_trajectory", QOS_PLATE)
        _wait_for_subscriber(plate, "vtap/plate_trajectory", 30.0, nodes.check)
        time.sleep(DISCOVERY_SETTLE_S)  # both directions of every pair discovered (see ExperimentClient)
        pid = nodes.nodes[0].proc.pid
        cpu_before = thread_cpu_s(pid)
        for chunk in phase.chunks:
            plate.publish(conv.plate_trajectory(chunk))
        out, _ = listener.communicate(timeout=timeout_s + 30.0)
        used = cpu_deltas(cpu_before, thread_cpu_s(pid))  # from the first command to the end (a little idle tail)
        nodes.check()
        last = out.strip().splitlines()[-1] if out.strip() else ""
        if listener.returncode != 0 or not last.startswith("{"):
            raise RuntimeError(f"the bench listener failed (exit code {listener.returncode}): {last}")
        figures = json.loads(last)
        figures["node_cpu_s"] = sum(used.values())
        figures["node_physics_thread_cpu_s"] = max(used.values(), default=0.0)  # the busiest thread: the stepping
        figures["node_threads"] = len(used)
        return NodeResult(batch_steps=int(batch_steps), figures=figures)
    finally:
        if listener is not None and listener.poll() is None:
            listener.kill()
            listener.wait()
        if client is not None:
            client.close()
        nodes.stop()
