"""A bag -> a rerun recording: the grains, the moving container, the packing time series and the layer profile.

    stats = export_bag(Bag(path), rec, RerunOptions(colour="mobility"))

Topics are found by TYPE (sensor_msgs/msg/PointCloud2, vtap_interfaces/msg/PackingMetrics,
geometry_msgs/msg/PoseStamped, rosgraph_msgs/msg/Clock), so a renamed namespace still converts. Entities:

    world/particles                       Points3D: centres [m], true radii [m], colours (species|speed|mobility)
    world/container                       Transform3D: the container's z offset (the plate) [m]
    world/container/outline               LineStrips3D (static): the cylinder, bottom and rim circles + 4 generators
    metrics/<field>                       Scalars: bulk_packing_fraction, apparent_packing_fraction,
                                          apparent_density_kgpm3, bed_height_m, kinetic_energy_j, max_speed_mps,
                                          mean_coordination_number (every PackingMetrics)
    plate/height_m                        Scalars: container offset (every PoseStamped)
    tap_curve/<field>                     Scalars: the reading after each tap (first PackingMetrics of a tap index
                                          k >= 1; for k = 0 the last one before the container first moves)
    profile/layer_packing_fraction        BarChart: solid fraction per layer, bottom to top (every reading)
    profile/layer_curve                   LineStrips2D: (packing fraction [1], layer mid-height [mm])
    info/scenario                         TextDocument (static): the scenario text, when the bag has it

Timelines: `sim_time` (duration, from each message's header stamp, i.e. the simulation's /clock) and `tap`
(sequence: taps completed, from the latest PackingMetrics.tap_index).
"""
from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import Dict, Optional

import numpy as np
import yaml

from vtap_report.bag_reader import Bag
from vtap_report.colouring import (DEFAULT_MOBILITY_FRACTION, MODES, MobilityTracker, mobility_colours,
                                   species_colours, speed_colours)
from vtap_report.pointcloud import decode_point_cloud
from vtap_report.scenario_info import ContainerGeometry, container_geometry, find_scenario

T_CLOUD = "sensor_msgs/msg/PointCloud2"
T_METRICS = "vtap_interfaces/msg/PackingMetrics"
T_POSE = "geometry_msgs/msg/PoseStamped"
T_CLOCK = "rosgraph_msgs/msg/Clock"
T_PLATE = "vtap_interfaces/msg/PlateTrajectory"

METRIC_FIELDS = {  # field -> legend label with unit
    "bulk_packing_fraction": "bulk packing fraction [1]",
    "apparent_packing_fraction": "apparent packing fraction [1]",
    "apparent_density_kgpm3": "apparent density [kg/m^3]",
    "bed_height_m": "bed height [m]",
    "kinetic_energy_j": "kinetic energy [J]",
    "max_speed_mps": "max grain speed [m/s]",
    "mean_coordination_number": "mean coordination number [1]",
}
TAP_CURVE_FIELDS = ("apparent_density_kgpm3", "bulk_packing_fraction", "apparent_packing_fraction", "bed_height_m")


@dataclass
class RerunOptions:
    colour: str = "species"
    cylinder_diameter_m: Optional[float] = None
    cylinder_height_m: Optional[float] = None
    speed_max_mps: Optional[float] = None
    mobility_fraction: float = DEFAULT_MOBILITY_FRACTION


@dataclass
class ExportStats:
    messages: Dict[str, int] = field(default_factory=dict)   # per type name
    particle_frames: int = 0
    taps: int = 0
    container: Optional[ContainerGeometry] = None
    wall_s: float = 0.0


def stamp_s(header) -> float:
    return float(header.stamp.sec) + float(header.stamp.nanosec) * 1e-9


def cylinder_outline(geom: ContainerGeometry, segments: int = 64) -> list:
    r = geom.diameter_m / 2
    a = np.linspace(0.0, 2 * np.pi, segments + 1)
    ring = np.stack([r * np.cos(a), r * np.sin(a), np.zeros_like(a)], axis=1)
    top = ring + np.array([0.0, 0.0, geom.height_m])
    gens = [np.array([[r * np.cos(t), r * np.sin(t), 0.0], [r * np.cos(t), r * np.sin(t), geom.height_m]])
            for t in (0.0, np.pi / 2, np.pi, 3 * np.pi / 2)]
    return [ring, top, *gens]


def _speed_max(bag: Bag, metrics_topics) -> float:
    best = 0.0
    for m in bag.messages(metrics_topics):
        best = max(best, float(m.message.max_speed_mps))
    return best if best > 0 else 0.5


