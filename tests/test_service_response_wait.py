"""A vtap node's service responses wait for the client's side of discovery (vtap_ros_util.service_profile).

rmw_fastrtps sends a response only once the server's response writer has matched the client's response reader, and
waits for that up to the writer's max_blocking_time; the race it covers (a request that arrives before the reader is
matched) is too rare to provoke on demand. What can be made every time is a client whose response reader never
matches (TRANSIENT_LOCAL against the server's VOLATILE writer): the server then waits the whole max_blocking_time,
holding its callback group, so a second request to a service of the same group (the node's parameter services) is
answered only after it. That wait is measured on a real tapper node process: 2 s with vtap's profile (Fast DDS's
own default, 100 ms, dropped responses under load), and a profiles file of the user's is used instead of vtap's.
"""
import os
import time

import pytest
import rclpy
from rcl_interfaces.srv import GetParameters, ListParameters
from rclpy.executors import SingleThreadedExecutor
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy

from vtap_bringup.supervisor import NodeSet
from vtap_ros_util.service_profile import PROFILES_ENV

NODE = "/vtap_tapper"
GAP_S = 0.2  # between the unanswerable request and the probe: the former surely arrives first
ATTEMPTS = 4  # the unanswerable client's request side is discovered like any other: a first request may find none


def held_for_s(log_dir) -> float:
    """Seconds from an unanswerable request to the answer of a probe sent GAP_S after it, on the tapper node."""
    context = rclpy.Context()
    rclpy.init(context=context)
    node = rclpy.create_node("vtap_response_wait_probe", context=context)
    executor = SingleThreadedExecutor(context=context)
    executor.add_node(node)
    try:
        probe = node.create_client(GetParameters, f"{NODE}/get_parameters")
        never_matched = node.create_client(ListParameters, f"{NODE}/list_parameters", qos_profile=QoSProfile(
            depth=10, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL))
        deadline = time.monotonic() + 60.0
        while not probe.service_is_ready():
            assert time.monotonic() < deadline, f"{NODE} did not come up; its log: {log_dir}"
            executor.spin_once(timeout_sec=0.1)
        warm = probe.call_async(GetParameters.Request(names=["use_sim_time"]))  # the probe's own discovery done
        executor.spin_until_future_complete(warm, timeout_sec=30.0)
        assert warm.done(), "the tapper node did not answer a plain request"
        for _ in range(ATTEMPTS):
            start = time.monotonic()
            never_matched.call_async(ListParameters.Request())
            time.sleep(GAP_S)
            answer = probe.call_async(GetParameters.Request(names=["use_sim_time"]))
            executor.spin_until_future_complete(answer, timeout_sec=30.0)
            assert answer.done(), "the probe was not answered within 30 s"
            held = time.monotonic() - start
            if held > GAP_S + 0.15:  # the request was held; else it was sent before its writer had matched: again
                break
        return held
    finally:
        executor.shutdown()
        node.destroy_node()
        rclpy.try_shutdown(context=context)


def run_tapper(tmp_path, profiles_file=None) -> float:
    with pytest.MonkeyPatch.context() as env:
        env.delenv(PROFILES_ENV, raising=False)
        if profiles_file is not None:
            env.setenv(PROFILES_ENV, str(profiles_file))
        nodes = NodeSet(["tapper"], log_dir=tmp_path / "logs").start()
    try:
        held = held_for_s(tmp_path / "logs")
        nodes.check()
    finally:
        nodes.stop()
    log = (tmp_path / "logs" / "tapper.log").read_text()
    assert "failed to send response (timeout)" in log, log  # the unanswerable request reached the node
    return held


def test_a_response_waits_two_seconds_for_the_clients_reader(tmp_path):
    held = run_tapper(tmp_path)
    # 2 s of max_blocking_time, plus the probe's own round trip; Fast DDS's default would give ~0.1 s
    assert 1.9 <= held <= 6.0, held


def test_a_profiles_file_of_the_users_is_used_instead(tmp_path):
    own = tmp_path / "own_profiles.xml"
    own.write_text("""<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles"><profiles>
  <data_writer profile_name="service"><qos><reliability>
    <max_blocking_time><sec>0</sec><nanosec>500000000</nanosec></max_blocking_time>
  </reliability></qos></data_writer>
</profiles></dds>
""")
    held = run_tapper(tmp_path, own)
    assert 0.45 <= held <= 1.5, held


def test_the_installed_profile_gives_service_writers_two_seconds():
    import xml.etree.ElementTree as ET

    from vtap_ros_util.service_profile import PROFILE_FILE

    ns = {"dds": "http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles"}
    writer = ET.parse(PROFILE_FILE).getroot().find("dds:profiles/dds:data_writer[@profile_name='service']", ns)
    wait = writer.find("dds:qos/dds:reliability/dds:max_blocking_time", ns)
    assert (wait.findtext("dds:sec", namespaces=ns), wait.findtext("dds:nanosec", namespaces=ns)) == ("2", "0")


def test_the_profile_is_set_only_for_fast_dds_and_only_when_the_user_has_none(monkeypatch):
    from vtap_ros_util.service_profile import PROFILE_FILE, use_service_profile

    monkeypatch.delenv(PROFILES_ENV, raising=False)
    monkeypatch.setenv("RMW_IMPLEMENTATION", "rmw_cyclonedds_cpp")
    assert use_service_profile() is None and PROFILES_ENV not in os.environ
    monkeypatch.delenv("RMW_IMPLEMENTATION")
    assert use_service_profile() == str(PROFILE_FILE)
    monkeypatch.setenv(PROFILES_ENV, "/etc/lab/fastdds.xml")
    assert use_service_profile() == "/etc/lab/fastdds.xml"
