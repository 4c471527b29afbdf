"""A peer that publishes a known number of messages on vtap's topics, for the recorder tests.

    known_count_publisher.py COUNT RATE_HZ [--wait-subscribers S]

Topics (each message carries its index, so a reader can check order and completeness):
  /vtap/packing_metrics   vtap_interfaces/PackingMetrics  reliable, volatile, depth 100  (tap_index = i)
  /vtap/particles         sensor_msgs/PointCloud2         reliable, volatile, depth 2    (width = i, 400 grains)
  /vtap/run_taps/_action/feedback  RunTaps_FeedbackMessage reliable (tap_index = i), every 2nd round
  /diagnostics            diagnostic_msgs/DiagnosticArray  reliable, every 10th round (status[0].message = str(i))
  /vtap/tap_report        vtap_interfaces/TapReport        reliable, transient_local, depth 1: once, at the end
  /clock                  rosgraph_msgs/Clock              best effort (not counted: may drop by contract)
It waits until every reliable publisher has a subscriber (up to --wait-subscribers s, else exits 3 without
publishing), publishes COUNT rounds at
RATE_HZ, prints one line `published topic=count ...` and keeps running (transient_local) until terminated.
"""
import argparse
import sys
import time

import rclpy
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from rclpy.duration import Duration
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import PointCloud2, PointField
from vtap_interfaces.action import RunTaps
from vtap_interfaces.msg import PackingMetrics, TapReport

RELIABLE = ReliabilityPolicy.RELIABLE


def main() -> int:
    parser = argparse.ArgumentParser()
    parser.add_argument("count", type=int)
    parser.add_argument("rate_hz", type=float)
    # generous: a recorder starting cold on a loaded 2-core machine took more than 20 s to subscribe
    parser.add_argument("--wait-subscribers", type=float, default=120.0)
    args = parser.parse_args()
    rclpy.init()
    node = Node("known_count_publisher")
    pubs = {
        "/vtap/packing_metrics": node.create_publisher(PackingMetrics, "/vtap/packing_metrics",
                                                       QoSProfile(depth=100, reliability=RELIABLE)),
        "/vtap/particles": node.create_publisher(PointCloud2, "/vtap/particles", QoSProfile(depth=2,
                                                                                           reliability=RELIABLE)),
        "/vtap/run_taps/_action/feedback": node.create_publisher(
            RunTaps.Impl.FeedbackMessage, "/vtap/run_taps/_action/feedback", QoSProfile(depth=10,
                                                                                      reliability=RELIABLE)),
        "/diagnostics": node.create_publisher(DiagnosticArray, "/diagnostics", QoSProfile(depth=10,
                                                                                         reliability=RELIABLE)),
        "/vtap/tap_report": node.create_publisher(TapReport, "/vtap/tap_report", QoSProfile(
            depth=1, reliability=RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL)),
    }
    clock_pub = node.create_publisher(Clock, "/clock", QoSProfile(depth=1, reliability=ReliabilityPolicy.BEST_EFFORT))
    executor = SingleThreadedExecutor()
    executor.add_node(node)
    deadline = time.monotonic() + args.wait_subscribers
    while time.monotonic() < deadline and not all(p.get_subscription_count() > 0 for p in pubs.values()):
        executor.spin_once(timeout_sec=0.05)
    if not all(p.get_subscription_count() > 0 for p in pubs.values()):
        missing = [t for t, p in pubs.items() if p.get_subscription_count() == 0]
        print(f"no subscriber after {args.wait_subscribers} s on {', '.join(missing)}: nothing published",
              file=sys.stderr, flush=True)
        return 3  # publishing into the void would make the counts meaningless
    time.sleep(0.5)  # matched here; let the other side finish matching too
    counts = {topic: 0 for topic in pubs}
    fields = [PointField(name=n, offset=4 * k, datatype=PointField.FLOAT32, count=1)
              for k, n in enumerate(("x", "y", "z", "radius", "vx", "vy", "vz"))]
    fields.append(PointField(name="species", offset=28, datatype=PointField.UINT32, count=1))
    blob = bytes(range(256)) * 51
    period = 1.0 / args.rate_hz
    start = time.monotonic()
    for i in range(args.count):
        metrics = PackingMetrics(tap_index=i, particle_count=400, bulk_packing_fraction=0.6 + 1e-6 * i)
        metrics.header.frame_id = "container"
        metrics.layer_edges_m = [0.0, 0.001 * (i + 1)]
        metrics.layer_packing_fraction = [0.5]
        pubs["/vtap/packing_metrics"].publish(metrics)
        counts["/vtap/packing_metrics"] += 1
        cloud = PointCloud2(height=1, width=i, fields=fields, is_bigendian=False, point_step=32, row_step=32 * i,
                            is_dense=True)
        cloud.header.frame_id = "world"
        cloud.data = blob[i % 7: i % 7 + 32 * (i % 401)]
        cloud.width = len(cloud.data) // 32
        cloud.row_step = len(cloud.data)
        pubs["/vtap/particles"].publish(cloud)
        counts["/vtap/particles"] += 1
        if i % 2 == 0:
            fb = RunTaps.Impl.FeedbackMessage()
            fb.feedback.tap_index = i
            fb.feedback.sim_time_s = 0.25 * i
            pubs["/vtap/run_taps/_action/feedback"].publish(fb)
            counts["/vtap/run_taps/_action/feedback"] += 1
        if i % 10 == 0:
            diag = DiagnosticArray(status=[DiagnosticStatus(name="known_count_publisher", message=str(i))])
            pubs["/diagnostics"].publish(diag)
            counts["/diagnostics"] += 1
        clock = Clock()
        clock.clock.sec, clock.clock.nanosec = i // 1000, (i % 1000) * 1_000_000
        clock_pub.publish(clock)
        executor.spin_once(timeout_sec=0)
        delay = start + (i + 1) * period - time.monotonic()
        if delay > 0:
            time.sleep(delay)
    pubs["/vtap/tap_report"].publish(TapReport(method="known_count", total_taps=args.count, hausner_ratio=1.25,
                                               reading_taps=[args.count], reading_volumes_m3=[1e-6]))
    counts["/vtap/tap_report"] += 1
    for pub in pubs.values():
        pub.wait_for_all_acked(Duration(seconds=5))
    print("published " + " ".join(f"{t}={n}" for t, n in counts.items()), flush=True)
    try:
        executor.spin()
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    return 0


if __name__ == "__main__":
    sys.exit(main())
