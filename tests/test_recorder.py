"""The recorder, the bag tools and the player as real processes on real DDS, the bags read back by independent readers.

- a peer publishes a known number of messages on vtap's topics; the recorder (`vtap node recorder`) records them:
  published == recorded on every reliable topic; the bag is read with the `mcap` reader through its summary and
  index (messages decoded by mcap_ros2's decoder where it can, by rclpy otherwise) and with `rosbags` (types
  registered from the bag's own ros2msg definitions), every message decoded and compared with what was sent;
- the recorder is killed with SIGKILL mid-run: `vtap bag repair` recovers every chunk but the one being written;
- `vtap play` drives a subscriber that receives the same bytes, per topic in the same order;
- `vtap run` records the experiment: scenario, parameters, engine version, TapReport in the bag.
"""
from __future__ import annotations

import json
import os
import pathlib
import select
import signal
import subprocess
import sys
import threading
import time
from typing import Dict, List

import pytest
import yaml

REPO = pathlib.Path(__file__).resolve().parent.parent
VTAP = pathlib.Path(sys.prefix) / "bin" / "vtap"
PEER = REPO / "tests" / "ros_peers" / "known_count_publisher.py"
RELIABLE_TOPICS = ["/vtap/packing_metrics", "/vtap/particles", "/vtap/run_taps/_action/feedback", "/diagnostics",
                   "/vtap/tap_report"]
COUNT, RATE_HZ = 300, 150.0


def _read_line(proc: subprocess.Popen, prefix: str, timeout_s: float) -> str:
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        ready, _, _ = select.select([proc.stdout], [], [], 0.2)
        if ready:
            line = proc.stdout.readline()
            if line.startswith(prefix):
                return line
            if not line and proc.poll() is not None:
                break
    raise AssertionError(f"no '{prefix}' line within {timeout_s} s (exit {proc.poll()}): "
                         f"{proc.stderr.read() if proc.poll() is not None else ''}")


def _recorder(out: pathlib.Path, *params: str) -> subprocess.Popen:
    args = [str(VTAP), "node", "recorder", "--ros-args", "-p", f"output_dir:={out}"]
    for p in params:
        args += ["-p", p]
    log = open(out / f"recorder-{time.monotonic_ns()}.log", "w")  # noqa: SIM115 (the child holds it)
    proc = subprocess.Popen(args, cwd=REPO, stdout=log, stderr=subprocess.STDOUT, text=True)
    log.close()
    return proc


def _stop(proc: subprocess.Popen, sig=signal.SIGINT, timeout_s: float = 20.0) -> None:
    if proc.poll() is None:
        proc.send_signal(sig)
        try:
            proc.wait(timeout=timeout_s)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()


class RosClient:
    """A node of the test's own in a background executor (service calls, subscriptions, graph queries)."""

    def __init__(self) -> None:
        import rclpy
        from rclpy.executors import MultiThreadedExecutor

        self.context = rclpy.Context()
        rclpy.init(context=self.context)
        self.node = rclpy.create_node("vtap_recorder_test", context=self.context)
        self.executor = MultiThreadedExecutor(num_threads=2, context=self.context)
        self.executor.add_node(self.node)
        self.thread = threading.Thread(target=self.executor.spin, daemon=True)
        self.thread.start()

    def call(self, srv_type, name: str, request, timeout_s: float = 30.0):
        client = self.node.create_client(srv_type, name)
        assert client.wait_for_service(timeout_sec=timeout_s), f"{name} not available"
        future = client.call_async(request)
        deadline = time.monotonic() + timeout_s
        while not future.done() and time.monotonic() < deadline:
            time.sleep(0.02)
        self.node.destroy_client(client)
        assert future.done(), f"{name}: no answer"
        return future.result()

    def close(self) -> None:
        import rclpy

        self.executor.shutdown(timeout_sec=2.0)
        self.node.destroy_node()
        rclpy.try_shutdown(context=self.context)


