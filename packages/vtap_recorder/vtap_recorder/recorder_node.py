"""The vtap_recorder node: records the experiment's topics into a rosbag2 bag (metadata.yaml + MCAP, ros2 profile).

Topics are found by polling the graph (discovery_period_s); each topic that matches include_topics and none of
exclude_topics (regular expressions, full match) is subscribed to *raw* -- the serialized CDR is written as it
arrived, never deserialized -- with a QoS that matches its publishers (reliable / transient_local when every
publisher offers it). Per message: log time = receive time (the DDS reception timestamp, wall clock), publish time
= the sender's source timestamp from the message info. The schema of each type is its full ros2msg definition from
the installed interface files, the channel carries offered_qos_profiles and topic_type_hash (RIHS01).

Services (std_srvs/Trigger unless said): vtap/recorder/start (vtap_interfaces/StartRecording: bag name = run id,
scenario, provenance), vtap/recorder/stop, vtap/recorder/split. The open chunk is written out every
flush_period_s (and whenever it reaches chunk_size_bytes), so a SIGKILL loses at most that last chunk; `vtap bag
repair` rebuilds the index of such a file. The final TapReport (vtap/tap_report) of the run is also stored as the
metadata record vtap_tap_report and the attachment tap_report.yaml; the parameters of the other vtap nodes are
fetched from their parameter services into vtap_parameters/<node> records.
"""
from __future__ import annotations

import os
import pathlib
import re
import socket
import threading
import time
from dataclasses import dataclass
from typing import Dict, List, Optional

import rclpy
import yaml
from rcl_interfaces.srv import GetParameters, ListParameters
from rclpy.callback_groups import MutuallyExclusiveCallbackGroup
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from rclpy.parameter import parameter_value_to_python
from rclpy.serialization import deserialize_message
from std_srvs.srv import Trigger
from vtap_interfaces.msg import TapReport
from vtap_interfaces.srv import StartRecording

from vtap_recorder import definitions
from vtap_recorder import qos as qos_util
from vtap_recorder.bag_writer import COMPRESSIONS, BagWriter
from vtap_recorder.plain_data import message_to_data
from vtap_ros_util.node_process import ros_node
from vtap_ros_util.parameters import bool_param, float_param, int_param, string_param, strings_param

DEFAULT_INCLUDE = ["/clock", "/diagnostics", "/rosout", "/vtap/.*"]
TAP_REPORT_TOPIC = "/vtap/tap_report"
BAG_NAME = re.compile(r"[A-Za-z0-9_][A-Za-z0-9_.\-]{0,199}")
PARAMETER_FETCH_TIMEOUT_S = 20.0
PARAMETER_SETTLE_S = 0.5   # a service seen is not yet one that sees us: wait before the first request
PARAMETER_RETRY_S = 2.0    # a request answered into the void (discovery still settling) is sent again


@dataclass
class _ParameterFetch:
    node: str                       # fully qualified node name
    deadline: float
    list_client: object = None
    get_client: object = None
    stage: str = "wait"             # wait -> listing -> getting -> done
    ready_since: float = 0.0        # both services seen on the graph since (monotonic)
    sent_at: float = 0.0            # the request in flight was sent at (monotonic)
    names: Optional[List[str]] = None


