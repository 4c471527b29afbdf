"""The vtap_player node: republishes a recorded bag onto its ROS topics, timed as it was recorded.

Messages go out in log-time (receive-time) order, spaced as recorded divided by `rate`, each published raw (the
recorded CDR bytes) with the QoS its publisher offered (durability, reliability; depth at least queue_depth for
volatile topics so a burst is not dropped). The recorded /clock (the simulation's sim time) is republished like any
topic, so nodes with use_sim_time see the experiment's time again; with clock_hz > 0 the player instead publishes
the bag's own time on /clock at that rate and leaves the recorded /clock out.

Services (std_srvs/Trigger): vtap/player/pause, vtap/player/resume, vtap/player/toggle_pause. `vtap play` also maps
the space bar to toggle_pause when it runs in a terminal.
"""
from __future__ import annotations

import pathlib
import re
import threading
import time
from typing import Dict, Optional

from rclpy.duration import Duration
from rclpy.executors import MultiThreadedExecutor
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from rosgraph_msgs.msg import Clock
from std_srvs.srv import Trigger

from vtap_recorder import bag_reader, definitions
from vtap_recorder import qos as qos_util
from vtap_ros_util.node_process import ros_node
from vtap_ros_util.parameters import bool_param, float_param, int_param, string_param, strings_param

CLOCK_QOS = QoSProfile(depth=1, reliability=ReliabilityPolicy.BEST_EFFORT, durability=DurabilityPolicy.VOLATILE)