def _publisher_type_hash(node, topic: str, timeout_s: float = 30.0) -> str:
    """The type hash a topic's publisher announces, once discovery has shown it to this node (the peer waited for
    the recorder, not for us: on a loaded machine our node may learn of it a little later)."""
    deadline = time.monotonic() + timeout_s
    while True:
        infos = node.get_publishers_info_by_topic(topic)
        if infos:
            return str(infos[0].topic_type_hash)
        assert time.monotonic() < deadline, f"no publisher of {topic} seen within {timeout_s} s"
        time.sleep(0.1)


@pytest.fixture(scope="module")
def ros():
    client = RosClient()
    yield client
    client.close()


@pytest.fixture(scope="module")
def recorded(tmp_path_factory, ros):
    """The peer's COUNT rounds recorded into the bag `counts`: (bag dir, published counts, the graph's type hashes)."""
    from std_srvs.srv import Trigger

    out = tmp_path_factory.mktemp("bags")
    recorder = _recorder(out, "bag_name:=counts", "flush_period_s:=0.2")
    peer = subprocess.Popen([sys.executable, str(PEER), str(COUNT), str(RATE_HZ)], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)
    try:
        started = time.monotonic()
        line = _read_line(peer, "published", timeout_s=200)  # the peer waits <= 120 s for the recorder
        wall_s = time.monotonic() - started
        published = {k: int(v) for k, v in (kv.split("=") for kv in line.split()[1:])}
        hashes = {t: _publisher_type_hash(ros.node, t) for t in RELIABLE_TOPICS}
        answer = ros.call(Trigger, "/vtap/recorder/stop", Trigger.Request())
        assert answer.success, answer.message
        assert recorder.poll() is None, "the recorder died"
    finally:
        _stop(peer, signal.SIGTERM)
        _stop(recorder)
        for stream in (peer.stdout, peer.stderr):
            stream.close()
    return out / "counts", published, hashes, wall_s