class RecorderNode(Node):
    """Raw subscriptions to the matching topics, written to one bag at a time."""

    def __init__(self, **node_kwargs) -> None:
        super().__init__("vtap_recorder", **node_kwargs)
        self.declare_parameter("output_dir", "runs", string_param(
            "directory bags are created in (a bag = <output_dir>/<bag name>/); start requests may name another"))
        self.declare_parameter("bag_name", "", string_param(
            "bag of the autostart recording (\"\" = vtap_<yyyymmdd-hhmmss>)"))
        self.declare_parameter("autostart", True, bool_param(
            "start recording at start-up; false = wait for vtap/recorder/start (what `vtap run` does)"))
        self.declare_parameter("include_topics", DEFAULT_INCLUDE, strings_param(
            "regular expressions (full match) of the topic names to record", read_only=True))
        self.declare_parameter("exclude_topics", [""], strings_param(
            "regular expressions of topic names never recorded (beats include_topics); \"\" matches nothing",
            read_only=True))
        self.declare_parameter("max_bag_size_bytes", 0, int_param(
            "split the bag into a new MCAP file above this size, 0 = no limit", 0, 1 << 50))
        self.declare_parameter("max_bag_duration_s", 0.0, float_param(
            "split the bag into a new MCAP file after this long (receive time), 0 = no limit", 0.0, 1e7))
        self.declare_parameter("chunk_size_bytes", 1 << 20, int_param(
            "MCAP chunk size (uncompressed); a full chunk is written out at once", 4096, 1 << 30, read_only=True))
        self.declare_parameter("flush_period_s", 1.0, float_param(
            "the open chunk is written out this often: a killed recorder loses at most this much", 0.05, 60.0))
        self.declare_parameter("compression", "zstd", string_param(
            "chunk compression: " + " | ".join(COMPRESSIONS), read_only=True))
        self.declare_parameter("discovery_period_s", 0.2, float_param(
            "how often the graph is polled for new topics", 0.02, 10.0, read_only=True))
        self.declare_parameter("queue_depth", 1000, int_param(
            "history depth of each subscription (a reader keeping fewer could drop samples under load)",
            1, 100000, read_only=True))
        self.declare_parameter("stop_drain_s", 0.3, float_param(
            "on stop, messages still in flight are taken until none arrived for this long, then the bag is closed",
            0.0, 5.0))
        self.declare_parameter("stop_drain_max_s", 10.0, float_param(
            "on stop, the bag is closed after this long even if messages keep arriving", 0.0, 600.0))

        compression = self.get_parameter("compression").value
        if compression not in COMPRESSIONS:
            raise ValueError(f"compression: {compression!r} is not one of {', '.join(COMPRESSIONS)}")
        self._include = [re.compile(p) for p in self.get_parameter("include_topics").value if p]
        self._exclude = [re.compile(p) for p in self.get_parameter("exclude_topics").value if p]
        self._lock = threading.RLock()
        self._writer: Optional[BagWriter] = None
        self._bag_started_ns = 0
        self._raw_subs: Dict[str, object] = {}
        self._topic_types: Dict[str, str] = {}
        self._topic_qos: Dict[str, str] = {}
        self._topic_hash: Dict[str, str] = {}
        self._warned: set = set()
        self._fetches: List[_ParameterFetch] = []
        self._fetch_window_end = 0.0

        self._data_group = MutuallyExclusiveCallbackGroup()      # subscriptions, discovery, flush
        self._service_group = MutuallyExclusiveCallbackGroup()   # start/stop/split, parameter clients
        # (the groups matter to embedders running the node in a multi-threaded executor; main() is single-threaded)
        self.create_timer(self.get_parameter("discovery_period_s").value, self._discover,
                          callback_group=self._data_group)
        self.create_timer(self.get_parameter("flush_period_s").value, self._flush, callback_group=self._data_group)
        self.create_service(StartRecording, "vtap/recorder/start", self._on_start,
                            callback_group=self._service_group)
        self.create_service(Trigger, "vtap/recorder/stop", self._on_stop, callback_group=self._service_group)
        self.create_service(Trigger, "vtap/recorder/split", self._on_split, callback_group=self._service_group)
        if self.get_parameter("autostart").value:
            ok, message, _ = self.start_bag(self.get_parameter("bag_name").value)
            if not ok:
                raise RuntimeError(message)
        self._discover()

    # ---- topics ------------------------------------------------------------------------------------------------
    def _wanted(self, topic: str) -> bool:
        return (any(p.fullmatch(topic) for p in self._include)
                and not any(p.fullmatch(topic) for p in self._exclude))

    def _discover(self) -> None:
        """Subscribe to every wanted topic that has a publisher now; fetch pending node parameters."""
        try:
            topics = self.get_topic_names_and_types()
        except Exception:  # noqa: BLE001 -- the context is going down (Ctrl-C); nothing to discover any more
            return
        for topic, types in topics:
            if topic in self._raw_subs or not self._wanted(topic):
                continue
            publishers = self.get_publishers_info_by_topic(topic)
            if not publishers:
                continue
            type_name = types[0]
            if len(types) > 1 and topic not in self._warned:
                self._warned.add(topic)
                self.get_logger().warning(f"{topic} has several types {types}; recording {type_name}")
            self._subscribe(topic, type_name, publishers)
        self._fetch_parameters()

    def _subscribe(self, topic: str, type_name: str, publishers) -> None:
        try:
            msg_type = definitions.message_class(type_name)
        except (definitions.DefinitionNotFound, ImportError, ValueError) as exc:
            if topic not in self._warned:
                self._warned.add(topic)
                self.get_logger().warning(f"not recording {topic}: {exc}")
            return
        offered = [p.qos_profile for p in publishers]
        qos = qos_util.subscription_qos(offered, self.get_parameter("queue_depth").value)
        graph_hash = next((str(p.topic_type_hash) for p in publishers if p.topic_type_hash.version > 0), "")
        self._topic_types[topic] = type_name
        self._topic_qos[topic] = qos_util.profiles_to_yaml(qos_util.profile_to_dict(p) for p in offered)
        self._topic_hash[topic] = graph_hash or definitions.type_hash(type_name)
        with self._lock:
            if self._writer is not None:
                self._add_topic(self._writer, topic)

        def on_message(data: bytes, info) -> None:
            self._on_message(topic, data, info)

        self._raw_subs[topic] = self.create_subscription(msg_type, topic, on_message, qos, raw=True,
                                                              callback_group=self._data_group)
        self.get_logger().info(f"recording {topic} [{type_name}] ({qos.reliability.name.lower()}, "
                               f"{qos.durability.name.lower()})")

    def _add_topic(self, writer: BagWriter, topic: str) -> None:
        type_name = self._topic_types[topic]
        try:
            definition = definitions.full_definition(type_name)
            text = definition.text
        except (definitions.DefinitionNotFound, ValueError) as exc:
            self.get_logger().warning(f"{topic}: no message definition ({exc}); the schema stays empty")
            text = ""
        writer.add_topic(topic, type_name, text, self._topic_hash[topic], self._topic_qos[topic])

    def _on_message(self, topic: str, data: bytes, info) -> None:
        received = int(info.get("received_timestamp", 0)) or time.time_ns()
        sent = int(info.get("source_timestamp", 0)) or received
        with self._lock:
            writer = self._writer
            if writer is None:
                return
            writer.write(topic, data, received, sent)
            if topic == TAP_REPORT_TOPIC and sent >= self._bag_started_ns:
                self._store_tap_report(writer, data)

    def _store_tap_report(self, writer: BagWriter, data: bytes) -> None:
        report = deserialize_message(data, TapReport)
        fields = message_to_data(report)
        text = yaml.safe_dump(fields, default_flow_style=None, sort_keys=False)
        writer.add_metadata("vtap_tap_report", {**{k: (yaml.safe_dump(v, default_flow_style=True).strip()
                                                      if isinstance(v, (dict, list)) else v)
                                                   for k, v in fields.items()}, "yaml": text})
        writer.add_attachment("tap_report.yaml", "application/yaml", text.encode("utf-8"))
        self.get_logger().info(f"tap report stored: {report.total_taps} taps, Hausner ratio "
                               f"{report.hausner_ratio:.4f}")

    def _flush(self) -> None:
        with self._lock:
            if self._writer is not None:
                self._writer.flush()

    # ---- bags --------------------------------------------------------------------------------------------------
    def start_bag(self, bag_name: str, output_dir: str = "", scenario_yaml: str = "", scenario_path: str = "",
                  extra: Optional[Dict[str, str]] = None):
        """(ok, message, bag path). Closes a bag still open; refuses bad names and existing bags."""
        name = bag_name or time.strftime("vtap_%Y%m%d-%H%M%S")
        if not BAG_NAME.fullmatch(name):
            return False, (f"bag_name: {bag_name!r} is not allowed (1-200 characters: letters, digits, '_', '-', "
                           "'.', not starting with '.' or '-')"), ""
        base = pathlib.Path(output_dir or self.get_parameter("output_dir").value).expanduser()
        path = (base / name).resolve()
        if path.exists() and (any(path.glob("*.mcap")) or (path / "metadata.yaml").exists()):
            return False, f"bag_name: {path} exists already (one bag per run: choose another name)", ""
        custom = {"run_id": name}
        scenario = {}
        if scenario_yaml:
            try:
                scenario = yaml.safe_load(scenario_yaml) or {}
            except yaml.YAMLError as exc:
                return False, f"scenario_yaml: not valid YAML ({exc})", ""
            if not isinstance(scenario, dict):
                return False, "scenario_yaml: not a YAML mapping", ""
        provenance = _provenance()
        custom.update({k: str(v) for k, v in (("scenario", scenario.get("name")), ("seed", scenario.get("seed")),
                                              ("engine_version", provenance.get("engine_version")))
                       if v not in (None, "")})
        with self._lock:
            closed = self._close_bag()
            try:
                writer = BagWriter(path, chunk_size_bytes=self.get_parameter("chunk_size_bytes").value,
                                   compression=self.get_parameter("compression").value,
                                   max_file_size_bytes=self.get_parameter("max_bag_size_bytes").value,
                                   max_file_duration_s=self.get_parameter("max_bag_duration_s").value,
                                   custom_data=custom)
            except OSError as exc:
                return False, f"output_dir: cannot create {path}: {exc}", ""
            writer.add_metadata("vtap_provenance", {**provenance, "run_id": name,
                                                    "started_at_utc": time.strftime("%Y-%m-%dT%H:%M:%SZ",
                                                                                    time.gmtime())})
            if scenario_yaml or scenario_path:
                writer.add_metadata("vtap_scenario", {"name": str(scenario.get("name", "")),
                                                      "seed": str(scenario.get("seed", "")),
                                                      "path": scenario_path, "yaml": scenario_yaml})
                text = scenario_yaml.encode("utf-8")
                if scenario_path and os.path.isfile(scenario_path):
                    text = pathlib.Path(scenario_path).read_bytes()
                writer.add_attachment("scenario.yaml", "application/yaml", text)
            if extra:
                writer.add_metadata("vtap_run", extra)
            writer.add_metadata("vtap_parameters" + self.get_fully_qualified_name(), _parameters_of(self))
            self._writer = writer
            self._bag_started_ns = time.time_ns()
            for topic in self._raw_subs:
                self._add_topic(writer, topic)
        self._queue_parameter_fetches()
        message = f"recording into {path}" + (f" (closed {closed})" if closed else "")
        self.get_logger().info(message)
        return True, message, str(path)

    def _close_bag(self) -> str:
        """Close the open bag (caller holds the lock); a description of it, or ''."""
        if self._writer is None:
            return ""
        summary = self._writer.close()
        self._writer = None
        text = (f"{summary.path}: {summary.message_count} messages on {len(summary.topics)} topics in "
                f"{len(summary.files)} file(s)")
        self.get_logger().info(f"closed {text}")
        return text

    def stop(self) -> str:
        with self._lock:
            return self._close_bag()

    # ---- services ----------------------------------------------------------------------------------------------
    def _on_start(self, request: StartRecording.Request, response: StartRecording.Response):
        if len(request.metadata_keys) != len(request.metadata_values):
            response.success = False
            response.message = (f"metadata_keys/metadata_values: {len(request.metadata_keys)} keys but "
                                f"{len(request.metadata_values)} values (they must pair up)")
            return response
        extra = dict(zip(request.metadata_keys, request.metadata_values, strict=True))
        try:
            ok, message, path = self.start_bag(request.bag_name, request.output_dir, request.scenario_yaml,
                                               request.scenario_path, extra)
        except Exception as exc:  # noqa: BLE001 -- a bad request never takes the recorder down
            ok, message, path = False, f"start failed: {type(exc).__name__}: {exc}", ""
        if not ok:
            self.get_logger().warning(message)
        response.success, response.message, response.bag_path = ok, message, path
        return response

    def _on_stop(self, _request, response: Trigger.Response):
        # A recorder that fell behind (a burst, a loaded machine) still has the publishers' last messages queued in
        # its subscriptions. The executor is single-threaded (see main), so this callback takes them itself until
        # the topics have been quiet for stop_drain_s.
        quiet_s = self.get_parameter("stop_drain_s").value
        deadline = time.monotonic() + self.get_parameter("stop_drain_max_s").value
        since = time.monotonic()
        while time.monotonic() < deadline:
            if self._take_pending():
                since = time.monotonic()
            elif time.monotonic() - since >= quiet_s:
                break
            else:
                time.sleep(0.01)
        text = self.stop()
        response.success = bool(text)
        response.message = f"closed {text}" if text else "not recording"
        return response

    def _take_pending(self) -> int:
        """Take and record every message waiting in the subscriptions now; how many there were."""
        taken = 0
        for topic, sub in list(self._raw_subs.items()):
            while True:
                with sub.handle:
                    got = sub.handle.take_message(sub.msg_type, sub.raw)
                if got is None:
                    break
                self._on_message(topic, got[0], got[1])
                taken += 1
        return taken

    def _on_split(self, _request, response: Trigger.Response):
        with self._lock:
            if self._writer is None:
                response.success, response.message = False, "not recording"
                return response
            self._writer.split()
            response.success, response.message = True, f"continuing in {self._writer.files[-1].path}"
        return response

    # ---- parameters of the other vtap nodes --------------------------------------------------------------------
    def _queue_parameter_fetches(self) -> None:
        """Fetch the parameters of every vtap node seen within PARAMETER_FETCH_TIMEOUT_S of the bag's start (a node
        this recorder has not discovered yet, on a loaded machine, is picked up when it appears)."""
        self._fetch_window_end = time.monotonic() + PARAMETER_FETCH_TIMEOUT_S
        self._fetches = []
        self._scan_vtap_nodes()

    def _scan_vtap_nodes(self) -> None:
        me = self.get_fully_qualified_name()
        known = {f.node for f in self._fetches}
        for name, ns in self.get_node_names_and_namespaces():
            fqn = (ns.rstrip("/") + "/" + name) if ns != "/" else "/" + name
            if name.startswith("vtap_") and fqn not in known and fqn != me and name != "vtap_run":
                self._fetches.append(_ParameterFetch(node=fqn, deadline=self._fetch_window_end))

    def _fetch_parameters(self) -> None:
        if time.monotonic() < self._fetch_window_end:
            self._scan_vtap_nodes()
        for fetch in list(self._fetches):
            if fetch.stage == "done":
                continue
            if time.monotonic() > fetch.deadline:
                fetch.stage = "done"
                self.get_logger().warning(f"parameters of {fetch.node} not available; not stored in the bag")
                continue
            if fetch.stage == "wait":
                if fetch.list_client is None:
                    fetch.list_client = self.create_client(ListParameters, f"{fetch.node}/list_parameters",
                                                           callback_group=self._service_group)
                    fetch.get_client = self.create_client(GetParameters, f"{fetch.node}/get_parameters",
                                                          callback_group=self._service_group)
                if not (fetch.list_client.service_is_ready() and fetch.get_client.service_is_ready()):
                    fetch.ready_since = 0.0
                    continue
                fetch.ready_since = fetch.ready_since or time.monotonic()
                if time.monotonic() - fetch.ready_since >= PARAMETER_SETTLE_S:
                    self._send_list(fetch)
            elif time.monotonic() - fetch.sent_at > PARAMETER_RETRY_S:
                if fetch.stage == "listing":
                    self._send_list(fetch)
                else:
                    self._send_get(fetch)

    def _send_list(self, fetch: _ParameterFetch) -> None:
        fetch.stage, fetch.sent_at = "listing", time.monotonic()
        future = fetch.list_client.call_async(ListParameters.Request())
        future.add_done_callback(lambda f: self._on_listed(fetch, f))

    def _send_get(self, fetch: _ParameterFetch) -> None:
        fetch.stage, fetch.sent_at = "getting", time.monotonic()
        future = fetch.get_client.call_async(GetParameters.Request(names=fetch.names))
        future.add_done_callback(lambda f: self._on_got(fetch, f))

    def _on_listed(self, fetch: _ParameterFetch, future) -> None:
        if fetch.stage != "listing" or future.result() is None:
            return  # an answer to a request already sent again, or none
        fetch.names = list(future.result().result.names)
        self._send_get(fetch)

    def _on_got(self, fetch: _ParameterFetch, future) -> None:
        if fetch.stage != "getting" or future.result() is None:
            return
        fetch.stage = "done"
        names = fetch.names or []
        values = future.result().values
        data = {n: _yaml_value(parameter_value_to_python(v)) for n, v in zip(names, values, strict=False)}
        with self._lock:
            if self._writer is not None:
                self._writer.add_metadata("vtap_parameters" + fetch.node, data)


