"""The Foxglove WebSocket bridge as a real process on real DDS, read by a real WebSocket client (`websockets`).

The node set (sim + tapper, the `lab` fixture) runs an experiment (tiny.yaml; smoke.yaml in the slow suite);
`vtap bridge` serves it on a free loopback port; a plain WebSocket client speaks the Foxglove protocol (serverInfo,
advertise, subscribe, binary messageData) and decodes the CDR payloads twice: from the advertised ros2msg schema
alone (mcap_ros2's decoder, as the Foxglove app does without a ROS install) and with rclpy's type support; both must
agree. The particle cloud is checked to be rate-limited per client, with the drops counted on the bridge's
/diagnostics (which the client receives too).
"""
from __future__ import annotations

import asyncio
import json
import math
import pathlib
import socket
import struct
import subprocess
import sys
import threading
import time
from typing import Dict, List, Tuple

import pytest
import yaml

REPO = pathlib.Path(__file__).resolve().parent.parent
VTAP = pathlib.Path(sys.prefix) / "bin" / "vtap"
LAYOUT = REPO / "msgs_config" / "foxglove" / "vtap_layout.json"
PARTICLE_RATE_HZ = 2.0  # the test's limit per client: well below what the simulation publishes
CLOUD_PERIOD_S = 0.005  # sim-time period of the clouds in the test's runs (200 per sim second)
SUBPROTOCOLS = ["foxglove.sdk.v1", "foxglove.websocket.v1"]
# foxglove-sdk 0.30.3 can advertise a channel a moment before it accepts subscriptions to it (seen once when the
# channel appeared while this client was connected, on a loaded machine: "subscribe to unknown channel"); the client
# subscribes once advertisements have been quiet this long, and again if the server says the channel is unknown
SUBSCRIBE_SETTLE_S = 0.3


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class FoxgloveWsClient:
    """A Foxglove WebSocket protocol client on `websockets`, in a thread of its own (asyncio loop)."""

    def __init__(self, url: str, topics: List[str]) -> None:
        self.url, self.wanted = url, topics
        self.server_info: dict = {}
        self.channels: Dict[int, dict] = {}            # channel id -> advertised channel
        self.subscribed: Dict[int, int] = {}           # subscription id -> channel id
        self.messages: Dict[str, List[Tuple[float, int, bytes]]] = {}  # topic -> (receive s, log time ns, payload)
        self.error: BaseException | None = None
        self.unknown_channel_retries = 0
        self._to_subscribe: List[int] = []
        self._advertised_at = 0.0
        self._stop = threading.Event()
        self._lock = threading.Lock()
        self._thread = threading.Thread(target=lambda: asyncio.run(self._main()), daemon=True)
        self._thread.start()

    async def _main(self) -> None:
        import websockets

        try:
            async with websockets.connect(self.url, subprotocols=SUBPROTOCOLS, max_size=None) as ws:
                while not self._stop.is_set():
                    if self._to_subscribe and time.monotonic() - self._advertised_at > SUBSCRIBE_SETTLE_S:
                        await self._subscribe(ws)
                    try:
                        frame = await asyncio.wait_for(ws.recv(), 0.1)
                    except asyncio.TimeoutError:
                        continue
                    if isinstance(frame, str):
                        await self._on_json(ws, json.loads(frame))
                    elif frame[0] == 0x01:  # messageData: op, subscription id u32, log time u64, payload
                        sub_id, log_time = struct.unpack_from("<IQ", frame, 1)
                        topic = self.channels[self.subscribed[sub_id]]["topic"]
                        with self._lock:
                            self.messages.setdefault(topic, []).append((time.monotonic(), log_time, frame[13:]))
        except BaseException as exc:  # noqa: BLE001 -- reported to the test
            self.error = exc

    async def _subscribe(self, ws) -> None:
        new = []
        for channel_id in self._to_subscribe:
            sub_id = len(self.subscribed) + 1
            self.subscribed[sub_id] = channel_id
            new.append({"id": sub_id, "channelId": channel_id})
        self._to_subscribe = []
        await ws.send(json.dumps({"op": "subscribe", "subscriptions": new}))

    async def _on_json(self, ws, msg: dict) -> None:
        if msg["op"] == "serverInfo":
            self.server_info = msg
        elif msg["op"] == "status" and "unknown channel" in msg.get("message", ""):
            channel_id = int(msg["message"].rsplit(":", 1)[1])
            self.unknown_channel_retries += 1
            for sub_id in [s for s, c in self.subscribed.items() if c == channel_id]:
                del self.subscribed[sub_id]
            self._to_subscribe.append(channel_id)
            self._advertised_at = time.monotonic()
        elif msg["op"] == "advertise":
            for channel in msg["channels"]:
                self.channels[channel["id"]] = channel
                if channel["topic"] in self.wanted:
                    self._to_subscribe.append(channel["id"])
            self._advertised_at = time.monotonic()

    def advertised(self) -> Dict[str, dict]:
        return {c["topic"]: c for c in self.channels.values()}

    def received(self, topic: str) -> List[Tuple[float, int, bytes]]:
        with self._lock:
            return list(self.messages.get(topic, []))

    def wait_for(self, predicate, timeout_s: float, what: str) -> None:
        deadline = time.monotonic() + timeout_s
        while not predicate():
            assert self.error is None, f"WebSocket client failed: {self.error!r}"
            assert time.monotonic() < deadline, f"{what}: not within {timeout_s} s"
            time.sleep(0.05)

    def close(self) -> None:
        self._stop.set()
        self._thread.join(timeout=5.0)


