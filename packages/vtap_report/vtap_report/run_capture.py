"""What `vtap run` records for its report besides the action results: the layer profile of every tap reading,
the grains before and after tapping (for segregation by species), and the provenance.

    capture = RunCapture(client.node)     # subscribes to vtap/packing_metrics, vtap/particles, vtap/container_pose
    ...                                   # pour, taps
    report.update(capture.to_dict())      # {"profiles": [...], "grains": {"before", "after"}, "provenance": {...}}

Readings: the first PackingMetrics of each tap index k >= 1 (the one the simulation publishes when it measures the
bed at the end of tap k), and for k = 0 the last tap-0 message before the container first moves. Grains "before":
the last particle frame before the container first moves; "after": the last frame received. Heights are above the
container base (the frame's z minus the container's offset). Only the latest frames are kept (memory O(N)).
"""
from __future__ import annotations

import datetime as dt
import platform
import threading
from typing import Any, Dict, Optional

import numpy as np

NAMESPACE = "/vtap"


class RunCapture:
    def __init__(self, node, namespace: str = NAMESPACE) -> None:
        from geometry_msgs.msg import PoseStamped
        from rclpy.qos import QoSProfile, ReliabilityPolicy
        from sensor_msgs.msg import PointCloud2
        from vtap_interfaces.msg import PackingMetrics

        self._lock = threading.Lock()
        self._profiles: Dict[int, dict] = {}
        self._tap0: Optional[dict] = None
        self._moved = False
        self._container_z = 0.0
        self._before: Optional[dict] = None
        self._after: Optional[dict] = None
        ns = namespace.rstrip("/")
        qos = QoSProfile(depth=50, reliability=ReliabilityPolicy.RELIABLE)
        best_effort = QoSProfile(depth=5, reliability=ReliabilityPolicy.BEST_EFFORT)
        self._subs = [node.create_subscription(PackingMetrics, f"{ns}/packing_metrics", self._on_metrics, qos),
                      node.create_subscription(PointCloud2, f"{ns}/particles", self._on_cloud, best_effort),
                      node.create_subscription(PoseStamped, f"{ns}/container_pose", self._on_pose, best_effort)]

    def _on_pose(self, msg) -> None:
        with self._lock:
            self._container_z = float(msg.pose.position.z)
            self._moved = self._moved or abs(self._container_z) > 1e-9

    def _on_metrics(self, msg) -> None:
        k = int(msg.tap_index)
        profile = {"tap_index": k, "layer_edges_m": [float(v) for v in msg.layer_edges_m],
                   "layer_packing_fraction": [float(v) for v in msg.layer_packing_fraction]}
        with self._lock:
            if k == 0 and not self._moved:
                self._tap0 = profile
            elif k >= 1:
                self._moved = True
                self._profiles.setdefault(k, profile)

    def _on_cloud(self, msg) -> None:
        from vtap_report.pointcloud import decode_point_cloud

        g = decode_point_cloud(msg)
        with self._lock:
            grains = {"z_m": (g["z"].astype(np.float64) - self._container_z).tolist(),
                      "radius_m": g["radius"].astype(np.float64).tolist(),
                      "species": g.get("species", np.zeros(g["z"].size, dtype=np.uint32)).astype(int).tolist()}
            if not self._moved:
                self._before = grains
            self._after = grains

    def to_dict(self) -> Dict[str, Any]:
        with self._lock:
            profiles = ([self._tap0] if self._tap0 else []) + [self._profiles[k] for k in sorted(self._profiles)]
            out: Dict[str, Any] = {"profiles": [p for p in profiles if p["layer_packing_fraction"]],
                                   "grains": {"before": self._before, "after": self._after}}
        out["provenance"] = provenance()
        return out


def provenance() -> Dict[str, Any]:
    try:
        import vtap_engine

        engine = str(vtap_engine.__version__)
    except Exception as exc:  # the report still says why
        engine = f"unknown ({exc})"
    return {"engine_version": engine, "host": platform.node(),
            "date_utc": dt.datetime.now(dt.timezone.utc).strftime("%Y-%m-%d %H:%M:%S UTC")}