def _yaml_value(value) -> str:
    if isinstance(value, str):
        return value
    return yaml.safe_dump(list(value) if not isinstance(value, (int, float, bool)) else value,
                          default_flow_style=True).strip().removesuffix("...").strip()


def _parameters_of(node: Node) -> Dict[str, str]:
    return {name: _yaml_value(p.value) for name, p in sorted(node._parameters.items())}


def _provenance() -> Dict[str, str]:
    info = {"ros_distro": os.environ.get("ROS_DISTRO", "jazzy"),
            "rmw_implementation": rclpy.get_rmw_implementation_identifier(),
            "hostname": socket.gethostname(), "recorder": "vtap_recorder 0.1.0"}
    try:
        import vtap_engine

        info["engine_version"] = str(vtap_engine.__version__)
    except Exception as exc:  # noqa: BLE001 -- provenance is best effort, the recording is not
        info["engine_version"] = f"unknown ({type(exc).__name__})"
    return info


def main(args=None) -> None:
    with ros_node(RecorderNode, args) as node:
        # Single-threaded on purpose: rclpy's MultiThreadedExecutor costs several times more per callback (measured
        # on this machine under load: < 330 vs 770-1070 raw messages/s), and a recorder that falls behind loses
        # samples once the publishers' keep-last histories move on. Stop drains by itself (_on_stop).
        rclpy.spin(node, SingleThreadedExecutor())


if __name__ == "__main__":
    main()
