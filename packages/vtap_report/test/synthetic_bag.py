"""A small synthetic tap experiment, written by independent writers (not our recorder):

    write_bag(dir)     a rosbag2 bag (metadata.yaml + MCAP) by `rosbags`
    write_mcap(file)   one .mcap by the `mcap` writer in the ros2 profile, small zstd chunks, with the scenario as
                       the metadata record 'vtap_scenario' and the attachment 'scenario.yaml' (as the recorder does)

Topics: /clock, /vtap/particles (PointCloud2 as vtap_sim publishes it), /vtap/packing_metrics (PackingMetrics
registered from the interface package's .msg text) and /vtap/container_pose. The tap curve follows the
inverse-logarithmic law with known parameters (LAW), so a report can be checked against them; species 1 sinks a
little every tap (segregation to see).
"""
from __future__ import annotations

import math
import pathlib

from typing import Any, Dict, Optional

import numpy as np
import yaml

REPO = pathlib.Path(__file__).resolve().parents[3]
MSG_DIR = REPO / "msgs_config" / "vtap_interfaces" / "msg"

N_GRAINS = 60
TAPS = 12
TAP_PERIOD_S = 0.1
T0_S = 0.5               # the pour ends and tap 1 starts here [s, sim time]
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


SCENARIO_YAML = f"""name: synthetic
seed: 11
container:
  diameter_m: {DIAMETER_M}
  height_m: 0.03
tap:
  profile: custom
  amplitude_m: 0.001
  frequency_hz: 10.0
  schedule: [4, {TAPS}]
"""

TOPICS = {"/clock": "rosgraph_msgs/msg/Clock", "/vtap/particles": "sensor_msgs/msg/PointCloud2",
          "/vtap/packing_metrics": "vtap_interfaces/msg/PackingMetrics",
          "/vtap/container_pose": "geometry_msgs/msg/PoseStamped"}


def write_bag(path: pathlib.Path, two_species: bool = True) -> pathlib.Path:
    from rosbags.rosbag2 import StoragePlugin, Writer

    ts = _typestore()
    with Writer(path, version=9, storage_plugin=StoragePlugin.MCAP) as w:
        conns = {topic: w.add_connection(topic, ty, typestore=ts) for topic, ty in TOPICS.items()}
        for topic, msg, t in events(ts, two_species):
            w.write(conns[topic], int(t * 1e9) + 1000, ts.serialize_cdr(msg, TOPICS[topic]))
    return path


def write_mcap(path: pathlib.Path, chunk_size: int = 4096, with_scenario: bool = True,
               tap_report: Optional[Dict[str, Any]] = None, t_range_s=(-math.inf, math.inf)) -> pathlib.Path:
    """tap_report: stored as the recorder stores the final TapReport (metadata record 'vtap_tap_report', every
    field as text, lists as YAML flow sequences, plus the whole as 'yaml')."""
    from mcap.writer import Writer

    ts = _typestore()
    with open(path, "wb") as f:
        w = Writer(f, chunk_size=chunk_size)
        w.start(profile="ros2", library="vtap_report test")
        channels = {}
        for topic, ty in TOPICS.items():
            schema = w.register_schema(ty, "ros2msg", ts.generate_msgdef(ty, ros_version=2)[0].encode())
            channels[topic] = w.register_channel(topic, "cdr", schema)
        if with_scenario:
            w.add_metadata("vtap_scenario", {"name": "synthetic", "seed": "11", "yaml": SCENARIO_YAML})
            w.add_attachment(0, 0, "scenario.yaml", "application/yaml", SCENARIO_YAML.encode())
        if tap_report is not None:
            record = {k: yaml.safe_dump(v, default_flow_style=True).strip() if isinstance(v, list) else str(v)
                      for k, v in tap_report.items()}
            w.add_metadata("vtap_tap_report", {**record, "yaml": yaml.safe_dump(tap_report, sort_keys=False)})
        for seq, (topic, msg, t) in enumerate(events(ts, True)):
            if not t_range_s[0] <= t < t_range_s[1]:
                continue
            ns = int(t * 1e9) + 1000
            w.add_message(channels[topic], ns, bytes(ts.serialize_cdr(msg, TOPICS[topic])), ns, seq)
        w.finish()
    return path


def grains():
    """Initial centres [m] and radii [m] (float32, as the cloud carries them) of the synthetic grains."""
    rng = np.random.default_rng(7)
    xyz0 = np.column_stack([rng.uniform(-0.004, 0.004, N_GRAINS), rng.uniform(-0.004, 0.004, N_GRAINS),
                            np.linspace(0.001, 0.012, N_GRAINS)])
    return xyz0, rng.uniform(0.0008, 0.0012, N_GRAINS).astype(np.float32)


def events(ts, two_species: bool = True):
    """(topic, message, sim time [s]) in time order."""
    T = ts.types
    Time, Header = T["builtin_interfaces/msg/Time"], T["std_msgs/msg/Header"]
    xyz0, radius = grains()
    species = (np.arange(N_GRAINS) % 2 if two_species else np.zeros(N_GRAINS)).astype(np.uint32)
    point_dtype = np.dtype([("x", "<f4"), ("y", "<f4"), ("z", "<f4"), ("radius", "<f4"), ("vx", "<f4"),
                            ("vy", "<f4"), ("vz", "<f4"), ("species", "<u4")])
    fields = [T["sensor_msgs/msg/PointField"](name=n, offset=4 * i, datatype=6 if n == "species" else 7, count=1)
              for i, n in enumerate(point_dtype.names)]

    def stamp(t: float):
        sec = int(math.floor(t))
        return Time(sec=sec, nanosec=int(round((t - sec) * 1e9)))

    def metrics_msg(tap: int, rho: float, t: float):
        h = MASS_KG / (rho * math.pi * DIAMETER_M ** 2 / 4)
        phi_layers = np.full(5, rho / 2500.0) * np.array([1.02, 1.01, 1.0, 0.99, 0.9])
        return T["vtap_interfaces/msg/PackingMetrics"](
            header=Header(stamp=stamp(t), frame_id="container"), tap_index=tap, particle_count=N_GRAINS,
            total_mass_kg=MASS_KG, bulk_packing_fraction=rho / 2500.0 * 1.01, bed_height_m=h,
            apparent_density_kgpm3=rho, apparent_packing_fraction=rho / 2500.0,
            layer_edges_m=np.linspace(0.0, h, 6), layer_packing_fraction=phi_layers,
            kinetic_energy_j=1e-6 * (tap % 3), max_speed_mps=0.05 + 0.01 * tap, mean_coordination_number=5.5)

    # Periodic metrics of the pour (tap_index 0, a loose falling bed): not the untapped reading.
    for t in (0.1, 0.3):
        yield ("/clock", T["rosgraph_msgs/msg/Clock"](clock=stamp(t)), t)
        yield ("/vtap/packing_metrics", metrics_msg(0, 900.0, t), t)
    for tap in range(TAPS + 1):
        t_read = T0_S + tap * TAP_PERIOD_S
        yield ("/clock", T["rosgraph_msgs/msg/Clock"](clock=stamp(t_read)), t_read)
        yield ("/vtap/packing_metrics", metrics_msg(tap, density(tap), t_read), t_read)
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
            yield ("/clock", T["rosgraph_msgs/msg/Clock"](clock=stamp(t)), t)
            yield ("/vtap/container_pose", pose, t)
            yield ("/vtap/particles", cloud, t)
            if k == 1:  # a periodic message mid-tap: it still carries the taps completed, the bed is in the air
                yield ("/vtap/packing_metrics", metrics_msg(tap, density(tap) - 30.0, t), t)
