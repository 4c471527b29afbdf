"""The schema texts, type hashes and QoS text the recorder writes, checked against independent implementations
(rosbags computes RIHS01 from a definition; mcap_ros2 and rosbags parse ros2msg), and the writer's files. No ROS
graph needed."""
import pytest
import yaml
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from rclpy.serialization import serialize_message

from vtap_recorder import bag_reader, bag_writer, definitions
from vtap_recorder import qos as qos_util

RECORDED_TYPES = ["rosgraph_msgs/msg/Clock", "diagnostic_msgs/msg/DiagnosticArray", "rcl_interfaces/msg/Log",
                  "geometry_msgs/msg/PoseStamped", "sensor_msgs/msg/PointCloud2", "action_msgs/msg/GoalStatusArray",
                  "vtap_interfaces/msg/PackingMetrics", "vtap_interfaces/msg/PlateTrajectory",
                  "vtap_interfaces/msg/TapReport", "vtap_interfaces/action/RunTaps_FeedbackMessage",
                  "vtap_interfaces/action/Pour_FeedbackMessage"]


@pytest.mark.parametrize("type_name", RECORDED_TYPES)
def test_definition_parses_and_hash_is_the_type_supports(type_name):
    from rosbags.typesys import Stores, get_types_from_msg, get_typestore

    d = definitions.full_definition(type_name)
    assert d.name == type_name and d.type_hash.startswith("RIHS01_") and len(d.type_hash) == 7 + 64
    typestore = get_typestore(Stores.EMPTY)
    typestore.register(get_types_from_msg(d.text, type_name))
    if "_" not in type_name.split("/")[-1]:  # derived types are registered under pkg/msg/ names by the reader
        assert typestore.hash_rihs01(type_name) == d.type_hash
    # what rclpy serialises decodes with mcap_ros2 from our text alone (its parser refuses names with '_', so the
    # action-derived types are decoded by rosbags in tests/test_recorder.py; rosbags 0.11.9 itself refuses some
    # default-constructed messages -- PackingMetrics with empty float64[] -- over the trailing bytes rclpy writes)
    if "_" not in type_name.split("/")[-1]:
        from mcap.records import Schema
        from mcap_ros2.decoder import DecoderFactory

        cls = definitions.message_class(type_name)
        decoder = DecoderFactory().decoder_for("cdr", Schema(id=1, name=type_name, encoding="ros2msg",
                                                             data=d.text.encode()))
        assert decoder(serialize_message(cls())) is not None


def test_definition_layout_matches_rosbag2():
    text = definitions.full_definition("sensor_msgs/msg/PointCloud2").text
    assert text.startswith(definitions._interface_file("sensor_msgs", "msg", "PointCloud2", ".msg").read_text())
    blocks = text.split("\n" + "=" * 80 + "\n")
    assert [b.splitlines()[0] for b in blocks[1:]] == ["MSG: std_msgs/msg/Header", "MSG: builtin_interfaces/msg/Time",
                                                       "MSG: sensor_msgs/msg/PointField"]
    with pytest.raises(definitions.DefinitionNotFound):
        definitions.full_definition("vtap_interfaces/msg/NoSuchType")


def test_offered_qos_text_round_trip():
    offered = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL)
    text = qos_util.profiles_to_yaml([qos_util.profile_to_dict(offered)])
    (entry,) = yaml.safe_load(text)
    assert entry["reliability"] == "reliable" and entry["durability"] == "transient_local" and entry["depth"] == 1
    assert set(entry) == {"history", "depth", "reliability", "durability", "deadline", "lifespan", "liveliness",
                          "liveliness_lease_duration", "avoid_ros_namespace_conventions"}
    back = qos_util.publisher_qos(qos_util.parse_offered(text))
    assert back.durability == DurabilityPolicy.TRANSIENT_LOCAL and back.reliability == ReliabilityPolicy.RELIABLE
    best_effort = QoSProfile(depth=1, reliability=ReliabilityPolicy.BEST_EFFORT)
    sub = qos_util.subscription_qos([offered, best_effort], depth=1000)
    assert sub.reliability == ReliabilityPolicy.BEST_EFFORT and sub.durability == DurabilityPolicy.VOLATILE


def test_writer_splits_by_size_and_every_file_is_complete(tmp_path):
    from rosgraph_msgs.msg import Clock

    d = definitions.full_definition("rosgraph_msgs/msg/Clock")
    w = bag_writer.BagWriter(tmp_path / "b", chunk_size_bytes=4096, max_file_size_bytes=20_000)
    w.add_topic("/clock", d.name, d.text, d.type_hash, "[]")
    w.add_metadata("vtap_scenario", {"name": "x"})
    for i in range(3000):
        msg = Clock()
        msg.clock.sec = i
        w.write("/clock", serialize_message(msg), 10**9 + i, 10**9 + i)
    summary = w.close()
    assert len(summary.files) >= 2 and summary.message_count == 3000
    info = bag_reader.info(tmp_path / "b")
    assert info.message_count == 3000 and "vtap_scenario" in info.metadata
    assert [m.log_time_ns for m in bag_reader.read_messages(tmp_path / "b")] == [10**9 + i for i in range(3000)]
    with pytest.raises(FileExistsError):
        bag_writer.BagWriter(tmp_path / "b")
    with pytest.raises(ValueError, match="compression"):
        bag_writer.BagWriter(tmp_path / "c", compression="brotli")
