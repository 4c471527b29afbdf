"""What `vtap run` records for its report besides the action results: the layer profile of every tap reading,
the grains before and after tapping (for segregation by species), and the provenance.

    capture = RunCapture(client.node)     # subscribes to vtap/packing_metrics, vtap/particles, vtap/container_pose
    ...                                   # pour, taps
    report.update(capture.to_dict())      # {"profiles": [...], "grains": {"before", "after"}, "provenance": {...}}

Readings: the first PackingMetrics of each tap index k >= 1 (the one the simulation publishes when it measures the
bed at the end of tap k), and for k = 0 the last tap-0 message stamped before the container first moves. Grains
"before": the last particle frame stamped before the container first moves; "after": the last frame. Heights are
above the container base (the frame's z minus the container's latest offset; both frames are taken at rest). Only
two frames are kept (memory O(N)).
"""
from __future__ import annotations

import datetime as dt
import math
import platform
import threading
from typing import Any, Dict, List, Optional

import numpy as np

NAMESPACE = "/vtap"


def _stamp(msg) -> float:
    return float(msg.header.stamp.sec) + float(msg.header.stamp.nanosec) * 1e-9


class CaptureState:
    """The capture's bookkeeping, fed with messages (no ROS: tests call it directly). Callbacks of different topics
    may arrive out of order, so "before the container first moves" is decided on the messages' sim-time stamps:
    t_move = the earliest stamp of a pose off its rest level or of a reading with tap_index >= 1.

    When the tapper's PlateTrajectory commands are seen too, a reading is exact: the simulation stamps the
    PackingMetrics of a commanded reading with the commanded time (vtap_sim README, rule 4), so tap k's reading is
    the message with tap_index k stamped at the commanded reading_t_s; the rules above are the fallback."""

    def __init__(self) -> None:
        self._lock = threading.Lock()
        self._readings: Dict[int, dict] = {}
        self._tap0: List[dict] = []   # every tap-0 message (pour, end of pour, the t0 reading, during tap 1 ...)
        self._t_move = math.inf
        self._container_z = 0.0
        self._before: Optional[dict] = None
        self._before_stamp = -math.inf
        self._after: Optional[dict] = None
        self._after_stamp = -math.inf
        self._commanded: Dict[int, float] = {}   # tap index -> commanded reading time [s] (latest program)
        self._exact: Dict[int, dict] = {}

    def on_pose(self, msg) -> None:
        with self._lock:
            self._container_z = float(msg.pose.position.z)
            if abs(self._container_z) > 1e-9:
                self._t_move = min(self._t_move, _stamp(msg))

    def on_plate_trajectory(self, msg) -> None:
        with self._lock:
            if int(msg.chunk_index) == 0:  # a new program: its readings replace an earlier one's
                self._commanded.clear()
                self._exact.clear()
            for k, t in zip(msg.reading_tap_index, msg.reading_t_s, strict=True):
                self._commanded[int(k)] = float(t)

    def on_metrics(self, msg) -> None:
        k, t = int(msg.tap_index), _stamp(msg)
        reading = {"tap_index": k, "sim_time_s": t, "apparent_density_kgpm3": float(msg.apparent_density_kgpm3),
                   "bulk_packing_fraction": float(msg.bulk_packing_fraction), "bed_height_m": float(msg.bed_height_m),
                   "apparent_packing_fraction": float(msg.apparent_packing_fraction),
                   "total_mass_kg": float(msg.total_mass_kg),
                   "layer_edges_m": [float(v) for v in msg.layer_edges_m],
                   "layer_packing_fraction": [float(v) for v in msg.layer_packing_fraction]}
        with self._lock:
            commanded = self._commanded.get(k)
            if commanded is not None and abs(t - commanded) < 1e-9:  # stamps are integer nanoseconds
                self._exact[k] = reading
            if k >= 1:
                self._t_move = min(self._t_move, t)
                self._readings.setdefault(k, reading)
            else:
                self._tap0.append(reading)
                self._tap0 = [r for r in self._tap0 if r["sim_time_s"] <= self._t_move][-8:]

    def readings(self) -> List[dict]:
        """The reading of every tap in order (tap 0: the last tap-0 message stamped before the container moved)."""
        with self._lock:
            tap0 = [r for r in self._tap0 if r["sim_time_s"] <= self._t_move]
            first = {0: max(tap0, key=lambda r: r["sim_time_s"])} if tap0 else {}
            chosen = {**first, **self._readings, **self._exact}
            return [chosen[k] for k in sorted(chosen)]

    def on_cloud(self, msg) -> None:
        from vtap_report.pointcloud import decode_point_cloud

        g = decode_point_cloud(msg)
        t = _stamp(msg)
        with self._lock:
            grains = {"sim_time_s": t, "z_m": (g["z"].astype(np.float64) - self._container_z).tolist(),
                      "radius_m": g["radius"].astype(np.float64).tolist(),
                      "species": g.get("species", np.zeros(g["z"].size, dtype=np.uint32)).astype(int).tolist()}
            if self._before_stamp <= t < self._t_move:
                self._before, self._before_stamp = grains, t
            if t >= self._after_stamp:
                self._after, self._after_stamp = grains, t

    def to_dict(self) -> Dict[str, Any]:
        keep = ("tap_index", "sim_time_s", "bulk_packing_fraction", "layer_edges_m", "layer_packing_fraction")
        profiles = [{k: r[k] for k in keep} for r in self.readings() if r["layer_packing_fraction"]]
        with self._lock:
            out: Dict[str, Any] = {"profiles": profiles, "grains": {"before": self._before, "after": self._after}}
        out["provenance"] = provenance()
        return out


class RunCapture(CaptureState):
    """CaptureState subscribed to the simulation's topics on `node` (spun by the caller's executor)."""

    def __init__(self, node, namespace: str = NAMESPACE) -> None:
        from geometry_msgs.msg import PoseStamped
        from rclpy.qos import QoSProfile, ReliabilityPolicy
        from sensor_msgs.msg import PointCloud2
        from vtap_interfaces.msg import PackingMetrics, PlateTrajectory

        super().__init__()
        ns = namespace.rstrip("/")
        reliable = QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE)
        best_effort = QoSProfile(depth=2, reliability=ReliabilityPolicy.BEST_EFFORT)  # a lost frame does no harm
        self._subs = [node.create_subscription(PackingMetrics, f"{ns}/packing_metrics", self.on_metrics, reliable),
                      node.create_subscription(PointCloud2, f"{ns}/particles", self.on_cloud, best_effort),
                      node.create_subscription(PoseStamped, f"{ns}/container_pose", self.on_pose, reliable),
                      node.create_subscription(PlateTrajectory, f"{ns}/plate_trajectory", self.on_plate_trajectory,
                                               reliable)]


def provenance() -> Dict[str, Any]:
    try:
        import vtap_engine

        engine = vtap_engine.build_id()
    except Exception as exc:  # the report still says why
        engine = f"unknown ({exc})"
    return {"engine_version": engine, "host": platform.node(),
            "date_utc": dt.datetime.now(dt.timezone.utc).strftime("%Y-%m-%d %H:%M:%S UTC")}
