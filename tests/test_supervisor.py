"""A node started by the supervisor (vtap_bringup.supervisor.NodeSet) must not outlive it.

`vtap run`, `vtap sila` and the benchmarks start the nodes as child processes and stop them on exit. If the parent
is killed instead (SIGKILL, a crash, a test's timeout), the nodes used to live on, serving /vtap/run_taps on the
domain: the next client then saw two action servers and got answers from the orphan. The supervisor now marks its
children (VTAP_SUPERVISOR_PID) and `vtap node` asks the kernel for a SIGINT when its parent dies.
Real processes and real DDS: the supervisor is a separate Python process, the tapper a real node on the test's
domain, seen through the ROS graph before the supervisor is killed.
"""
import os
import signal
import subprocess
import sys
import textwrap
import time

import rclpy

SUPERVISOR = textwrap.dedent("""
    import sys, time
    from vtap_bringup.supervisor import NodeSet
    nodes = NodeSet(["tapper"]).start()
    print(nodes.nodes[0].proc.pid, flush=True)
    time.sleep(600)
""")


def _node_visible(node, name: str) -> bool:
    return name in node.get_node_names()


def _wait(predicate, timeout_s: float) -> bool:
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        if predicate():
            return True
        time.sleep(0.1)
    return predicate()


def _alive(pid: int) -> bool:
    try:
        with open(f"/proc/{pid}/stat", encoding="ascii") as f:
            return f.read().split(")")[-1].split()[0] != "Z"  # a zombie has ended
    except FileNotFoundError:
        return False


def test_a_killed_supervisor_leaves_no_node_behind():
    supervisor = subprocess.Popen([sys.executable, "-c", SUPERVISOR], stdout=subprocess.PIPE, text=True)
    tapper_pid = int(supervisor.stdout.readline())
    context = rclpy.Context()
    rclpy.init(context=context, domain_id=int(os.environ["ROS_DOMAIN_ID"]))
    try:
        probe = rclpy.create_node("vtap_supervisor_probe", context=context)
        try:
            # the node is up (and so past its start-up) before its supervisor goes
            assert _wait(lambda: _node_visible(probe, "vtap_tapper"), 60.0), "the tapper node did not come up"
            supervisor.send_signal(signal.SIGKILL)
            supervisor.wait(timeout=10)
            assert _wait(lambda: not _alive(tapper_pid), 30.0), "the tapper outlived its killed supervisor"
        finally:
            probe.destroy_node()
    finally:
        rclpy.shutdown(context=context)
        if supervisor.poll() is None:
            supervisor.kill()
            supervisor.wait()
        supervisor.stdout.close()
        if _alive(tapper_pid):
            os.kill(tapper_pid, signal.SIGKILL)
