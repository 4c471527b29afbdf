"""A small synthetic tap experiment written as a rosbag2 MCAP bag by `rosbags` (an independent writer, not our
recorder): /clock, /vtap/particles (PointCloud2 as vtap_sim publishes it), /vtap/packing_metrics (PackingMetrics
registered from the interface package's .msg text) and /vtap/container_pose.

The tap curve follows the inverse-logarithmic law with known parameters, so a report can be checked against them.
"""
from __future__ import annotations

import math
import pathlib

import numpy as np

REPO = pathlib.Path(__file__).resolve().parents[3]
MSG_DIR = REPO / "msgs_config" / "vtap_interfaces" / "msg"

N_GRAINS = 60
TAPS = 12
TAP_PERIOD_S = 0.1
FRAMES_PER_TAP = 4
LAW = dict(rho_f=1600.0, delta_rho=200.0, b=1.5, tau=2.0)   # kg/m^3, kg/m^3, 1, taps
MASS_KG = 0.002
DIAMETER_M = 0.012


def density(n: float) -> float:
    return LAW["rho_f"] - LAW["delta_rho"] / (1.0 + LAW["b"] * math.log(1.0 + n / LAW["tau"]))


def _typestore():
    from rosbags.typesys import Stores, get_typestore, get_types_from_msg

    ts = get_typestore(Stores.ROS2_JAZZY)
    ts.register(get_types_from_msg((MSG_DIR / "PackingMetrics.msg").read_text(), "vtap_interfaces/msg/PackingMetrics"))
    return ts


def write_bag(path: pathlib.Path, two_species: bool = True) -> pathlib.Path:
    from rosbags.rosbag2 import StoragePlugin, Writer

    ts = _typestore()
    T = ts.types
    Time, Header = T["builtin_interfaces/msg/Time"], T["std_msgs/msg/Header"]
    rng = np.random.default_rng(7)
    xyz0 = np.column_stack([rng.uniform(-0.004, 0.004, N_GRAINS), rng.uniform(-0.004, 0.004, N_GRAINS),
                            np.linspace(0.001, 0.012, N_GRAINS)])
    radius = rng.uniform(0.0008, 0.0012, N_GRAINS).astype(np.float32)
    species = (np.arange(N_GRAINS) % 2 if two_species else np.zeros(N_GRAINS)).astype(np.uint32)
    point_dtype = np.dtype([("x", "<f4"), ("y", "<f4"), ("z", "<f4"), ("radius", "<f4"), ("vx", "<f4"),
                            ("vy", "<f4"), ("vz", "<f4"), ("species", "<u4")])
    fields = [T["sensor_msgs/msg/PointField"](name=n, offset=4 * i, datatype=6 if n == "species" else 7, count=1)
              for i, n in enumerate(point_dtype.names)]

    def stamp(t: float):
        sec = int(math.floor(t))
        return Time(sec=sec, nanosec=int(round((t - sec) * 1e9)))

    with Writer(path, version=9, storage_plugin=StoragePlugin.MCAP) as w:
        c_clock = w.add_connection("/clock", "rosgraph_msgs/msg/Clock", typestore=ts)
        c_cloud = w.add_connection("/vtap/particles", "sensor_msgs/msg/PointCloud2", typestore=ts)
        c_metrics = w.add_connection("/vtap/packing_metrics", "vtap_interfaces/msg/PackingMetrics", typestore=ts)
        c_pose = w.add_connection("/vtap/container_pose", "geometry_msgs/msg/PoseStamped", typestore=ts)

        def put(conn, msg, t: float) -> None:
            w.write(conn, int(t * 1e9) + 1000, ts.serialize_cdr(msg, conn.msgtype))

        for tap in range(TAPS + 1):
            t_read = tap * TAP_PERIOD_S
            rho = density(tap)
            h = MASS_KG / (rho * math.pi * DIAMETER_M ** 2 / 4)
            edges = np.linspace(0.0, h, 6)
            phi_layers = np.full(5, rho / 2500.0) * np.array([1.02, 1.01, 1.0, 0.99, 0.9])
            metrics = T["vtap_interfaces/msg/PackingMetrics"](
                header=Header(stamp=stamp(t_read), frame_id="container"), tap_index=tap, particle_count=N_GRAINS,
                total_mass_kg=MASS_KG, bulk_packing_fraction=rho / 2500.0 * 1.01, bed_height_m=h,
                apparent_density_kgpm3=rho, apparent_packing_fraction=rho / 2500.0,
                layer_edges_m=edges, layer_packing_fraction=phi_layers, kinetic_energy_j=1e-6 * (tap % 3),
                max_speed_mps=0.05 + 0.01 * tap, mean_coordination_number=5.5)
            put(c_clock, T["rosgraph_msgs/msg/Clock"](clock=stamp(t_read)), t_read)
            put(c_metrics, metrics, t_read)
            if tap == TAPS:
                break
            # Frame 0 at the reading (container at rest on the anvil), then frames during the next tap's lift.
            for k in range(-1 if tap == 0 else 0, FRAMES_PER_TAP):
                t = t_read + (k + 1) * TAP_PERIOD_S / (FRAMES_PER_TAP + 1) + (1e-4 if k < 0 else 0.0)
                z_c = 0.001 * math.sin(math.pi * (k + 1) / (FRAMES_PER_TAP + 1))
                pose = T["geometry_msgs/msg/PoseStamped"](
                    header=Header(stamp=stamp(t), frame_id="world"),
                    pose=T["geometry_msgs/msg/Pose"](position=T["geometry_msgs/msg/Point"](x=0.0, y=0.0, z=z_c),
                                                     orientation=T["geometry_msgs/msg/Quaternion"](x=0.0, y=0.0,
                                                                                                   z=0.0, w=1.0)))
                pts = np.zeros(N_GRAINS, dtype=point_dtype)
                settle = 1.0 - 0.02 * tap
                pts["x"], pts["y"] = xyz0[:, 0], xyz0[:, 1]
                pts["z"] = xyz0[:, 2] * settle + z_c - 0.0002 * species * tap
                pts["radius"], pts["species"] = radius, species
                pts["vz"] = np.where(np.arange(N_GRAINS) < 10, 0.05, 0.0)
                cloud = T["sensor_msgs/msg/PointCloud2"](
                    header=Header(stamp=stamp(t), frame_id="world"), height=1, width=N_GRAINS, fields=fields,
                    is_bigendian=False, point_step=point_dtype.itemsize, row_step=point_dtype.itemsize * N_GRAINS,
                    data=np.frombuffer(pts.tobytes(), dtype=np.uint8), is_dense=True)
                put(c_clock, T["rosgraph_msgs/msg/Clock"](clock=stamp(t)), t)
                put(c_pose, pose, t)
                put(c_cloud, cloud, t)
    return path