def _mcap_files(bag: pathlib.Path) -> List[pathlib.Path]:
    meta = yaml.safe_load((bag / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    return [bag / p for p in meta["relative_file_paths"]]


def test_published_equals_recorded_on_every_reliable_topic(recorded):
    from mcap.reader import make_reader

    bag, published, _, wall_s = recorded
    counts: Dict[str, int] = {}
    for file in _mcap_files(bag):
        with open(file, "rb") as stream:
            summary = make_reader(stream).get_summary()
        for cid, n in summary.statistics.channel_message_counts.items():
            topic = summary.channels[cid].topic
            counts[topic] = counts.get(topic, 0) + n
    for topic in RELIABLE_TOPICS:
        assert counts.get(topic) == published[topic], (topic, counts.get(topic), published[topic])
    print(f"\nrecorded == published on {len(RELIABLE_TOPICS)} reliable topics: "
          + ", ".join(f"{t} {published[t]}" for t in RELIABLE_TOPICS)
          + f"; /clock (best effort) {counts.get('/clock', 0)}/{COUNT}; {sum(counts.values())} messages in "
            f"{wall_s:.1f} s")


def test_mcap_reader_with_summary_and_index_decodes_every_message(recorded):
    from mcap.reader import make_reader
    from mcap_ros2.decoder import DecoderFactory
    from rclpy.serialization import deserialize_message

    from vtap_recorder.definitions import message_class

    bag, published, graph_hashes, _ = recorded
    decoders = DecoderFactory()
    seen: Dict[str, list] = {}
    for file in _mcap_files(bag):
        with open(file, "rb") as stream:
            reader = make_reader(stream)
            assert reader.get_header().profile == "ros2"
            summary = reader.get_summary()
            assert summary is not None and summary.chunk_indexes, "summary with a chunk index"
            assert all(ci.compression == "zstd" for ci in summary.chunk_indexes)
            assert all(ci.message_index_offsets for ci in summary.chunk_indexes), "message indexes present"
            for channel in summary.channels.values():
                schema = summary.schemas[channel.schema_id]
                assert channel.message_encoding == "cdr" and schema.encoding == "ros2msg"
                offered = yaml.safe_load(channel.metadata["offered_qos_profiles"])
                assert offered and offered[0]["reliability"] in ("reliable", "best_effort")
                assert channel.metadata["topic_type_hash"].startswith("RIHS01_")
                if channel.topic in graph_hashes:  # the hash the publisher's type support announced
                    assert channel.metadata["topic_type_hash"] == graph_hashes[channel.topic]
                if channel.topic == "/vtap/tap_report":
                    assert offered[0]["durability"] == "transient_local"
            for schema, channel, message in reader.iter_messages(log_time_order=True):
                assert message.log_time >= message.publish_time > 0  # receive time after send time
                name = schema.name.split("/")[-1]
                if "_" in name:
                    # mcap_ros2's parser (rosidl_adapter) refuses type names with '_' (every action-derived type);
                    # those go through rclpy's own deserialiser with the recorded type name
                    decoded = deserialize_message(message.data, message_class(schema.name))
                else:
                    decoded = decoders.decoder_for("cdr", schema)(message.data)
                seen.setdefault(channel.topic, []).append(decoded)
    assert [m.tap_index for m in seen["/vtap/packing_metrics"]] == list(range(COUNT))
    assert [m.feedback.tap_index for m in seen["/vtap/run_taps/_action/feedback"]] == list(range(0, COUNT, 2))
    assert [int(m.status[0].message) for m in seen["/diagnostics"]] == list(range(0, COUNT, 10))
    assert [len(m.data) for m in seen["/vtap/particles"]] == [32 * (i % 401) for i in range(COUNT)]
    assert seen["/vtap/tap_report"][0].hausner_ratio == 1.25


def test_rosbags_reads_the_bag_and_decodes_every_type(recorded):
    from rosbags.rosbag2 import Reader
    from rosbags.typesys import Stores, get_types_from_msg, get_typestore

    bag, published, _, _ = recorded
    typestore = get_typestore(Stores.ROS2_JAZZY)
    # our own interfaces are unknown to rosbags: register them from their .msg files
    own = {}
    for path in sorted((REPO / "msgs_config" / "vtap_interfaces" / "msg").glob("*.msg")):
        own.update(get_types_from_msg(path.read_text(), f"vtap_interfaces/msg/{path.stem}"))
    typestore.register(own)
    decoded: Dict[str, list] = {}
    with Reader(bag) as reader:
        assert reader.ros_distro == "jazzy" and reader.message_count == sum(
            c.msgcount for c in reader.connections)
        for conn in reader.connections:
            if conn.msgtype not in typestore.fielddefs:  # action-derived types: the bag's own definition
                typestore.register(get_types_from_msg(conn.msgdef.data, conn.msgtype))
            if "_" not in conn.msgtype.split("/")[-1]:
                # rosbags computes the RIHS01 hash from the definition: it must be the one we recorded
                assert typestore.hash_rihs01(conn.msgtype) == conn.digest, conn.topic
        for conn, _timestamp, raw in reader.messages():
            decoded.setdefault(conn.topic, []).append(typestore.deserialize_cdr(raw, conn.msgtype))
        counts = {c.topic: c.msgcount for c in reader.connections}
    for topic in RELIABLE_TOPICS:
        assert counts[topic] == published[topic] == len(decoded[topic])
    assert [m.tap_index for m in decoded["/vtap/packing_metrics"]] == list(range(COUNT))
    assert [m.feedback.tap_index for m in decoded["/vtap/run_taps/_action/feedback"]] == list(range(0, COUNT, 2))
    assert decoded["/vtap/tap_report"][0].method == "known_count"


def test_vtap_bag_info_summarises_the_bag(recorded):
    bag, published, _, _ = recorded
    out = subprocess.run([str(VTAP), "bag", "info", str(bag)], capture_output=True, text=True, timeout=60)
    assert out.returncode == 0, out.stderr
    assert "Storage id:        mcap" in out.stdout
    line = next(x for x in out.stdout.splitlines() if "/vtap/packing_metrics" in x)
    assert f"Count: {COUNT} " in line and "vtap_interfaces/msg/PackingMetrics" in line
    missing = subprocess.run([str(VTAP), "bag", "info", str(bag / "nope")], capture_output=True, text=True,
                             timeout=60)
    assert missing.returncode == 1 and "no such bag" in missing.stderr


def test_replay_drives_a_subscriber_with_the_same_messages_in_the_same_order(recorded, ros):
    from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy

    from vtap_recorder import bag_reader
    from vtap_recorder.definitions import message_class

    bag, _, _, _ = recorded
    expected: Dict[str, List[bytes]] = {}
    types = {}
    for m in bag_reader.read_messages(bag):
        expected.setdefault(m.topic, []).append(m.data)
        types[m.topic] = m.type
    got: Dict[str, List[bytes]] = {t: [] for t in RELIABLE_TOPICS}
    subs = []
    for topic in RELIABLE_TOPICS:
        qos = QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE)
        if topic == "/vtap/tap_report":
            qos = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                             durability=DurabilityPolicy.TRANSIENT_LOCAL)
        subs.append(ros.node.create_subscription(message_class(types[topic]), topic,
                                                 lambda data, t=topic: got[t].append(data), qos, raw=True))
    try:
        started = time.monotonic()
        play = subprocess.run([str(VTAP), "play", str(bag), "--rate", "3", "--wait-for-subscribers", "15",
                               "--topics", *RELIABLE_TOPICS], capture_output=True, text=True, timeout=120,
                              stdin=subprocess.DEVNULL)
        assert play.returncode == 0, play.stdout + play.stderr
        deadline = time.monotonic() + 10
        while time.monotonic() < deadline and any(len(got[t]) < len(expected[t]) for t in RELIABLE_TOPICS):
            time.sleep(0.1)
        played_s = time.monotonic() - started
    finally:
        for sub in subs:
            ros.node.destroy_subscription(sub)
    for topic in RELIABLE_TOPICS:
        assert got[topic] == expected[topic], (topic, len(got[topic]), len(expected[topic]))
    duration_s = bag_reader.info(bag).end_ns / 1e9 - bag_reader.info(bag).start_ns / 1e9
    assert played_s > duration_s / 3 * 0.8, "rate 3 plays about three times as fast as recorded, not faster"


