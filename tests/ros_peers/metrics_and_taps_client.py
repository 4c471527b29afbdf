"""The other process of the foundation test: receives one PackingMetrics, runs a RunTaps goal, prints JSON."""
import json
import sys
import time

import rclpy
from rclpy.node import Node
from vtap_bringup.action_client import TrackedActionClient
from vtap_interfaces.action import RunTaps
from vtap_interfaces.msg import PackingMetrics

TIMEOUT_S = 30.0


def main() -> int:
    rclpy.init()
    node = Node("metrics_and_taps_client")
    received = []
    node.create_subscription(PackingMetrics, "packing_metrics", received.append, 10)
    deadline = time.monotonic() + TIMEOUT_S
    while not received and time.monotonic() < deadline:
        rclpy.spin_once(node, timeout_sec=0.1)
    if not received:
        print(json.dumps({"error": "no PackingMetrics received"}), flush=True)
        return 1

    client = TrackedActionClient(node, RunTaps, "run_taps")
    if not client.wait_for_server(timeout_sec=TIMEOUT_S):
        print(json.dumps({"error": "RunTaps server not found"}), flush=True)
        return 1
    feedback = []
    goal = RunTaps.Goal(profile="paper_3mm_4hz", tap_count=int(sys.argv[1]) if len(sys.argv) > 1 else 5)
    send_future = client.send_goal_async(goal, feedback_callback=lambda fb: feedback.append(fb.feedback.tap_index))
    rclpy.spin_until_future_complete(node, send_future, timeout_sec=TIMEOUT_S)
    handle = send_future.result()
    result_future = handle.get_result_async()
    rclpy.spin_until_future_complete(node, result_future, timeout_sec=TIMEOUT_S)
    result = result_future.result().result
    # Feedback travels on its own topic and may still be on its way when the result arrives: drain it.
    drain_deadline = time.monotonic() + 5.0
    while len(feedback) < len(result.tap_index) and time.monotonic() < drain_deadline:
        rclpy.spin_once(node, timeout_sec=0.05)
    msg = received[0]
    print(json.dumps({
        "metrics": {"frame_id": msg.header.frame_id, "particle_count": msg.particle_count,
                    "bulk_packing_fraction": msg.bulk_packing_fraction,
                    "layer_packing_fraction": list(msg.layer_packing_fraction)},
        "accepted": handle.accepted,
        "feedback_taps": feedback,
        "result": {"success": result.success, "message": result.message, "tap_index": list(result.tap_index),
                   "total_taps": result.report.total_taps},
    }), flush=True)
    node.destroy_node()
    rclpy.shutdown()
    return 0


if __name__ == "__main__":
    sys.exit(main())
