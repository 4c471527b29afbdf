"""The bag reading layer on bags from independent writers: rosbags (rosbag2 directory) and the mcap writer (one
file, chunked, with the scenario as metadata); a file cut short is read up to its last complete chunk."""

import numpy as np
import pytest
import synthetic_bag

from vtap_report.bag_reader import Bag, BagError
from vtap_report.pointcloud import decode_point_cloud
from vtap_report.scenario_info import container_geometry, find_scenario

EXPECTED_COUNTS = {"/clock": 64, "/vtap/particles": 49, "/vtap/packing_metrics": 27, "/vtap/container_pose": 49}


def test_a_rosbags_bag_directory_decodes_every_type_in_log_time_order(rosbags_bag):
    bag = Bag(rosbags_bag)
    assert bag.topics() == synthetic_bag.TOPICS
    msgs = list(bag.messages())
    counts = {t: sum(1 for m in msgs if m.topic == t) for t in EXPECTED_COUNTS}
    assert counts == EXPECTED_COUNTS
    times = [m.log_time_ns for m in msgs]
    assert times == sorted(times)
    metrics = [m.message for m in bag.messages(["/vtap/packing_metrics"])]
    assert sorted({m.tap_index for m in metrics}) == list(range(synthetic_bag.TAPS + 1))
    assert metrics[2].apparent_density_kgpm3 == pytest.approx(synthetic_bag.density(0))


def test_point_cloud_fields_come_back_by_name(rosbags_bag):
    cloud = next(Bag(rosbags_bag).messages(["/vtap/particles"])).message
    g = decode_point_cloud(cloud)
    _, radii = synthetic_bag.grains()
    assert set(g) == {"x", "y", "z", "radius", "vx", "vy", "vz", "species"}
    np.testing.assert_array_equal(g["radius"], radii)
    assert g["species"].dtype == np.uint32 and set(g["species"]) == {0, 1}


def test_a_single_mcap_file_with_the_scenario_as_metadata_and_attachment(mcap_file):
    bag = Bag(mcap_file)
    assert sum(1 for _ in bag.messages()) == sum(EXPECTED_COUNTS.values())
    assert "vtap_scenario" in bag.metadata() and "scenario.yaml" in bag.attachments()
    scenario = find_scenario(bag.metadata(), bag.attachments())
    assert scenario["name"] == "synthetic"
    geom = container_geometry(scenario)
    assert (geom.diameter_m, geom.height_m) == (synthetic_bag.DIAMETER_M, 0.03)
    assert container_geometry(scenario, diameter_m=0.02).diameter_m == 0.02   # the CLI wins


def test_a_split_bag_is_merged_in_log_time_order(tmp_path):
    split = tmp_path / "split"
    split.mkdir()
    synthetic_bag.write_mcap(split / "split_1.mcap", t_range_s=(0.9, 99.0), with_scenario=False)
    synthetic_bag.write_mcap(split / "split_0.mcap", t_range_s=(-1.0, 0.9))
    bag = Bag(split)
    assert [f.name for f in bag.files] == ["split_0.mcap", "split_1.mcap"]
    times = [m.log_time_ns for m in bag.messages()]
    assert len(times) == sum(EXPECTED_COUNTS.values()) and times == sorted(times)


def test_a_file_cut_short_is_read_up_to_its_last_complete_chunk(mcap_file, tmp_path):
    data = mcap_file.read_bytes()
    cut = tmp_path / "cut.mcap"
    cut.write_bytes(data[: int(len(data) * 0.6)])
    bag = Bag(cut)
    msgs = list(bag.messages())
    assert 0 < len(msgs) < sum(EXPECTED_COUNTS.values())
    assert bag.truncated == [cut]
    assert "/vtap/packing_metrics" in bag.topics()


def test_bad_paths_are_named(tmp_path):
    with pytest.raises(BagError, match="no such bag"):
        Bag(tmp_path / "missing")
    (tmp_path / "empty").mkdir()
    with pytest.raises(BagError, match=r"empty: no \.mcap file"):
        Bag(tmp_path / "empty")
    text = tmp_path / "notes.txt"
    text.write_text("x")
    with pytest.raises(BagError, match="not an .mcap file"):
        Bag(text)
    sqlite = tmp_path / "sqlite_bag"
    sqlite.mkdir()
    (sqlite / "metadata.yaml").write_text("rosbag2_bagfile_information:\n  storage_identifier: sqlite3\n")
    with pytest.raises(BagError, match="storage_identifier is 'sqlite3'"):
        Bag(sqlite)


def test_a_cloud_without_radius_names_the_field(rosbags_bag):
    cloud = next(Bag(rosbags_bag).messages(["/vtap/particles"])).message
    cloud.fields = [f for f in cloud.fields if f.name != "radius"]
    with pytest.raises(ValueError, match="no field radius"):
        decode_point_cloud(cloud)


def test_scenario_lookup_ignores_unrelated_text():
    assert find_scenario({"rosbag2": {"serialized_metadata": "version: 9"}}, {"notes.txt": b"hello"}) is None
    assert container_geometry(None) is None
    with pytest.raises(ValueError, match="container.diameter_m"):
        container_geometry({"container": {"diameter_m": -1.0}})