def test_bad_play_arguments_are_refused_naming_the_option(recorded):
    bag = recorded[0]
    out = subprocess.run([str(VTAP), "play", str(bag), "--rate", "0"], capture_output=True, text=True, timeout=60)
    assert out.returncode == 2 and "--rate: 0 is outside the allowed range [0.01, 1000]" in out.stderr
    out = subprocess.run([str(VTAP), "play", str(bag), "--start-offset", "1e6", "--delay", "0"],
                         capture_output=True, text=True, timeout=60, stdin=subprocess.DEVNULL)
    assert out.returncode == 1 and "start_offset_s" in out.stderr and "past the end" in out.stderr


def test_recorder_services_refuse_bad_requests_and_split_on_request(tmp_path, ros):
    from std_srvs.srv import Trigger
    from vtap_interfaces.srv import StartRecording

    recorder = _recorder(tmp_path, "autostart:=false")
    peer = None
    try:
        bad = ros.call(StartRecording, "/vtap/recorder/start", StartRecording.Request(bag_name="../escape"))
        assert not bad.success and bad.message.startswith("bag_name:"), bad.message
        bad = ros.call(StartRecording, "/vtap/recorder/start",
                       StartRecording.Request(bag_name="b", metadata_keys=["a", "b"], metadata_values=["1"]))
        assert not bad.success and bad.message.startswith("metadata_keys/metadata_values"), bad.message
        bad = ros.call(StartRecording, "/vtap/recorder/start",
                       StartRecording.Request(bag_name="b", scenario_yaml="a: [unclosed"))
        assert not bad.success and bad.message.startswith("scenario_yaml:"), bad.message
        assert not ros.call(Trigger, "/vtap/recorder/split", Trigger.Request()).success  # nothing open
        good = ros.call(StartRecording, "/vtap/recorder/start",
                        StartRecording.Request(bag_name="split_me", scenario_yaml="name: x\nseed: 42\n",
                                               metadata_keys=["operator"], metadata_values=["test"]))
        assert good.success and good.bag_path == str(tmp_path / "split_me"), good.message
        again = ros.call(StartRecording, "/vtap/recorder/start", StartRecording.Request(
            bag_name="split_me", output_dir=str(tmp_path)))
        assert not again.success and "exists already" in again.message  # (and the open bag is kept)
        peer = subprocess.Popen([sys.executable, str(PEER), "60", "60"], stdout=subprocess.PIPE,
                                stderr=subprocess.PIPE, text=True)
        time.sleep(4.0)
        assert ros.call(Trigger, "/vtap/recorder/split", Trigger.Request()).success
        _read_line(peer, "published", timeout_s=60)
        stopped = ros.call(Trigger, "/vtap/recorder/stop", Trigger.Request())
        assert stopped.success and "2 file(s)" in stopped.message, stopped.message
        assert recorder.poll() is None
    finally:
        if peer is not None:
            _stop(peer, signal.SIGTERM)
            peer.stdout.close()
            peer.stderr.close()
        _stop(recorder)
    from vtap_recorder import bag_reader

    info = bag_reader.info(tmp_path / "split_me")
    assert [f.name for f in info.files] == ["split_me_0.mcap", "split_me_1.mcap"]
    metrics = next(t for t in info.topics if t.name == "/vtap/packing_metrics")
    assert metrics.message_count == 60
    assert info.metadata["vtap_scenario"]["seed"] == "42" and info.metadata["vtap_run"] == {"operator": "test"}
    assert info.custom_data["seed"] == "42"


