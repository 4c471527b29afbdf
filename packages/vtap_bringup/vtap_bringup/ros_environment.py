"""Make a venv-installed ROS 2 usable without sourcing a setup script.

The ROS wheels and vtap_interfaces are installed into the venv prefix, so the ament index lives there too.
AMENT_PREFIX_PATH is unset on a fresh shell and ament_index lookups then raise; default it to the venv prefix.
Benchmarks and tests isolate themselves from other ROS traffic on the machine (isolate_ros: own domain, localhost).
"""
import os
import sys


def ensure_ament_prefix_path() -> None:
    """Add this interpreter's prefix to AMENT_PREFIX_PATH if it is missing (child processes inherit it)."""
    current = [p for p in os.environ.get("AMENT_PREFIX_PATH", "").split(os.pathsep) if p]
    if sys.prefix not in current:
        os.environ["AMENT_PREFIX_PATH"] = os.pathsep.join([sys.prefix, *current])


def domain_is_quiet(domain_id: int, listen_s: float = 0.8) -> bool:
    """No other ROS node is visible on this domain (localhost discovery) for listen_s. (Other agents on this
    machine run the same suites and benchmarks; a random domain alone collides now and then.)"""
    import time

    import rclpy

    context = rclpy.Context()
    rclpy.init(context=context, domain_id=domain_id)
    try:
        node = rclpy.create_node("vtap_domain_probe", context=context)
        deadline = time.monotonic() + listen_s
        while time.monotonic() < deadline:
            if len(node.get_node_names()) > 1:
                return False
            time.sleep(0.05)
        node.destroy_node()
        return True
    finally:
        rclpy.shutdown(context=context)


def isolate_ros(domain_id: int | None = None) -> int:
    """Localhost-only discovery and a ROS domain of our own for this process and its children: domain_id, else
    VTAP_TEST_ROS_DOMAIN_ID (the test run's), else a quiet one of 5 random candidates in 1..100. Returns it."""
    import random

    os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
    os.environ.pop("ROS_STATIC_PEERS", None)
    ensure_ament_prefix_path()
    if domain_id is None and "VTAP_TEST_ROS_DOMAIN_ID" in os.environ:
        domain_id = int(os.environ["VTAP_TEST_ROS_DOMAIN_ID"])
    if domain_id is None:
        candidates = random.SystemRandom().sample(range(1, 101), 5)
        domain_id = next((d for d in candidates if domain_is_quiet(d)), candidates[-1])
    os.environ["ROS_DOMAIN_ID"] = str(int(domain_id))
    return int(domain_id)
