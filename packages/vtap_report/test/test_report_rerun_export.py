"""`vtap rerun`: a bag written by rosbags (not our recorder) becomes an .rrd that rerun's own reader opens, with
the expected entities, timelines, true radii and one tap-curve point per tap."""
import os
import pathlib
import subprocess
import sys

import numpy as np
import pytest
import synthetic_bag

from vtap_report.colouring import MobilityTracker, mobility_colours, species_colours, speed_colours
from vtap_report.rerun_export import RerunOptions, convert

VTAP = pathlib.Path(sys.prefix) / "bin" / "vtap"
ENTITIES = {"/world/particles", "/world/container", "/world/container/outline", "/plate/height_m",
            "/profile/layer_packing_fraction", "/profile/layer_curve",
            *(f"/metrics/{f}" for f in ("bulk_packing_fraction", "apparent_packing_fraction", "apparent_density_kgpm3",
                                        "bed_height_m", "kinetic_energy_j", "max_speed_mps",
                                        "mean_coordination_number")),
            *(f"/tap_curve/{f}" for f in ("apparent_density_kgpm3", "bulk_packing_fraction",
                                          "apparent_packing_fraction", "bed_height_m"))}


def read_rrd(path: pathlib.Path):
    """(chunks by entity, index column names) with rerun's own reader."""
    import rerun as rr

    reader = rr.chunk.RrdReader(path)
    assert len(reader.recordings()) == 1 and len(reader.blueprints()) == 1
    store = reader.stream().collect()
    timelines = {c.name for c in store.schema().index_columns()}
    chunks = {}
    for chunk in store.stream():
        chunks.setdefault(chunk.entity_path, []).append(chunk)
    return chunks, timelines


def column(chunks, entity: str, name: str, static: bool = False) -> list:
    out = []
    for c in chunks[entity]:
        if c.is_static == static:
            batch = c.to_record_batch()
            if name in batch.schema.names:
                out += batch.column(name).to_pylist()
    return out


def test_vtap_rerun_converts_a_rosbags_bag(rosbags_bag, tmp_path):
    out = tmp_path / "run.rrd"
    proc = subprocess.run([str(VTAP), "rerun", str(rosbags_bag), "-o", str(out), "--color", "mobility",
                           "--cylinder-diameter-m", "0.012", "--cylinder-height-m", "0.03"],
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert "49 particle frames, 12 taps, container 0.012 m" in proc.stdout
    chunks, timelines = read_rrd(out)
    assert {"sim_time", "tap"} <= timelines
    assert ENTITIES <= set(chunks)
    radii = column(chunks, "/world/particles", "Points3D:radii")
    _, true_radii = synthetic_bag.grains()
    assert len(radii) == 49
    np.testing.assert_allclose(radii[0], true_radii)
    taps = column(chunks, "/tap_curve/apparent_density_kgpm3", "tap")
    rho = [v[0] for v in column(chunks, "/tap_curve/apparent_density_kgpm3", "Scalars:scalars")]
    assert taps == list(range(synthetic_bag.TAPS + 1))
    np.testing.assert_allclose(rho, [synthetic_bag.density(n) for n in taps])
    sim_time = column(chunks, "/tap_curve/apparent_density_kgpm3", "sim_time")
    expected_s = [synthetic_bag.T0_S + n * synthetic_bag.TAP_PERIOD_S for n in taps]
    assert [t.total_seconds() for t in sim_time] == pytest.approx(expected_s)
    plate = [v[0] for v in column(chunks, "/plate/height_m", "Scalars:scalars")]
    assert max(plate) == pytest.approx(0.001, rel=0.1) and min(plate) == 0.0
    assert len(column(chunks, "/world/container/outline", "LineStrips3D:strips", static=True)) == 1


def test_the_scenario_in_the_mcap_metadata_gives_the_container(mcap_file, tmp_path):
    stats = convert(mcap_file, tmp_path / "m.rrd", RerunOptions(colour="speed"))
    assert stats.container is not None and stats.container.diameter_m == synthetic_bag.DIAMETER_M
    chunks, _ = read_rrd(tmp_path / "m.rrd")
    assert "/info/scenario" in chunks and "/world/container/outline" in chunks


def test_spawn_without_a_display_says_so(rosbags_bag, tmp_path):
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
    proc = subprocess.run([str(VTAP), "rerun", str(rosbags_bag), "-o", str(tmp_path / "x.rrd"), "--spawn"],
                          capture_output=True, text=True, timeout=120, env=env)
    assert proc.returncode == 1 and "no display" in proc.stderr, proc.stderr


def test_a_bag_without_grains_or_metrics_is_refused(tmp_path):
    from rosbags.rosbag2 import StoragePlugin, Writer
    from rosbags.typesys import Stores, get_typestore

    ts = get_typestore(Stores.ROS2_JAZZY)
    with Writer(tmp_path / "clock_only", version=9, storage_plugin=StoragePlugin.MCAP) as w:
        c = w.add_connection("/clock", "rosgraph_msgs/msg/Clock", typestore=ts)
        msg = ts.types["rosgraph_msgs/msg/Clock"](clock=ts.types["builtin_interfaces/msg/Time"](sec=1, nanosec=0))
        w.write(c, 1, ts.serialize_cdr(msg, "rosgraph_msgs/msg/Clock"))
    with pytest.raises(ValueError, match="no sensor_msgs/msg/PointCloud2 and no vtap_interfaces/msg/PackingMetrics"):
        convert(tmp_path / "clock_only", tmp_path / "c.rrd", RerunOptions())


def test_mobility_is_displacement_relative_to_the_container():
    tracker = MobilityTracker(mobility_fraction=0.1)
    xyz = np.zeros((3, 3))
    radius = np.full(3, 1e-3)
    assert not tracker.mobile(xyz, None, radius, container_z_m=0.0).any()          # first frame, no velocity
    moved = xyz + np.array([0.0, 0.0, 5e-4])                                        # all lifted with the plate ...
    moved[2, 0] += 2e-4                                                             # ... and grain 2 slides 0.2 r
    assert tracker.mobile(moved, None, radius, container_z_m=5e-4).tolist() == [False, False, True]
    colours = mobility_colours(np.array([False, True]))
    assert colours.shape == (2, 3) and colours[1].tolist() == [215, 215, 215]
    assert species_colours(np.array([0, 1, 10])).tolist()[0] == species_colours(np.array([10])).tolist()[0]
    assert speed_colours(np.array([0.0, 1.0, 5.0]), 1.0).shape == (3, 3)


def test_vtap_help_lists_rerun_and_report():
    proc = subprocess.run([str(VTAP), "--help"], capture_output=True, text=True, timeout=60)
    assert proc.returncode == 0 and "rerun" in proc.stdout and "report" in proc.stdout
    proc = subprocess.run([str(VTAP), "rerun", "x", "--color", "rainbow"], capture_output=True, text=True, timeout=60)
    assert proc.returncode == 2 and "invalid choice: 'rainbow'" in proc.stderr