def test_sigkill_mid_run_then_repair_recovers_every_chunk_but_the_last(tmp_path):
    from mcap.reader import make_reader
    from mcap.records import Chunk
    from mcap.stream_reader import StreamReader

    from vtap_recorder import bag_reader

    recorder = _recorder(tmp_path, "bag_name:=killed", "flush_period_s:=0.25", "chunk_size_bytes:=65536")
    peer = subprocess.Popen([sys.executable, str(PEER), "2000", "150"], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)
    try:
        deadline = time.monotonic() + 180  # the peer waits up to 120 s for the recorder to subscribe
        file = tmp_path / "killed" / "killed_0.mcap"
        # kill mid-run, once a few chunks are on disk: 64 kB chunks of these repetitive messages compress to a few
        # kB each, and the whole run (2000 rounds at 200 Hz, 10 s) makes ~0.3-0.5 MB depending on the zstd build
        while time.monotonic() < deadline and (not file.exists() or file.stat().st_size < 100_000):
            time.sleep(0.05)
        assert peer.poll() is None, "the peer finished before the kill: not mid-run"
        assert file.exists() and file.stat().st_size >= 100_000, (
            f"the recorder wrote too little (peer exit code {peer.poll()})")
        recorder.send_signal(signal.SIGKILL)
        killed_at_ns = time.time_ns()
        recorder.wait(timeout=10)
    finally:
        _stop(peer, signal.SIGTERM)
        peer.stdout.close()
        peer.stderr.close()
        _stop(recorder)
    # independently of repair: how many messages are in the complete chunks of the damaged file
    in_complete_chunks, complete_chunks = 0, 0
    with open(file, "rb") as stream:
        try:
            for record in StreamReader(stream, emit_chunks=True).records:
                if isinstance(record, Chunk):
                    from mcap.stream_reader import breakup_chunk

                    in_complete_chunks += sum(type(r).__name__ == "Message" for r in breakup_chunk(record))
                    complete_chunks += 1
        except Exception:  # noqa: BLE001 -- the end of the damaged file
            pass
    assert complete_chunks >= 3
    info = subprocess.run([str(VTAP), "bag", "info", str(tmp_path / "killed")], capture_output=True, text=True,
                          timeout=60)
    assert info.returncode == 1 and "vtap bag repair" in info.stderr, info.stderr
    repaired = subprocess.run([str(VTAP), "bag", "repair", str(tmp_path / "killed")], capture_output=True,
                              text=True, timeout=120)
    assert repaired.returncode == 0, repaired.stderr
    assert f"{in_complete_chunks} messages from {complete_chunks} complete chunks" in repaired.stdout
    assert (tmp_path / "killed" / "killed_0.mcap.bak").exists()
    with open(file, "rb") as stream:
        reader = make_reader(stream)
        stats = reader.get_summary().statistics
        messages = [(c.topic, m) for _, c, m in reader.iter_messages(log_time_order=True)]
    assert stats.message_count == len(messages) == in_complete_chunks
    # what is lost is the open chunk only: at most flush_period_s (+ scheduling slack) before the kill
    last = max(m.log_time for _, m in messages)
    assert (killed_at_ns - last) / 1e9 < 0.25 + 1.0, (killed_at_ns - last) / 1e9
    # and what is kept is in order (small chunks cost throughput, so completeness is the burst test's, below)
    taps = [_tap_index(m.data) for t, m in messages if t == "/vtap/packing_metrics"]
    assert taps == sorted(taps) and len(taps) > 50
    meta = bag_reader.read_metadata_yaml(tmp_path / "killed")
    assert meta["message_count"] == len(messages) and meta["relative_file_paths"] == ["killed_0.mcap"]
    from rosbags.rosbag2 import Reader

    with Reader(tmp_path / "killed") as reader:  # and the independent reader agrees
        assert sum(1 for _ in reader.messages()) == len(messages)


