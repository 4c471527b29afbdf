"""The node's message mapping: engine measurements and state -> ROS messages, PlateTrajectory -> PlateChunk.

No physics here: every number comes from vtap_sim.experiment (which asks the engine); this only fills fields.
"""
from __future__ import annotations

import math
from typing import Any, Dict, Iterable

import numpy as np
from builtin_interfaces.msg import Time
from diagnostic_msgs.msg import DiagnosticStatus, KeyValue
from geometry_msgs.msg import PoseStamped
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import PointCloud2, PointField
from vtap_interfaces.msg import PackingMetrics, PlateTrajectory

from vtap_sim.experiment import BedState
from vtap_sim.plate_commands import PlateChunk

CONTAINER_FRAME = "container"
WORLD_FRAME = "world"

# PointCloud2 layout: x, y, z, radius, vx, vy, vz as float32, species as uint32; 32 bytes per grain.
POINT_DTYPE = np.dtype([("x", "<f4"), ("y", "<f4"), ("z", "<f4"), ("radius", "<f4"), ("vx", "<f4"), ("vy", "<f4"),
                        ("vz", "<f4"), ("species", "<u4")])
POINT_FIELDS = [PointField(name=name, offset=POINT_DTYPE.fields[name][1],
                           datatype=PointField.UINT32 if name == "species" else PointField.FLOAT32, count=1)
                for name in POINT_DTYPE.names]


def time_msg(t_s: float) -> Time:
    """Sim time [s] as builtin_interfaces/Time, rounded to the nanosecond (the tapper matches readings this way)."""
    ns = int(round(t_s * 1e9))
    return Time(sec=ns // 1_000_000_000, nanosec=ns % 1_000_000_000)


def time_s(stamp: Time) -> float:
    return stamp.sec + stamp.nanosec * 1e-9


def clock_msg(t_s: float) -> Clock:
    return Clock(clock=time_msg(t_s))


def packing_metrics(state: BedState, stamp_s: float) -> PackingMetrics:
    msg = PackingMetrics()
    msg.header.stamp = time_msg(stamp_s)
    msg.header.frame_id = CONTAINER_FRAME
    msg.tap_index = int(state.tap_index)
    msg.particle_count = int(state.particle_count)
    msg.total_mass_kg = state.total_mass_kg
    msg.bulk_packing_fraction = state.bulk_packing_fraction
    msg.bed_height_m = state.bed_height_m
    msg.apparent_density_kgpm3 = state.apparent_density_kgpm3
    msg.apparent_packing_fraction = state.apparent_packing_fraction
    msg.layer_edges_m = np.asarray(state.layer_edges_m, dtype=np.float64).tolist()
    msg.layer_packing_fraction = np.asarray(state.layer_packing_fraction, dtype=np.float64).tolist()
    msg.kinetic_energy_j = state.kinetic_energy_j
    msg.max_speed_mps = state.max_speed_mps
    msg.mean_coordination_number = state.mean_coordination_number
    return msg


def point_cloud(positions_m: np.ndarray, radii_m: np.ndarray, velocities_mps: np.ndarray, species: np.ndarray,
                stamp_s: float) -> PointCloud2:
    """The grains as one unorganised PointCloud2 (world frame), filled from numpy without a Python loop."""
    n = int(radii_m.shape[0])
    points = np.empty(n, dtype=POINT_DTYPE)
    xyz = np.asarray(positions_m, dtype=np.float32).reshape(n, 3)
    vel = np.asarray(velocities_mps, dtype=np.float32).reshape(n, 3)
    points["x"], points["y"], points["z"] = xyz[:, 0], xyz[:, 1], xyz[:, 2]
    points["radius"] = radii_m
    points["vx"], points["vy"], points["vz"] = vel[:, 0], vel[:, 1], vel[:, 2]
    points["species"] = species
    msg = PointCloud2()
    msg.header.stamp = time_msg(stamp_s)
    msg.header.frame_id = WORLD_FRAME
    msg.height, msg.width = 1, n
    msg.fields = POINT_FIELDS
    msg.is_bigendian = False
    msg.point_step = POINT_DTYPE.itemsize
    msg.row_step = POINT_DTYPE.itemsize * n
    msg.is_dense = True
    msg.data = points.tobytes()
    return msg


def container_pose(z_m: float, stamp_s: float) -> PoseStamped:
    msg = PoseStamped()
    msg.header.stamp = time_msg(stamp_s)
    msg.header.frame_id = WORLD_FRAME
    msg.pose.position.z = float(z_m)
    msg.pose.orientation.w = 1.0
    return msg


def plate_chunk(msg: PlateTrajectory) -> PlateChunk:
    return PlateChunk(program_id=msg.program_id, chunk_index=int(msg.chunk_index),
                      t_s=np.asarray(msg.t_s, dtype=np.float64), z_m=np.asarray(msg.z_m, dtype=np.float64),
                      vz_mps=np.asarray(msg.vz_mps, dtype=np.float64), horizon_s=float(msg.horizon_s),
                      reading_tap_index=tuple(int(i) for i in msg.reading_tap_index),
                      reading_t_s=tuple(float(t) for t in msg.reading_t_s), final=bool(msg.final))


def plate_trajectory(chunk: PlateChunk) -> PlateTrajectory:
    """The PlateTrajectory message of a chunk (the inverse of plate_chunk; stamp and frame as the tapper sends)."""
    msg = PlateTrajectory()
    msg.header.frame_id = CONTAINER_FRAME
    msg.program_id = chunk.program_id
    msg.chunk_index = int(chunk.chunk_index)
    msg.final = bool(chunk.final)
    msg.t_s = float_list(chunk.t_s)
    msg.z_m = float_list(chunk.z_m)
    msg.vz_mps = float_list(chunk.vz_mps)
    msg.horizon_s = float(chunk.horizon_s)
    msg.reading_tap_index = [int(i) for i in chunk.reading_tap_index]
    msg.reading_t_s = float_list(chunk.reading_t_s)
    return msg


def diagnostic_status(name: str, level: bytes, message: str, values: Dict[str, Any]) -> DiagnosticStatus:
    status = DiagnosticStatus(name=name, hardware_id="vtap_engine", level=level, message=message)
    status.values = [KeyValue(key=k, value=_fmt(v)) for k, v in values.items()]
    return status


def _fmt(v: Any) -> str:
    if isinstance(v, float):
        return f"{v:.6g}" if math.isfinite(v) else str(v)
    return str(v)


def float_list(values: Iterable[float]) -> list:
    return [float(v) for v in values]