def export_bag(bag: Bag, rec, options: RerunOptions) -> ExportStats:
    """Log the whole bag into the recording stream `rec` (see the module docstring)."""
    import rerun as rr

    if options.colour not in MODES:
        raise ValueError(f"--color {options.colour!r}: allowed {', '.join(MODES)}")
    started = time.monotonic()
    stats = ExportStats()
    topics = bag.topics()
    by_type: Dict[str, list] = {}
    for topic, type_name in topics.items():
        by_type.setdefault(type_name, []).append(topic)
    clouds, metrics = by_type.get(T_CLOUD, []), by_type.get(T_METRICS, [])
    poses = [t for t in by_type.get(T_POSE, []) if "container" in t] or by_type.get(T_POSE, [])
    clocks = by_type.get(T_CLOCK, [])
    if not clouds and not metrics:
        raise ValueError(f"{bag.path}: no {T_CLOUD} and no {T_METRICS} topic (topics: "
                         f"{', '.join(sorted(topics)) or 'none'})")

    scenario = find_scenario(bag.metadata(), bag.attachments())
    geom = container_geometry(scenario, options.cylinder_diameter_m, options.cylinder_height_m)
    stats.container = geom
    rec.log("world", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
    if geom is not None:
        rec.log("world/container/outline", rr.LineStrips3D(cylinder_outline(geom), radii=geom.diameter_m * 0.004,
                                                           colors=[160, 160, 170]), static=True)
    if scenario is not None:
        rec.log("info/scenario", rr.TextDocument(yaml.safe_dump(scenario, sort_keys=False),
                                                 media_type=rr.MediaType.MARKDOWN), static=True)
    for name, label in METRIC_FIELDS.items():
        rec.log(f"metrics/{name}", rr.SeriesLines(names=[label]), static=True)
    for name in TAP_CURVE_FIELDS:
        rec.log(f"tap_curve/{name}", rr.SeriesPoints(names=[METRIC_FIELDS[name]], marker_sizes=[3.0]), static=True)
    rec.log("plate/height_m", rr.SeriesLines(names=["container offset [m]"]), static=True)

    speed_max = options.speed_max_mps or (_speed_max(bag, metrics) if options.colour == "speed" else 0.5)
    tracker = MobilityTracker(mobility_fraction=options.mobility_fraction)
    tap = 0
    taps_seen = set()
    container_z, container_vz, last_pose_t = 0.0, 0.0, None
    pending_tap0 = None     # the untapped bed's reading: the last tap-0 metrics before the container first moves
    moved = False

    def log_reading(msg) -> None:
        rec.set_time("sim_time", duration=stamp_s(msg.header))
        rec.set_time("tap", sequence=int(msg.tap_index))
        taps_seen.add(int(msg.tap_index))
        for name in TAP_CURVE_FIELDS:
            rec.log(f"tap_curve/{name}", rr.Scalars([float(getattr(msg, name))]))
        _log_profile(rec, msg)

    def started_moving() -> None:
        nonlocal moved, pending_tap0
        if not moved and pending_tap0 is not None:
            log_reading(pending_tap0)
        moved, pending_tap0 = True, None

    for m in bag.messages(set(clouds) | set(metrics) | set(poses) | set(clocks)):
        stats.messages[m.type_name] = stats.messages.get(m.type_name, 0) + 1
        msg = m.message
        if m.type_name == T_CLOCK:
            continue  # sim time is taken from every message's own stamp; /clock adds nothing to draw
        t = stamp_s(msg.header)
        if m.type_name == T_METRICS:
            tap = int(msg.tap_index)
            if tap >= 1:
                started_moving()
            rec.set_time("sim_time", duration=t)
            rec.set_time("tap", sequence=tap)
            for name in METRIC_FIELDS:
                rec.log(f"metrics/{name}", rr.Scalars([float(getattr(msg, name))]))
            if tap == 0 and not moved:
                pending_tap0 = msg
            elif tap >= 1 and tap not in taps_seen:  # the reading that set this tap index (vtap_sim README rule 4)
                log_reading(msg)
        elif m.type_name == T_POSE:
            z = float(msg.pose.position.z)
            if abs(z) > 1e-9:
                started_moving()
            rec.set_time("sim_time", duration=t)
            rec.set_time("tap", sequence=tap)
            if last_pose_t is not None and t > last_pose_t:
                container_vz = (z - container_z) / (t - last_pose_t)
            container_z, last_pose_t = z, t
            rec.log("world/container", rr.Transform3D(translation=[0.0, 0.0, z]))
            rec.log("plate/height_m", rr.Scalars([z]))
        elif m.type_name == T_CLOUD:
            rec.set_time("sim_time", duration=t)
            rec.set_time("tap", sequence=tap)
            g = decode_point_cloud(msg)
            xyz = np.stack([g["x"], g["y"], g["z"]], axis=1)
            vel = np.stack([g["vx"], g["vy"], g["vz"]], axis=1) if all(k in g for k in ("vx", "vy", "vz")) else None
            if options.colour == "species":
                colours = species_colours(g.get("species", np.zeros(len(xyz), dtype=np.uint32)))
            elif options.colour == "speed":
                speed = np.linalg.norm(vel, axis=1) if vel is not None else np.zeros(len(xyz))
                colours = speed_colours(speed, speed_max)
            else:
                colours = mobility_colours(tracker.mobile(xyz, vel, g["radius"], container_z, container_vz))
            rec.log("world/particles", rr.Points3D(xyz, radii=g["radius"], colors=colours,
                                                   class_ids=g.get("species")))
            stats.particle_frames += 1
    started_moving()
    stats.taps = max(taps_seen) if taps_seen else 0
    stats.wall_s = time.monotonic() - started
    return stats


def _log_profile(rec, msg) -> None:
    import rerun as rr

    phi = np.asarray(msg.layer_packing_fraction, dtype=np.float64)
    edges = np.asarray(msg.layer_edges_m, dtype=np.float64)
    if phi.size == 0:
        return
    if edges.size != phi.size + 1:
        raise ValueError(f"PackingMetrics.layer_edges_m: {edges.size} values for {phi.size} layers "
                         "(expected one more)")
    rec.log("profile/layer_packing_fraction", rr.BarChart(phi))
    mid_mm = 0.5 * (edges[1:] + edges[:-1]) * 1e3
    rec.log("profile/layer_curve", rr.LineStrips2D([np.stack([phi, mid_mm], axis=1)]))


def default_blueprint():
    """The viewer layout: the grains in 3D beside the time series, the tap curve and the layer profile."""
    import rerun.blueprint as rrb

    def series(name: str, *paths: str):
        return rrb.TimeSeriesView(name=name, origin="/", contents=[f"{p}" for p in paths])

    return rrb.Blueprint(rrb.Horizontal(
        rrb.Spatial3DView(name="grains and container", origin="world"),
        rrb.Vertical(
            rrb.Tabs(series("packing fraction [1]", "metrics/bulk_packing_fraction",
                            "metrics/apparent_packing_fraction"),
                     series("apparent density [kg/m^3]", "metrics/apparent_density_kgpm3"),
                     series("kinetic energy [J]", "metrics/kinetic_energy_j"),
                     series("max speed [m/s]", "metrics/max_speed_mps"),
                     series("bed height and plate [m]", "metrics/bed_height_m", "plate/height_m"),
                     series("coordination number [1]", "metrics/mean_coordination_number")),
            rrb.Tabs(series("tap curve: apparent density [kg/m^3]", "tap_curve/apparent_density_kgpm3"),
                     series("tap curve: packing fraction [1]", "tap_curve/bulk_packing_fraction",
                            "tap_curve/apparent_packing_fraction")),
            rrb.Tabs(rrb.BarChartView(name="layer packing fraction (bottom to top)",
                                      origin="profile/layer_packing_fraction"),
                     rrb.Spatial2DView(name="layer profile: phi [1] vs height [mm]", origin="profile/layer_curve")),
        ), column_shares=[3, 2]))


class ViewerUnavailable(RuntimeError):
    """--spawn without a display, or the viewer could not start."""


def open_recording(out_rrd, recording_id: str, spawn: bool = False, serve_web: bool = False,
                   web_port: int = 9090, grpc_port: int = 9876):
    """A recording stream that writes `out_rrd` and, optionally, streams to a spawned native viewer (needs a
    display) or to an in-process gRPC server with the web viewer (http://localhost:web_port)."""
    import os

    import rerun as rr

    rec = rr.RecordingStream("vtap", recording_id=recording_id)
    sinks = [rr.FileSink(str(out_rrd))]
    if spawn:
        if not (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")):
            raise ViewerUnavailable("--spawn: no display (DISPLAY and WAYLAND_DISPLAY are unset); the .rrd is written "
                                    "anyway without --spawn, or use --serve-web and open it in a browser")
        try:
            rec.spawn(port=grpc_port, connect=False)
        except Exception as exc:
            raise ViewerUnavailable(f"--spawn: the rerun viewer did not start ({exc})") from exc
        sinks.append(rr.GrpcSink(f"rerun+http://127.0.0.1:{grpc_port}/proxy"))
    if serve_web:
        sinks.append(rr.GrpcServerSink(bind_ip="127.0.0.1", port=grpc_port))
    rec.set_sinks(*sinks, default_blueprint=default_blueprint())
    if serve_web:
        rr.serve_web_viewer(web_port=web_port, open_browser=False,
                            connect_to=f"rerun+http://127.0.0.1:{grpc_port}/proxy")
    return rec


def convert(bag_path, out_rrd, options: RerunOptions, spawn: bool = False, serve_web: bool = False) -> ExportStats:
    """Write `out_rrd` from the bag (and stream it to a viewer with spawn / serve_web)."""
    bag = Bag(bag_path)
    rec = open_recording(out_rrd, str(bag.path.resolve()), spawn=spawn, serve_web=serve_web)
    try:
        stats = export_bag(bag, rec, options)
    finally:
        rec.flush()
    if not serve_web:
        rec.disconnect()
    return stats