def _cpu_s(pid: int) -> float:
    """User + system CPU time of a process so far [s] (/proc/<pid>/stat, fields 14 and 15)."""
    import os

    fields = pathlib.Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def _decoder(channel: dict):
    """A decoder built from the channel's advertised schema alone (what a client without ROS has)."""
    from mcap.records import Schema
    from mcap_ros2.decoder import DecoderFactory

    schema = Schema(id=channel["id"], name=channel["schemaName"], encoding=channel["schemaEncoding"],
                    data=channel["schema"].encode("utf-8"))
    decoder = DecoderFactory().decoder_for(channel["encoding"], schema)
    assert decoder is not None, f"no decoder for {channel['topic']}"
    return decoder


@pytest.fixture(scope="module")
def bridge(lab, tmp_path_factory):
    """`vtap bridge` on a free loopback port, particle clouds limited to PARTICLE_RATE_HZ per client."""
    port = _free_port()
    log_path = tmp_path_factory.mktemp("bridge") / "bridge.log"
    with open(log_path, "w") as log:
        proc = subprocess.Popen([str(VTAP), "bridge", "--port", str(port), "--max-rate-hz", str(PARTICLE_RATE_HZ)],
                                cwd=REPO, stdout=log, stderr=subprocess.STDOUT)
    deadline = time.monotonic() + 30.0
    while "Foxglove WebSocket server on" not in log_path.read_text():
        assert proc.poll() is None, log_path.read_text()
        assert time.monotonic() < deadline, f"bridge did not start: {log_path.read_text()}"
        time.sleep(0.1)
    yield f"ws://127.0.0.1:{port}", proc, log_path
    if proc.poll() is None:
        proc.send_signal(2)
        try:
            proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()


