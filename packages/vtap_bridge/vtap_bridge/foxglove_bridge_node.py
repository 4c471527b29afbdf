"""The vtap_bridge node: the experiment's topics on the Foxglove WebSocket protocol, for live dashboards.

Each vtap topic that has a publisher is advertised as a channel with message encoding `cdr` and schema encoding
`ros2msg` (the type's full concatenated definition, as the recorder writes it: vtap_recorder.definitions), so the
Foxglove app or any client of the protocol decodes it without a ROS install. The bridge subscribes to a topic only
while at least one client is subscribed to its channel, and *raw*: the CDR bytes go out as they arrived, never
deserialized.

It must not slow the simulation, so nothing is queued without bound:
- the large topics (the particle cloud) and /clock are rate-limited per client (large_topic_max_rate_hz,
  clock_max_rate_hz): a client gets the newest message at most that often; one message waits per client and a newer
  one replaces it (counted as dropped, reported on /diagnostics and in the log); the last cloud always arrives;
- the SDK keeps at most client_backlog_messages per client and drops the oldest when a client reads too slowly;
- the ROS subscriptions keep the last queue_depth messages (large topics: 1).

A latched topic (every publisher transient_local: the tap report) is latched for the clients too: one that subscribes
later gets the last message at once, so a dashboard opened after the test still shows the report.

Loopback (127.0.0.1) by default: another address must be given explicitly (`host`), and nothing authenticates
clients, so only do that on a network you trust.
"""
from __future__ import annotations

import sys
import threading
import time
from typing import Dict, List, Optional, Set

import foxglove
import rclpy
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from foxglove import Channel, Schema
from foxglove.websocket import ChannelView, Client, ServerListener
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, QoSProfile
from vtap_recorder import definitions
from vtap_recorder import qos as qos_util
from vtap_ros_util.node_process import ros_node
from vtap_ros_util.parameters import float_param, int_param, string_param, strings_param

from vtap_bridge.client_throttle import ClientThrottle

DEFAULT_TOPICS = ["/clock", "/diagnostics", "/vtap/particles", "/vtap/packing_metrics", "/vtap/tap_report",
                  "/vtap/container_pose", "/vtap/run_taps/_action/feedback"]
DEFAULT_LARGE_TOPICS = ["/vtap/particles"]
CLOCK_TOPIC = "/clock"
SERVER_NAME = "vtap"
DROP_LOG_PERIOD_S = 30.0  # the log gets the drop counts at most this often (they are on /diagnostics every period)


class BridgeStartError(RuntimeError):
    """The WebSocket server could not listen on the given host and port (address not local, port in use, ...)."""


class _Listener(ServerListener):
    """The SDK's callbacks (from its own thread) handed to the node."""

    def __init__(self, node: "FoxgloveBridgeNode") -> None:
        self._node = node

    def on_subscribe(self, client: Client, channel: ChannelView) -> None:
        self._node.client_subscribed(client.id, channel.id)

    def on_unsubscribe(self, client: Client, channel: ChannelView) -> None:
        self._node.client_unsubscribed(client.id, channel.id)


class _BridgedTopic:
    """One topic: its channel, the clients subscribed to it, its ROS subscription (while any), its throttle."""

    def __init__(self, topic: str, type_name: str, channel: Channel, throttle: Optional[ClientThrottle]) -> None:
        self.topic = topic
        self.type_name = type_name
        self.channel = channel
        self.throttle = throttle
        self.clients: Set[int] = set()
        self.subscription = None
        self.latched = False                  # every publisher offers transient_local (the tap report)
        self.last: Optional[tuple] = None     # (data, log time) of a latched topic, for clients that come later
        self.received = 0
        self.forwarded = 0