class PlayerNode(Node):
    """Plays one bag (parameter bag_path) from start_offset_s at rate, once or in a loop."""

    def __init__(self, **node_kwargs) -> None:
        super().__init__("vtap_player", **node_kwargs)
        self.declare_parameter("bag_path", "", string_param("the bag: a directory with metadata.yaml, or an .mcap",
                                                            read_only=True))
        self.declare_parameter("rate", 1.0, float_param("playback speed factor (2 = twice as fast)", 0.01, 1000.0))
        self.declare_parameter("start_offset_s", 0.0, float_param(
            "start this far after the bag's first message (receive time)", 0.0, 1e7, read_only=True))
        self.declare_parameter("loop", False, bool_param("start again at the end", read_only=True))
        self.declare_parameter("clock_hz", 0.0, float_param(
            "0 = republish the recorded /clock; > 0 = publish the bag's time on /clock at this rate instead",
            0.0, 10000.0, read_only=True))
        self.declare_parameter("topics", [".*"], strings_param("regular expressions (full match) of topics to play",
                                                               read_only=True))
        self.declare_parameter("exclude_topics", [""], strings_param("regular expressions of topics not played",
                                                                     read_only=True))
        self.declare_parameter("start_paused", False, bool_param("wait for resume/toggle_pause before the first "
                                                                 "message", read_only=True))
        self.declare_parameter("delay_s", 0.5, float_param(
            "wait this long after creating the publishers (discovery) before the first message", 0.0, 600.0,
            read_only=True))
        self.declare_parameter("wait_for_subscribers_s", 0.0, float_param(
            "wait up to this long until every played topic has a subscriber", 0.0, 600.0, read_only=True))
        self.declare_parameter("queue_depth", 1000, int_param("publisher history depth of volatile topics",
                                                              1, 100000, read_only=True))

        path = self.get_parameter("bag_path").value
        if not path:
            raise ValueError("bag_path: empty (give the bag directory or .mcap file to play)")
        self.bag = pathlib.Path(path)
        self.info = bag_reader.info(self.bag)  # raises BagError with a clear message
        self.rate = float(self.get_parameter("rate").value)
        self.loop = bool(self.get_parameter("loop").value)
        self.clock_hz = float(self.get_parameter("clock_hz").value)
        offset_s = float(self.get_parameter("start_offset_s").value)
        duration_s = (self.info.end_ns - self.info.start_ns) / 1e9
        if offset_s > duration_s:
            raise ValueError(f"start_offset_s: {offset_s:g} s is past the end of the bag (allowed [0, "
                             f"{duration_s:.3f}] s)")
        self.start_ns = self.info.start_ns + int(offset_s * 1e9)
        include = [re.compile(p) for p in self.get_parameter("topics").value if p]
        exclude = [re.compile(p) for p in self.get_parameter("exclude_topics").value if p]
        if self.clock_hz > 0:
            exclude.append(re.compile("/clock"))

        self._cond = threading.Condition()
        self._paused = bool(self.get_parameter("start_paused").value)
        self._bag_anchor_ns = self.start_ns
        self._wall_anchor = time.monotonic()
        self._started = False
        self._stopping = False
        self.published = 0
        self.published_per_topic: Dict[str, int] = {}
        self.done = threading.Event()

        depth = int(self.get_parameter("queue_depth").value)
        self._topic_pubs: Dict[str, object] = {}
        for topic in self.info.topics:
            if not any(p.fullmatch(topic.name) for p in include) or any(p.fullmatch(topic.name) for p in exclude):
                continue
            try:
                msg_type = definitions.message_class(topic.type)
            except (definitions.DefinitionNotFound, ImportError, ValueError) as exc:
                self.get_logger().warning(f"not playing {topic.name}: {exc}")
                continue
            qos = qos_util.publisher_qos(qos_util.parse_offered(topic.offered_qos_yaml))
            if qos.durability != DurabilityPolicy.TRANSIENT_LOCAL:
                qos.depth = max(qos.depth, depth)
            self._topic_pubs[topic.name] = self.create_publisher(msg_type, topic.name, qos)
        self._clock_pub = self.create_publisher(Clock, "/clock", CLOCK_QOS) if self.clock_hz > 0 else None
        if self._clock_pub is not None:
            self.create_timer(1.0 / self.clock_hz, self._publish_clock)
        self.create_service(Trigger, "vtap/player/pause", lambda _q, r: self._set_paused(r, True))
        self.create_service(Trigger, "vtap/player/resume", lambda _q, r: self._set_paused(r, False))
        self.create_service(Trigger, "vtap/player/toggle_pause", lambda _q, r: self._set_paused(r, None))
        self._thread = threading.Thread(target=self._play, daemon=True)

    # ---- control -----------------------------------------------------------------------------------------------
    def start(self) -> None:
        self._thread.start()

    def stop(self) -> None:
        with self._cond:
            self._stopping = True
            self._cond.notify_all()

    @property
    def paused(self) -> bool:
        return self._paused

    def toggle_pause(self) -> bool:
        return self._pause(not self._paused)

    def _pause(self, paused: bool) -> bool:
        with self._cond:
            if paused != self._paused:
                now_bag = self.bag_time_ns()
                self._paused = paused
                self._bag_anchor_ns, self._wall_anchor = now_bag, time.monotonic()
                self._cond.notify_all()
            return self._paused

    def _set_paused(self, response: Trigger.Response, paused: Optional[bool]):
        state = self._pause(not self._paused if paused is None else paused)
        response.success = True
        response.message = (f"paused at {(self.bag_time_ns() - self.info.start_ns) / 1e9:.3f} s" if state
                            else "playing")
        self.get_logger().info(response.message)
        return response

    def bag_time_ns(self) -> int:
        """The bag time (receive time of the recording) the playback stands at."""
        if self._paused or not self._started:
            return self._bag_anchor_ns
        return self._bag_anchor_ns + int((time.monotonic() - self._wall_anchor) * 1e9 * self.rate)

    # ---- playback ----------------------------------------------------------------------------------------------
    def _publish_clock(self) -> None:
        if self._started:
            ns = self.bag_time_ns()
            msg = Clock()
            msg.clock.sec, msg.clock.nanosec = ns // 1_000_000_000, ns % 1_000_000_000
            self._clock_pub.publish(msg)

    def _wait_until(self, bag_ns: int) -> bool:
        """Block until the playback clock reaches bag_ns (paused time does not count); False when stopping."""
        with self._cond:
            while not self._stopping:
                if self._paused:
                    self._cond.wait(0.1)
                    continue
                due = self._wall_anchor + (bag_ns - self._bag_anchor_ns) / 1e9 / self.rate
                wait = due - time.monotonic()
                if wait <= 0:
                    return True
                self._cond.wait(min(wait, 0.1))
            return False

    def _wait_for_discovery(self) -> None:
        time.sleep(float(self.get_parameter("delay_s").value))
        limit = float(self.get_parameter("wait_for_subscribers_s").value)
        deadline = time.monotonic() + limit
        while limit > 0 and time.monotonic() < deadline and not self._stopping:
            if all(p.get_subscription_count() > 0 for p in self._topic_pubs.values()):
                time.sleep(0.2)  # matched one way; give the other direction a moment
                break
            time.sleep(0.05)

    def _play(self) -> None:
        try:
            self._wait_for_discovery()
            topics = list(self._topic_pubs)
            while not self._stopping:
                with self._cond:
                    self._bag_anchor_ns, self._wall_anchor = self.start_ns, time.monotonic()
                    self._started = True
                for msg in bag_reader.read_messages(self.bag, topics=topics, start_ns=self.start_ns):
                    if not self._wait_until(msg.log_time_ns):
                        return
                    self._topic_pubs[msg.topic].publish(msg.data)
                    self.published += 1
                    self.published_per_topic[msg.topic] = self.published_per_topic.get(msg.topic, 0) + 1
                if not self.loop:
                    break
            for pub in self._topic_pubs.values():
                pub.wait_for_all_acked(Duration(seconds=2))
        except Exception as exc:  # noqa: BLE001 -- reported, then the player ends
            self.get_logger().error(f"playback failed: {type(exc).__name__}: {exc}")
        finally:
            self.done.set()


def main(args=None) -> None:
    with ros_node(PlayerNode, args) as node:
        executor = MultiThreadedExecutor(num_threads=2)
        executor.add_node(node)
        node.start()
        while not node.done.is_set():
            executor.spin_once(timeout_sec=0.1)
        node.get_logger().info(f"played {node.published} messages")


if __name__ == "__main__":
    main()
