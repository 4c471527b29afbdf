"""The subscriber process of the ROS overhead benchmark: consumes what the simulation node publishes, as the recorder
does, and measures the node's step rate from the outside.

    python -m vtap_bringup.ros_bench.listener_node --start-time-s T0 --end-time-s T1 --dt-s DT [--timeout-s 600]

Subscribes the particle cloud and the packing metrics *raw* (serialized CDR, the recorder's way: no deserialization),
/clock and /diagnostics. Prints `ready` once every one of them has a publisher, then one JSON line when the sim time
on /clock has reached T1 (and exits 0), or an error line and exit 1 on timeout. The window measured runs from the
first /clock change past T0 to the first /clock at or after T1 (wall times of arrival here):
  node_steps_per_s_clock  (sim time advanced / dt) / wall seconds of that window
  diagnostics_steps_per_s the node's own steps_per_s on /diagnostics, values whose 1 s window lies inside it
  engine_time_share       the node's engine_time_share on /diagnostics (the same windows): the part of the wall time
                          its physics thread spent inside World.step; what the node keeps of the engine's rate
  particles / metrics     messages and bytes received in the window, per wall second
  listener_cpu_s          this process's CPU time over the window (what consuming the messages cost)
"""
from __future__ import annotations

import argparse
import json
import statistics
import sys
import time
from typing import Dict, List, Optional, Tuple

import rclpy
from diagnostic_msgs.msg import DiagnosticArray
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
from rclpy.node import Node
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import PointCloud2
from vtap_interfaces.msg import PackingMetrics

from vtap_sim.simulation_node import QOS_CLOCK, QOS_DIAGNOSTICS, QOS_METRICS, QOS_PARTICLES

ENGINE_STATUS = "vtap_sim: engine"
# The node publishes the rate of the last full 1 s window, once per diagnostics period (1 s): a value that arrives
# this long after the window opened covers stepping only.
DIAGNOSTICS_LAG_S = 2.0


class BenchListenerNode(Node):
    """Counts the node's messages and records when its sim time moved."""

    def __init__(self, start_time_s: float, end_time_s: float, dt_s: float) -> None:
        super().__init__("vtap_bench_listener")
        self.start_time_s = start_time_s
        self.end_time_s = end_time_s
        self.dt_s = dt_s
        self.clock_changes: List[Tuple[float, float]] = []   # (wall s, sim s) of every new sim time seen
        self.cpu_at_change: List[float] = []                 # this process's CPU time [s] at each of them
        self.arrivals: Dict[str, List[Tuple[float, int]]] = {"particles": [], "metrics": []}  # (wall s, bytes)
        self.diagnostics: List[Tuple[float, float, float]] = []  # (wall s, steps_per_s, engine_time_share)
        self._last_sim_s: Optional[float] = None
        self.create_subscription(PointCloud2, "vtap/particles", lambda b: self._count("particles", b),
                                 QOS_PARTICLES, raw=True)
        self.create_subscription(PackingMetrics, "vtap/packing_metrics", lambda b: self._count("metrics", b),
                                 QOS_METRICS, raw=True)
        self.create_subscription(Clock, "/clock", self._on_clock, QOS_CLOCK)
        self.create_subscription(DiagnosticArray, "/diagnostics", self._on_diagnostics, QOS_DIAGNOSTICS)
        self.topics = ["vtap/particles", "vtap/packing_metrics", "/clock", "/diagnostics"]

    def connected(self) -> bool:
        return all(self.count_publishers(t) > 0 for t in self.topics)

    def _count(self, topic: str, data: bytes) -> None:
        self.arrivals[topic].append((time.monotonic(), len(data)))

    def _on_clock(self, msg: Clock) -> None:
        t = msg.clock.sec + msg.clock.nanosec * 1e-9
        if t != self._last_sim_s:
            self._last_sim_s = t
            self.clock_changes.append((time.monotonic(), t))
            self.cpu_at_change.append(time.process_time())

    def _on_diagnostics(self, msg: DiagnosticArray) -> None:
        for status in msg.status:
            if status.name == ENGINE_STATUS:
                values = {kv.key: kv.value for kv in status.values}
                if "steps_per_s" in values:
                    self.diagnostics.append((time.monotonic(), float(values["steps_per_s"]),
                                             float(values.get("engine_time_share", "nan"))))

    @property
    def finished(self) -> bool:
        return self._last_sim_s is not None and self._last_sim_s >= self.end_time_s - 0.5 * self.dt_s

    def summary(self) -> dict:
        """The window's figures (see the module docstring)."""
        moving = [k for k, (_, t) in enumerate(self.clock_changes) if t > self.start_time_s + 0.5 * self.dt_s]
        first = moving[0]
        last = next(k for k in moving if self.clock_changes[k][1] >= self.end_time_s - 0.5 * self.dt_s)
        (w1, t1), (w2, t2) = self.clock_changes[first], self.clock_changes[last]
        wall = w2 - w1
        out = {"listener_cpu_s": self.cpu_at_change[last] - self.cpu_at_change[first],
               "window_wall_s": wall, "window_sim_s": t2 - t1, "window_steps": round((t2 - t1) / self.dt_s),
               "node_steps_per_s_clock": (t2 - t1) / self.dt_s / wall if wall > 0 else float("nan"),
               "clock_changes_per_s": (last - first + 1) / wall if wall > 0 else 0.0}
        inside = [(v, share) for w, v, share in self.diagnostics if w1 + DIAGNOSTICS_LAG_S <= w <= w2]
        out["diagnostics_steps_per_s"] = [v for v, _ in inside]
        out["diagnostics_steps_per_s_median"] = statistics.median(v for v, _ in inside) if inside else None
        out["engine_time_share"] = [share for _, share in inside]
        out["engine_time_share_median"] = statistics.median(share for _, share in inside) if inside else None
        for topic, arrivals in self.arrivals.items():
            got = [b for w, b in arrivals if w1 <= w <= w2]
            out[f"{topic}_messages"] = len(got)
            out[f"{topic}_messages_per_s"] = len(got) / wall if wall > 0 else 0.0
            out[f"{topic}_bytes_per_s"] = sum(got) / wall if wall > 0 else 0.0
        return out


def main(args=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--start-time-s", type=float, required=True)
    parser.add_argument("--end-time-s", type=float, required=True)
    parser.add_argument("--dt-s", type=float, required=True)
    parser.add_argument("--timeout-s", type=float, default=600.0)
    argv = rclpy.utilities.remove_ros_args(args if args is not None else sys.argv)[1:]
    opts = parser.parse_args(argv)
    rclpy.init(args=args)
    node = BenchListenerNode(opts.start_time_s, opts.end_time_s, opts.dt_s)
    executor = SingleThreadedExecutor()
    executor.add_node(node)
    code = 1
    try:
        deadline = time.monotonic() + opts.timeout_s
        announced = False
        while time.monotonic() < deadline and not node.finished:
            executor.spin_once(timeout_sec=0.1)
            if not announced and node.connected():
                print("ready", flush=True)
                announced = True
        if node.finished:
            print(json.dumps(node.summary()), flush=True)
            code = 0
        else:
            print(f"error: the sim time did not reach {opts.end_time_s!r} s within {opts.timeout_s:g} s "
                  f"(last seen {node.clock_changes[-1][1] if node.clock_changes else None})", flush=True)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
    sys.exit(code)


if __name__ == "__main__":
    main()
