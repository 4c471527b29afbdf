"""Shared fixtures of the system tests: every test run gets its own ROS domain, localhost-only discovery."""
import os
import pathlib
import random
import subprocess
import sys

import pytest

REPO = pathlib.Path(__file__).resolve().parent.parent


def _import_rosidl_quietly() -> None:
    # rclpy imports rosidl_generator_py on the first type-support lookup, which imports lark, which imports the
    # deprecated sre_parse and sre_constants: under -W error those DeprecationWarnings would fail every in-process
    # ROS client. Not ours to fix; import it once here with just those warnings silenced.
    import warnings

    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", message="module 'sre_.*' is deprecated", category=DeprecationWarning)
        import rosidl_generator_py  # noqa: F401


_import_rosidl_quietly()

from vtap_bringup.ros_environment import domain_is_quiet as _domain_is_quiet  # noqa: E402 (after the quiet import)


def _isolate_ros() -> None:
    # A domain of our own per test run, so tests never see (or disturb) other ROS traffic on this machine, and
    # discovery that never leaves localhost. Set at import time so that every child process inherits it.
    os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
    os.environ.pop("ROS_STATIC_PEERS", None)
    os.environ.setdefault("AMENT_PREFIX_PATH", sys.prefix)
    os.environ["RERUN_TELEMETRY_ENABLED"] = "false"
    if "VTAP_TEST_ROS_DOMAIN_ID" not in os.environ:
        candidates = random.SystemRandom().sample(range(1, 101), 5)
        chosen = next((d for d in candidates if _domain_is_quiet(d)), candidates[-1])
        os.environ["VTAP_TEST_ROS_DOMAIN_ID"] = str(chosen)
    worker = os.environ.get("PYTEST_XDIST_WORKER", "")  # "gw<k>" under pytest -n: the workers run tests at once
    if worker.startswith("gw"):  # each its own domain (the workers inherit the controller's)
        base = int(os.environ["VTAP_TEST_ROS_DOMAIN_ID"])
        os.environ["VTAP_TEST_ROS_DOMAIN_ID"] = str((base - 1 + int(worker[2:])) % 100 + 1)
    os.environ["ROS_DOMAIN_ID"] = os.environ["VTAP_TEST_ROS_DOMAIN_ID"]


_isolate_ros()


@pytest.fixture
def run_peer():
    """Start a Python peer process from tests/ros_peers; all are terminated at the end of the test."""
    procs = []

    def start(script: str, *args: str) -> subprocess.Popen:
        proc = subprocess.Popen(
            [sys.executable, str(REPO / "tests" / "ros_peers" / script), *args],
            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
        )
        procs.append(proc)
        return proc

    yield start
    for proc in procs:
        if proc.poll() is None:
            proc.terminate()
            try:
                proc.wait(timeout=10)
            except subprocess.TimeoutExpired:
                proc.kill()
                proc.wait()
        for stream in (proc.stdout, proc.stderr):
            if stream is not None:
                stream.close()


@pytest.fixture(scope="module")
def lab(tmp_path_factory):
    """The node set (sim + tapper processes, supervised) and a client node of the test's own; `lab.nodes` is the
    NodeSet (to kill or inspect a node)."""
    from vtap_bringup.experiment_client import ExperimentClient
    from vtap_bringup.supervisor import NodeSet

    logs = tmp_path_factory.mktemp("node_logs")
    nodes = NodeSet(["sim", "tapper"], log_dir=logs).start()
    client = None
    try:
        client = ExperimentClient(check=nodes.check)
        client.wait_for_nodes(timeout_s=60.0)
        client.nodes = nodes
        yield client
    finally:
        if client is not None:
            client.close()
        nodes.stop()