def test_a_long_burst_is_recorded_without_gaps(tmp_path, ros):
    """2000 rounds at 150 Hz (~540 messages/s for 13 s): every PackingMetrics is in the bag, in order. With a
    multi-threaded executor the recorder fell behind on a loaded machine and the publishers' keep-last (depth 100)
    histories moved on: 421-449 of 2000 were lost in fresh-clone runs, 894 under 8 busy loops."""
    from std_srvs.srv import Trigger

    from vtap_recorder import bag_reader

    recorder = _recorder(tmp_path, "bag_name:=burst")
    peer = subprocess.Popen([sys.executable, str(PEER), "2000", "150"], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)
    try:
        _read_line(peer, "published", timeout_s=200)
        answer = ros.call(Trigger, "/vtap/recorder/stop", Trigger.Request())  # drains until the topics are quiet
        assert answer.success, answer.message
    finally:
        _stop(peer, signal.SIGTERM)
        peer.stdout.close()
        peer.stderr.close()
        _stop(recorder)
    taps = [_tap_index(m.data) for m in bag_reader.read_messages(tmp_path / "burst", ["/vtap/packing_metrics"])]
    assert taps == list(range(2000)), f"{2000 - len(taps)} of 2000 missing"


def _tap_index(data: bytes) -> int:
    from rclpy.serialization import deserialize_message
    from vtap_interfaces.msg import PackingMetrics

    return deserialize_message(data, PackingMetrics).tap_index


