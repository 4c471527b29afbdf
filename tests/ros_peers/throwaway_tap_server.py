"""A throwaway peer for the foundation test: publishes PackingMetrics and serves RunTaps with made-up physics.

It only proves that our interfaces travel between processes over real DDS; the real tapper is vtap_tapper.
"""
import math
import sys
import time

from rclpy.action import ActionServer
from rclpy.executors import MultiThreadedExecutor
from rclpy.node import Node
from vtap_interfaces.action import RunTaps
from vtap_interfaces.msg import PackingMetrics
from vtap_ros_util.node_process import ros_node


TAP_DURATION_S = 0.05


class ThrowawayTapServer(Node):
    def __init__(self) -> None:
        super().__init__("throwaway_tap_server")
        self._publisher = self.create_publisher(PackingMetrics, "packing_metrics", 10)
        self._sequence = 0
        self.create_timer(0.05, self._publish_metrics)
        self._action_server = ActionServer(self, RunTaps, "run_taps", self._execute)

    def _publish_metrics(self) -> None:
        msg = PackingMetrics()
        msg.header.stamp = self.get_clock().now().to_msg()
        msg.header.frame_id = "container"
        msg.tap_index = self._sequence
        msg.particle_count = 1234
        msg.bulk_packing_fraction = 0.6
        msg.layer_edges_m = [0.0, 0.001, 0.002]
        msg.layer_packing_fraction = [0.55, 0.61]
        self._publisher.publish(msg)
        self._sequence += 1

    def _execute(self, goal_handle) -> RunTaps.Result:
        count = goal_handle.request.tap_count
        result = RunTaps.Result()
        for tap in range(1, count + 1):
            feedback = RunTaps.Feedback()
            feedback.tap_index = tap
            feedback.taps_planned = count
            feedback.packing_fraction = 0.6 + 0.04 * (1.0 - math.exp(-tap / 5.0))
            goal_handle.publish_feedback(feedback)
            # A tap takes time on a real machine; rclpy's action client also drops feedback that arrives after the
            # goal's terminal status, so a burst followed at once by the result would lose the last ones.
            time.sleep(TAP_DURATION_S)
            result.tap_index.append(tap)
            result.packing_fraction.append(feedback.packing_fraction)
        goal_handle.succeed()
        result.success = True
        result.message = f"ran {count} taps"
        result.report.total_taps = count
        return result


def main(args=None) -> int:
    with ros_node(ThrowawayTapServer, args) as node:
        executor = MultiThreadedExecutor()
        executor.add_node(node)
        print("ready", flush=True)
        executor.spin()
    return 0


if __name__ == "__main__":
    sys.exit(main())