@pytest.mark.parametrize("scenario_name", [
    "tiny",
    pytest.param("smoke", marks=pytest.mark.slow),  # 1.5-4 min here: the smoke run, in make test-all
])
def test_a_websocket_client_decodes_a_run_and_the_particles_are_rate_limited(lab, bridge, scenario_name):
    import vtap_scenario
    from rclpy.serialization import deserialize_message
    from sensor_msgs.msg import PointCloud2
    from vtap_bringup.commands.run import _goal_from_scenario
    from vtap_interfaces.msg import PackingMetrics, TapReport
    from vtap_recorder import definitions

    from vtap_bridge import layout

    url, proc, log_path = bridge
    topics = ["/vtap/packing_metrics", "/vtap/particles", "/vtap/tap_report", "/diagnostics",
              "/vtap/run_taps/_action/feedback", "/clock"]
    client = FoxgloveWsClient(url, topics)
    try:
        client.wait_for(lambda: set(topics) <= set(client.advertised()), 30.0, "the vtap topics advertised")
        assert client.server_info["name"] == "vtap"
        advertised = client.advertised()
        for topic in topics:  # CDR with the full concatenated definition, exactly what the recorder writes
            channel = advertised[topic]
            assert (channel["encoding"], channel["schemaEncoding"]) == ("cdr", "ros2msg")
            assert channel["schema"] == definitions.full_definition(channel["schemaName"]).text, topic
        assert advertised["/vtap/particles"]["schemaName"] == "sensor_msgs/msg/PointCloud2"

        # every topic and field the dashboard layout reads is one the bridge advertises
        dashboard = layout.load(LAYOUT)
        for topic in layout.topics(dashboard):
            assert topic in advertised, f"{LAYOUT.name} names {topic}, not advertised"
        for path in layout.message_paths(dashboard):
            topic, fields = layout.split_path(path)
            node = definitions.message_class(advertised[topic]["schemaName"])()
            for field in fields:
                assert field in node.get_fields_and_field_types(), f"{path}: no field {field}"
                node = getattr(node, field)

        time.sleep(1.5)  # the bridge matches its ROS subscriptions to the clients' every 0.2 s
        # clouds every 5 ms of sim time (the scenario's 50 ms would stay under the limit in a short run)
        text = (REPO / "scenarios" / f"{scenario_name}.yaml").read_text()
        data = yaml.safe_load(text)
        data["outputs"]["particle_publish_period_s"] = CLOUD_PERIOD_S
        text = yaml.safe_dump(data, sort_keys=False)
        scenario = vtap_scenario.load_text(text)
        grains = int(scenario.fill.count)
        loaded = lab.load_scenario(yaml_text=text)
        assert loaded.accepted, loaded.message
        started, cpu_before = time.monotonic(), _cpu_s(proc.pid)
        status, poured = lab.pour()
        assert poured.success, poured.message
        status, tapped = lab.run_taps(_goal_from_scenario(scenario), timeout_s=300)
        assert status == 4 and tapped.success, tapped.message
        run_s, bridge_cpu_s = time.monotonic() - started, _cpu_s(proc.pid) - cpu_before
        last_tap = int(tapped.tap_index[-1])
        client.wait_for(lambda: any(deserialize_message(p, TapReport).total_taps == last_tap
                                    for _, _, p in client.received("/vtap/tap_report")), 15.0, "the tap report")
        time.sleep(2.0 / PARTICLE_RATE_HZ)  # the newest cloud waiting in the client's slot goes out

        # metrics: decoded from the schema alone and by rclpy, the same; the last reading is the run's result
        metrics_channel = advertised["/vtap/packing_metrics"]
        decode = _decoder(metrics_channel)
        metrics = client.received("/vtap/packing_metrics")
        assert len(metrics) >= 10, f"only {len(metrics)} PackingMetrics"
        for _, _, payload in metrics:
            ours, theirs = deserialize_message(payload, PackingMetrics), decode(payload)
            assert theirs.tap_index == ours.tap_index and theirs.bed_height_m == ours.bed_height_m
            assert theirs.apparent_density_kgpm3 == ours.apparent_density_kgpm3
            assert list(theirs.layer_packing_fraction) == list(ours.layer_packing_fraction)
            assert math.isfinite(ours.kinetic_energy_j) and ours.particle_count == grains
        readings = {m.tap_index: m.apparent_density_kgpm3 for m in
                    (deserialize_message(p, PackingMetrics) for _, _, p in metrics)}
        assert readings[last_tap] == tapped.apparent_density_kgpm3[-1], "the last reading went through unchanged"
        report = _decoder(advertised["/vtap/tap_report"])(client.received("/vtap/tap_report")[-1][2])
        assert report.total_taps == tapped.report.total_taps
        assert report.hausner_ratio == tapped.report.hausner_ratio

        # particles: at most PARTICLE_RATE_HZ per client (+1 for the first, +1 for the waiting newest); clouds
        # decode from the schema alone; the bridge counted the dropped ones on /diagnostics
        clouds = client.received("/vtap/particles")
        span_s = clouds[-1][0] - clouds[0][0]
        assert 2 <= len(clouds) <= span_s * PARTICLE_RATE_HZ + 2, (len(clouds), span_s)
        # receive-time gaps (a loaded machine may deliver two late frames together, so the median, not the minimum)
        gaps = sorted(b[0] - a[0] for a, b in zip(clouds, clouds[1:], strict=False))
        assert gaps[len(gaps) // 2] >= 0.8 / PARTICLE_RATE_HZ, f"clouds closer than the limit allows: {gaps}"
        cloud = _decoder(advertised["/vtap/particles"])(clouds[-1][2])
        ours = deserialize_message(clouds[-1][2], PointCloud2)
        assert cloud.width == ours.width == grains and bytes(cloud.data) == bytes(ours.data)
        assert [f.name for f in cloud.fields][:4] == ["x", "y", "z", "radius"]
        bridge_status = None
        for _, _, payload in reversed(client.received("/diagnostics")):
            statuses = [s for s in _decoder(advertised["/diagnostics"])(payload).status
                        if s.name.startswith("vtap_bridge")]
            if statuses:
                bridge_status = {kv.key: kv.value for kv in statuses[0].values}
                break
        assert bridge_status is not None, "the bridge's own status is on /diagnostics"
        received = int(bridge_status["/vtap/particles received"])
        dropped = int(bridge_status["/vtap/particles dropped by the rate limit"])
        print(f"{scenario_name} run {run_s:.1f} s, bridge CPU {bridge_cpu_s:.2f} s: bridge received {received} clouds, "
              f"client got {len(clouds)} over {span_s:.1f} s, {dropped} dropped by the {PARTICLE_RATE_HZ:g} Hz "
              f"limit; {len(metrics)} metrics; {client.unknown_channel_retries} re-subscriptions")
        assert received > len(clouds) and dropped > 0, bridge_status
        assert proc.poll() is None, "the bridge is still up"
    finally:
        client.close()


def test_a_client_that_comes_later_gets_the_latest_report_at_once(lab, bridge):
    """The tap report is latched (transient_local) for WebSocket clients too: a dashboard opened after the test."""
    import vtap_scenario
    from rclpy.serialization import deserialize_message
    from vtap_bringup.commands.run import _goal_from_scenario
    from vtap_interfaces.msg import TapReport

    url, proc, _ = bridge
    # a test of its own: it makes the report it reads (tiny.yaml, a few seconds), whichever test ran before it
    text = (REPO / "scenarios" / "tiny.yaml").read_text()
    assert lab.load_scenario(yaml_text=text).accepted
    assert lab.pour()[1].success
    status, tapped = lab.run_taps(_goal_from_scenario(vtap_scenario.load_text(text)), timeout_s=300)
    assert status == 4 and tapped.success, tapped.message
    early = FoxgloveWsClient(url, ["/vtap/tap_report"])
    late = None
    try:
        early.wait_for(lambda: early.received("/vtap/tap_report"), 20.0, "the report (first client)")
        late = FoxgloveWsClient(url, ["/vtap/tap_report"])
        late.wait_for(lambda: late.received("/vtap/tap_report"), 5.0, "the report (client that came later)")
        assert deserialize_message(late.received("/vtap/tap_report")[-1][2], TapReport).total_taps > 0
    finally:
        early.close()
        if late is not None:
            late.close()
