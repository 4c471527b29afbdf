"""Shared fixtures of the system tests: every test run gets its own ROS domain, localhost-only discovery."""
import os
import pathlib
import random
import subprocess
import sys

import pytest

REPO = pathlib.Path(__file__).resolve().parent.parent


def _isolate_ros() -> None:
    # A domain of our own per test run, so tests never see (or disturb) other ROS traffic on this machine, and
    # discovery that never leaves localhost. Set at import time so that every child process inherits it.
    if "VTAP_TEST_ROS_DOMAIN_ID" not in os.environ:
        os.environ["VTAP_TEST_ROS_DOMAIN_ID"] = str(random.SystemRandom().randint(1, 100))
    os.environ["ROS_DOMAIN_ID"] = os.environ["VTAP_TEST_ROS_DOMAIN_ID"]
    os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
    os.environ.pop("ROS_STATIC_PEERS", None)
    os.environ.setdefault("AMENT_PREFIX_PATH", sys.prefix)
    os.environ["RERUN_TELEMETRY_ENABLED"] = "false"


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
