"""Raw-subscription throughput of rclpy's executors, side by side (why the recorder is single-threaded).

    .venv/bin/python scripts/bench_executors.py [MESSAGES] [ROUNDS]     (default 20000 messages, 2 rounds)

A publisher process sends MESSAGES PackingMetrics as fast as it can (reliable, depth = MESSAGES, so nothing is
dropped); a subscriber process with a raw subscription and five idle timers (a recorder's shape) counts them under
each executor in turn (A B A B) and prints messages/s. Own ROS_DOMAIN_ID (default 92), localhost discovery.
"""
import os
import subprocess
import sys
import time

SUBSCRIBER = r'''
import sys, time, rclpy
from rclpy.qos import QoSProfile, ReliabilityPolicy
from vtap_interfaces.msg import PackingMetrics
kind, expected = sys.argv[1], int(sys.argv[2])
rclpy.init()
node = rclpy.create_node("bench_executors_sub")
state = {"n": 0, "t0": 0.0}
class Done(Exception):
    pass
def on_message(data):
    if state["n"] == 0:
        state["t0"] = time.monotonic()
    state["n"] += 1
    if state["n"] == expected:
        raise Done
for _ in range(5):
    node.create_timer(0.2, lambda: None)
node.create_subscription(PackingMetrics, "/bench_executors", on_message,
                         QoSProfile(depth=expected, reliability=ReliabilityPolicy.RELIABLE), raw=True)
from rclpy.executors import MultiThreadedExecutor, SingleThreadedExecutor
executor = MultiThreadedExecutor(num_threads=2) if kind == "multi" else SingleThreadedExecutor()
executor.add_node(node)
print("ready", flush=True)
try:
    executor.spin()
except Done:
    print(f"{expected / (time.monotonic() - state['t0']):.0f}", flush=True)
'''

PUBLISHER = r'''
import sys, time, rclpy
from rclpy.qos import QoSProfile, ReliabilityPolicy
from vtap_interfaces.msg import PackingMetrics
n = int(sys.argv[1])
rclpy.init()
node = rclpy.create_node("bench_executors_pub")
qos = QoSProfile(depth=n, reliability=ReliabilityPolicy.RELIABLE)
pub = node.create_publisher(PackingMetrics, "/bench_executors", qos)
while pub.get_subscription_count() == 0:
    time.sleep(0.05)
time.sleep(0.5)
for i in range(n):
    pub.publish(PackingMetrics(tap_index=i))
time.sleep(600)  # keep the history alive until the subscriber has everything
'''


def one_run(kind: str, messages: int, timeout_s: float) -> str:
    sub = subprocess.Popen([sys.executable, "-c", SUBSCRIBER, kind, str(messages)], stdout=subprocess.PIPE, text=True)
    try:
        sub.stdout.readline()  # "ready"
        pub = subprocess.Popen([sys.executable, "-c", PUBLISHER, str(messages)])
        try:
            t0 = time.monotonic()
            line = ""
            while time.monotonic() - t0 < timeout_s and sub.poll() is None:
                time.sleep(0.1)
            if sub.poll() is not None:
                line = sub.stdout.read().strip()
            return f"{line} msg/s" if line else f"< {messages / timeout_s:.0f} msg/s (not done in {timeout_s:.0f} s)"
        finally:
            pub.kill()
            pub.wait()
    finally:
        sub.kill()
        sub.wait()


def main() -> int:
    messages = int(sys.argv[1]) if len(sys.argv) > 1 else 20000
    rounds = int(sys.argv[2]) if len(sys.argv) > 2 else 2
    os.environ.setdefault("ROS_DOMAIN_ID", "92")
    os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
    for r in range(rounds):
        for kind in ("multi", "single"):
            print(f"round {r + 1}: {kind:6s} {one_run(kind, messages, 90.0)}  (load {os.getloadavg()[0]:.1f})",
                  flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