class FoxgloveBridgeNode(Node):
    """A Foxglove WebSocket server fed by raw subscriptions to the vtap topics."""

    def __init__(self, **node_kwargs) -> None:
        super().__init__("vtap_bridge", **node_kwargs)
        self.declare_parameter("host", "127.0.0.1", string_param(
            "address the WebSocket server binds to; 127.0.0.1 = this machine only. Any other address exposes the "
            "experiment, unauthenticated, to that network", read_only=True))
        self.declare_parameter("port", 8765, int_param("TCP port of the WebSocket server, 0 = any free port",
                                                       0, 65535, read_only=True))
        self.declare_parameter("topics", DEFAULT_TOPICS, strings_param(
            "topics offered to clients (exact names); each is advertised once it has a publisher", read_only=True))
        self.declare_parameter("large_topics", DEFAULT_LARGE_TOPICS, strings_param(
            "topics rate-limited per client to large_topic_max_rate_hz (newest message wins)", read_only=True))
        self.declare_parameter("large_topic_max_rate_hz", 5.0, float_param(
            "messages per second at most per client on each large topic", 0.1, 100.0, read_only=True))
        self.declare_parameter("clock_max_rate_hz", 20.0, float_param(
            "/clock messages per second at most per client (the simulation sends up to one per engine batch)",
            0.1, 1000.0, read_only=True))
        self.declare_parameter("client_backlog_messages", 256, int_param(
            "messages the server buffers per client; the oldest is dropped when a client reads too slowly",
            4, 100000, read_only=True))
        self.declare_parameter("queue_depth", 10, int_param(
            "history depth of the ROS subscriptions (large topics keep 1)", 1, 10000, read_only=True))
        self.declare_parameter("discovery_period_s", 0.2, float_param(
            "how often the graph is polled for new topics and subscriptions are matched to the clients'",
            0.02, 10.0, read_only=True))
        self.declare_parameter("diagnostics_period_s", 1.0, float_param(
            "wall-time period of the bridge's own status on /diagnostics", 0.1, 60.0, read_only=True))

        self._host = self.get_parameter("host").value
        self._wanted = list(dict.fromkeys(t for t in self.get_parameter("topics").value if t))
        self._large = set(self.get_parameter("large_topics").value)
        self._large_rate_hz = self.get_parameter("large_topic_max_rate_hz").value
        self._clock_rate_hz = self.get_parameter("clock_max_rate_hz").value
        self._depth = self.get_parameter("queue_depth").value
        self._lock = threading.Lock()
        self._topics: Dict[str, _BridgedTopic] = {}
        self._by_channel: Dict[int, _BridgedTopic] = {}
        self._warned: Set[str] = set()
        self._last_drop_report = 0                # drops counted at the last log line
        self._last_drop_report_s = -DROP_LOG_PERIOD_S
        self._late_joiners: List[tuple] = []  # (topic, client) owed the latched message (sent from a timer)
        self._early_subscribers: Dict[int, Set[int]] = {}  # channel id -> clients that subscribed before it was ours

        self._fox_context = foxglove.Context()
        port = self.get_parameter("port").value
        try:
            self._server = foxglove.start_server(
                name=SERVER_NAME, host=self._host, port=port, server_listener=_Listener(self),
                context=self._fox_context, message_backlog_size=self.get_parameter("client_backlog_messages").value)
        except Exception as exc:  # noqa: BLE001 -- the SDK raises RuntimeError/ValueError/OSError: say which input
            raise BridgeStartError(f"host {self._host!r}, port {port}: cannot serve WebSockets there ({exc})") from exc
        self.port = self._server.port
        self._diag_pub = self.create_publisher(DiagnosticArray, "/diagnostics", 10)
        self.create_timer(self.get_parameter("discovery_period_s").value, self._discover)
        flush_s = 0.25 / max(self._large_rate_hz, self._clock_rate_hz)
        self.create_timer(max(flush_s, 0.005), self._flush_throttled)
        self.create_timer(self.get_parameter("diagnostics_period_s").value, self._publish_diagnostics)
        self.get_logger().info(f"Foxglove WebSocket server on ws://{self._host}:{self.port} "
                               f"(large topics at most {self._large_rate_hz:g} Hz per client)")
        self._discover()

    # ---- the server's side (SDK thread) ------------------------------------------------------------------------
    def client_subscribed(self, client_id: int, channel_id: int) -> None:
        with self._lock:
            bridged = self._by_channel.get(channel_id)
            if bridged is None:  # a client that subscribed as soon as it saw the advertisement, before _advertise
                self._early_subscribers.setdefault(channel_id, set()).add(client_id)  # registered the channel
                return
            self._add_client(bridged, client_id)

    def _add_client(self, bridged: _BridgedTopic, client_id: int) -> None:
        bridged.clients.add(client_id)
        if bridged.throttle is not None:
            bridged.throttle.add_client(client_id)
        if bridged.latched:
            self._late_joiners.append((bridged, client_id))

    def client_unsubscribed(self, client_id: int, channel_id: int) -> None:
        with self._lock:
            bridged = self._by_channel.get(channel_id)
            if bridged is None:
                self._early_subscribers.get(channel_id, set()).discard(client_id)
                return
            bridged.clients.discard(client_id)
            if bridged.throttle is not None:
                bridged.throttle.remove_client(client_id)

    # ---- topics ------------------------------------------------------------------------------------------------
    def _discover(self) -> None:
        """Advertise wanted topics that gained a publisher; subscribe while clients listen, unsubscribe after."""
        try:
            names_and_types = dict(self.get_topic_names_and_types())
        except Exception:  # noqa: BLE001 -- the context is going down (Ctrl-C)
            return
        for topic in self._wanted:
            if topic not in self._topics and topic in names_and_types:
                self._advertise(topic, names_and_types[topic][0])
        for bridged in list(self._topics.values()):
            with self._lock:
                listened = bool(bridged.clients)
            if listened and bridged.subscription is None:
                self._subscribe(bridged)
            elif not listened and bridged.subscription is not None:
                self.destroy_subscription(bridged.subscription)
                bridged.subscription = None

    def _advertise(self, topic: str, type_name: str) -> None:
        try:
            definition = definitions.full_definition(type_name)
            definitions.message_class(type_name)
        except (definitions.DefinitionNotFound, ImportError, ValueError) as exc:
            if topic not in self._warned:
                self._warned.add(topic)
                self.get_logger().warning(f"not bridging {topic} [{type_name}]: {exc}")
            return
        schema = Schema(name=definition.name, encoding="ros2msg", data=definition.text.encode("utf-8"))
        metadata = {"topic_type_hash": definition.type_hash} if definition.type_hash else None
        channel = Channel(topic, schema=schema, message_encoding="cdr", context=self._fox_context, metadata=metadata)
        rate_hz = self._large_rate_hz if topic in self._large else (
            self._clock_rate_hz if topic == CLOCK_TOPIC else None)
        bridged = _BridgedTopic(topic, type_name, channel, ClientThrottle(rate_hz) if rate_hz else None)
        with self._lock:
            self._topics[topic] = bridged
            self._by_channel[channel.id()] = bridged
            for client_id in self._early_subscribers.pop(channel.id(), set()):
                self._add_client(bridged, client_id)
        limit = f", at most {rate_hz:g} Hz per client" if rate_hz else ""
        self.get_logger().info(f"advertising {topic} [{type_name}] as channel {channel.id()}{limit}")

    def _subscribe(self, bridged: _BridgedTopic) -> None:
        publishers = self.get_publishers_info_by_topic(bridged.topic)
        depth = 1 if bridged.topic in self._large else self._depth
        qos: QoSProfile = qos_util.subscription_qos([p.qos_profile for p in publishers], depth)
        bridged.latched = qos.durability == DurabilityPolicy.TRANSIENT_LOCAL
        msg_type = definitions.message_class(bridged.type_name)

        def on_message(data: bytes, info) -> None:
            self._forward(bridged, data, int(info.get("received_timestamp", 0)) or time.time_ns())

        bridged.subscription = self.create_subscription(msg_type, bridged.topic, on_message, qos, raw=True)

    def _forward(self, bridged: _BridgedTopic, data: bytes, log_time_ns: int) -> None:
        bridged.received += 1
        if bridged.latched:
            with self._lock:
                bridged.last = (data, log_time_ns)
                # the subscription's own history reaches the clients that were there before it: none is owed
                self._late_joiners = [(b, c) for b, c in self._late_joiners if b is not bridged]
        if bridged.throttle is None:
            bridged.channel.log(data, log_time=log_time_ns)
            bridged.forwarded += 1
            return
        for client_id, (payload, stamp) in bridged.throttle.offer((data, log_time_ns), time.monotonic()):
            bridged.channel.log(payload, log_time=stamp, sink_id=client_id)
            bridged.forwarded += 1

    def _flush_throttled(self) -> None:
        """Send the waiting messages of throttled topics whose client interval has passed, and a latched topic's
        last message to the clients that subscribed after it came (as a transient_local subscriber would get it)."""
        with self._lock:
            owed = [(b, c, b.last) for b, c in self._late_joiners if b.last is not None]
            self._late_joiners = [(b, c) for b, c in self._late_joiners if b.last is None]
        for bridged, client_id, (payload, stamp) in owed:
            bridged.channel.log(payload, log_time=stamp, sink_id=client_id)
            bridged.forwarded += 1
        now = time.monotonic()
        for bridged in list(self._topics.values()):
            if bridged.throttle is None:
                continue
            for client_id, (payload, stamp) in bridged.throttle.due(now):
                bridged.channel.log(payload, log_time=stamp, sink_id=client_id)
                bridged.forwarded += 1

    # ---- status ------------------------------------------------------------------------------------------------
    def status(self) -> DiagnosticStatus:
        values: List[KeyValue] = [KeyValue(key="url", value=f"ws://{self._host}:{self.port}")]
        clients: Set[int] = set()
        dropped_total = 0
        with self._lock:
            topics = list(self._topics.values())
            for bridged in topics:
                clients |= bridged.clients
        for bridged in topics:
            values.append(KeyValue(key=f"{bridged.topic} received", value=str(bridged.received)))
            values.append(KeyValue(key=f"{bridged.topic} sent", value=str(bridged.forwarded)))
            if bridged.throttle is not None:
                dropped = bridged.throttle.stats().dropped
                dropped_total += dropped
                values.append(KeyValue(key=f"{bridged.topic} dropped by the rate limit", value=str(dropped)))
        values.insert(1, KeyValue(key="clients subscribed", value=str(len(clients))))
        values.insert(2, KeyValue(key="dropped by the rate limits", value=str(dropped_total)))
        return DiagnosticStatus(level=DiagnosticStatus.OK, name="vtap_bridge: foxglove websocket",
                                message=f"{len(clients)} client(s), {len(topics)} channel(s), "
                                        f"{dropped_total} message(s) dropped by the rate limits",
                                hardware_id="vtap_bridge", values=values)

    def _publish_diagnostics(self) -> None:
        status = self.status()
        msg = DiagnosticArray(status=[status])
        msg.header.stamp = self.get_clock().now().to_msg()
        self._diag_pub.publish(msg)
        dropped = int(next(v.value for v in status.values if v.key == "dropped by the rate limits"))
        now = time.monotonic()
        if dropped > self._last_drop_report and now - self._last_drop_report_s >= DROP_LOG_PERIOD_S:
            per_topic = ", ".join(f"{v.key.split(' ')[0]} {v.value}" for v in status.values
                                  if v.key.endswith("dropped by the rate limit"))
            self.get_logger().info(f"{status.message} ({dropped - self._last_drop_report} since the last line; "
                                   f"{per_topic})")
            self._last_drop_report, self._last_drop_report_s = dropped, now

    def stop(self) -> None:
        self._server.stop()


def main(args=None) -> None:
    try:
        with ros_node(FoxgloveBridgeNode, args) as node:
            rclpy.spin(node)
    except BridgeStartError as exc:
        print(f"vtap_bridge: {exc}", file=sys.stderr, flush=True)
        sys.exit(1)


if __name__ == "__main__":
    main()