def test_vtap_run_records_the_experiment_into_the_run_directory(tmp_path):
    from rosbags.rosbag2 import Reader
    from rosbags.typesys import Stores, get_types_from_msg, get_typestore

    from vtap_recorder import bag_reader

    out = tmp_path / "tiny-run"
    run = subprocess.run([str(VTAP), "run", "scenarios/tiny.yaml", "--out", str(out), "--quiet"], cwd=REPO,
                         capture_output=True, text=True, timeout=600)
    assert run.returncode == 0, run.stdout[-3000:] + run.stderr[-3000:]
    report = json.loads((out / "report.json").read_text())
    bag = out / "tiny-run"
    assert report["bag"] == str(bag.resolve())
    info = bag_reader.info(bag)
    topics = {t.name: t for t in info.topics}
    for topic in ("/clock", "/diagnostics", "/vtap/particles", "/vtap/packing_metrics", "/vtap/container_pose",
                  "/vtap/plate_trajectory", "/vtap/tap_report", "/vtap/run_taps/_action/feedback",
                  "/vtap/run_taps/_action/status", "/vtap/pour/_action/feedback"):
        assert topic in topics and topics[topic].message_count > 0, topic
    taps = report["taps"]["tap_index"]
    assert topics["/vtap/run_taps/_action/feedback"].message_count == len(taps)  # feedback after every tap
    assert info.metadata["vtap_scenario"]["name"] == "tiny" and info.metadata["vtap_scenario"]["seed"] == "3"
    assert info.metadata["vtap_provenance"]["engine_version"]
    assert info.metadata["vtap_parameters/vtap_sim"]["batch_steps"] == "200"
    assert "command_horizon_s" in info.metadata["vtap_parameters/vtap_tapper"]
    tap_report = info.metadata["vtap_tap_report"]
    assert float(tap_report["hausner_ratio"]) == pytest.approx(report["report"]["hausner_ratio"])
    assert bag_reader.attachment(bag, "scenario.yaml") == (REPO / "scenarios" / "tiny.yaml").read_bytes()
    assert yaml.safe_load(bag_reader.attachment(bag, "tap_report.yaml"))["total_taps"] == taps[-1]
    typestore = get_typestore(Stores.ROS2_JAZZY)
    n = 0
    with Reader(bag) as reader:
        for conn in reader.connections:
            if conn.msgtype not in typestore.fielddefs:
                typestore.register(get_types_from_msg(conn.msgdef.data, conn.msgtype))
        for conn, _t, raw in reader.messages():
            typestore.deserialize_cdr(raw, conn.msgtype)
            n += 1
    assert n == info.message_count
    assert os.path.isdir(out / "logs")

    # The recorder's own bag through the replay tools (the other readers above are independent; these are ours):
    # the tap curve read back from the bag is the run's, and the rerun recording holds the grains.
    from vtap_report.run_data import load_run

    from_bag = load_run(bag)
    assert list(from_bag.taps) == taps
    assert list(from_bag.density_kgpm3) == pytest.approx(report["taps"]["apparent_density_kgpm3"], rel=1e-12)
    assert from_bag.tap_report and not from_bag.tap_report_computed  # the recorded TapReport, not a recomputation
    rendered = subprocess.run([str(VTAP), "report", str(bag), "-o", str(tmp_path / "bag-report")], cwd=REPO,
                              capture_output=True, text=True, timeout=300)
    assert rendered.returncode == 0, rendered.stdout[-2000:] + rendered.stderr[-2000:]
    assert (tmp_path / "bag-report" / "tap_curve.png").read_bytes()[:4] == b"\x89PNG"
    rrd = tmp_path / "tiny.rrd"
    converted = subprocess.run([str(VTAP), "rerun", str(bag), "-o", str(rrd)], cwd=REPO, capture_output=True,
                               text=True, timeout=300)
    assert converted.returncode == 0, converted.stdout[-2000:] + converted.stderr[-2000:]
    import rerun as rr

    entities = {chunk.entity_path for chunk in rr.chunk.RrdReader(rrd).stream().collect().stream()}
    assert {"/world/particles", "/world/container/outline", "/tap_curve/apparent_density_kgpm3"} <= entities
