"""vtap's action client against two ways rclpy loses an answer: a goal response that arrives while the goal
request is being sent is kept, not dropped with "Ignoring unexpected goal response" (ros2/rclpy#1123), and feedback
still queued when the goal's result arrives reaches the feedback callback, not the void.

The races are made certain instead of rare: the client's handle waits SEND_DELAY_S after sending the request and
before send_goal_async records it, and the server (same process, its own executor thread) answers within that time;
the client does not spin while the server runs a goal, as a client starved on a loaded machine.
"""
import threading
import time

import pytest
import rclpy
from rclpy.action import ActionClient, ActionServer, GoalResponse
from rclpy.executors import MultiThreadedExecutor, SingleThreadedExecutor
from vtap_interfaces.action import Pour, RunTaps

from vtap_bringup.action_client import TrackedActionClient

SEND_DELAY_S = 2.0    # the window in which the server's answer arrives (in-process DDS: milliseconds)
DISCOVERY_S = 1.0     # after wait_for_server, so that the server also sees the client's response reader
TAPS = 7              # feedback messages of one RunTaps goal (the feedback reader keeps the last 10)
GOAL_START_S = 0.5    # the server waits this long before its feedback: the client has its handle by then
DELIVERY_S = 0.5      # after the server finished a goal: its feedback and result reach the starved client's readers


class _SlowSend:
    """The client's rcl handle, but send_goal_request returns SEND_DELAY_S after sending."""

    def __init__(self, handle) -> None:
        self._handle = handle
        self.sent_at = None

    def send_goal_request(self, request):
        sequence_number = self._handle.send_goal_request(request)
        self.sent_at = time.monotonic()
        time.sleep(SEND_DELAY_S)
        return sequence_number

    def __getattr__(self, name):
        return getattr(self._handle, name)


@pytest.fixture
def server():
    context = rclpy.Context()
    rclpy.init(context=context)
    node = rclpy.create_node("race_test_server", context=context)
    answered = []
    finished = threading.Event()  # the server has sent the last RunTaps goal's feedback and result

    def on_goal(_goal) -> GoalResponse:
        answered.append(time.monotonic())
        return GoalResponse.ACCEPT

    def execute(handle):
        handle.succeed()
        return Pour.Result(success=True)

    def run_taps(handle):
        time.sleep(GOAL_START_S)
        for tap in range(1, TAPS + 1):
            handle.publish_feedback(RunTaps.Feedback(tap_index=tap, taps_planned=TAPS))
            time.sleep(0.01)
        handle.succeed()
        finished.set()
        return RunTaps.Result(success=True)

    ActionServer(node, Pour, "race_test/pour", execute_callback=execute, goal_callback=on_goal)
    ActionServer(node, RunTaps, "race_test/run_taps", execute_callback=run_taps)
    executor = MultiThreadedExecutor(num_threads=2, context=context)
    executor.add_node(node)
    thread = threading.Thread(target=executor.spin, daemon=True)
    thread.start()
    yield context, executor, answered, finished
    # the spin thread must be out of its wait before the context goes: a wait set built on a shut-down context
    # raises in that thread (seen once on the loaded machine, when 2 s were not enough for the executor to stop)
    executor.shutdown(timeout_sec=30.0)
    thread.join(timeout=30.0)
    node.destroy_node()
    rclpy.shutdown(context=context)


def _send_during_the_race(server, client_class):
    """(goal future done within 5 s after the send returned, the server answered while the send was held)."""
    context, executor, answered, _ = server
    node = rclpy.create_node(f"race_test_client_{client_class.__name__}", context=context)
    executor.add_node(node)
    try:
        client = client_class(node, Pour, "race_test/pour")
        assert client.wait_for_server(timeout_sec=30.0), "the test's action server was not found"
        time.sleep(DISCOVERY_S)
        slow = client._client_handle = _SlowSend(client._client_handle)
        answered.clear()
        future = client.send_goal_async(Pour.Goal())
        returned_at = time.monotonic()
        deadline = returned_at + 5.0
        while not future.done() and time.monotonic() < deadline:
            time.sleep(0.02)
        in_window = bool(answered) and slow.sent_at <= answered[0] < returned_at
        return future.done(), in_window
    finally:
        executor.remove_node(node)
        node.destroy_node()


def test_a_goal_answered_while_it_is_being_sent_gets_its_handle(server):
    done, in_window = _send_during_the_race(server, TrackedActionClient)
    assert in_window, "the server did not answer while the request was held: the race was not exercised"
    assert done, "the goal's future never completed: the response was dropped"


def test_rclpy_s_own_client_still_drops_that_answer(server):
    # Why TrackedActionClient exists. If this fails, the installed rclpy has the upstream fix (ros2/rclpy#1308):
    # TrackedActionClient can go and ActionClient be used again.
    done, in_window = _send_during_the_race(server, ActionClient)
    assert in_window, "the server did not answer while the request was held: the race was not exercised"
    assert not done, "rclpy's ActionClient kept the early answer: the installed rclpy is fixed"


def _feedback_of_a_starved_client(server, client_class) -> tuple:
    """(feedback tap indices received, whether the result arrived) by a client that only spins when it waits for
    the goal's handle and, once the server has finished the goal, for the result."""
    finished = server[3]
    context = rclpy.Context()
    rclpy.init(context=context)
    node = rclpy.create_node(f"starved_client_{client_class.__name__}", context=context)
    executor = SingleThreadedExecutor(context=context)
    executor.add_node(node)

    def spin_until(done, timeout_s: float = 10.0) -> None:
        deadline = time.monotonic() + timeout_s
        while not done() and time.monotonic() < deadline:
            executor.spin_once(timeout_sec=0.05)
    try:
        client = client_class(node, RunTaps, "race_test/run_taps")
        assert client.wait_for_server(timeout_sec=30.0), "the test's action server was not found"
        time.sleep(DISCOVERY_S)
        feedback = []
        finished.clear()
        sent = client.send_goal_async(RunTaps.Goal(tap_count=TAPS),
                                      feedback_callback=lambda m: feedback.append(m.feedback.tap_index))
        spin_until(sent.done)
        assert sent.done() and sent.result().accepted, "the test's goal was not accepted"
        result = sent.result().get_result_async()
        assert finished.wait(timeout=60.0), "the test's server did not finish the goal"
        time.sleep(DELIVERY_S)
        spin_until(result.done)
        spin_until(lambda: False, timeout_s=0.5)  # anything still arriving would be handled (and dropped) now
        return feedback, result.done()
    finally:
        executor.remove_node(node)
        node.destroy_node()
        rclpy.shutdown(context=context)


def test_feedback_queued_when_the_result_arrives_reaches_the_callback_in_order(server):
    feedback, finished = _feedback_of_a_starved_client(server, TrackedActionClient)
    assert finished, "the goal's result never arrived"
    assert feedback == list(range(1, TAPS + 1))


def test_rclpy_s_own_client_still_drops_that_feedback(server):
    # Why TrackedActionClient takes the waiting feedback itself. If this fails, the installed rclpy keeps the goal's
    # feedback callback until its queued feedback is handled, and _take_waiting_feedback can go.
    feedback, finished = _feedback_of_a_starved_client(server, ActionClient)
    assert finished, "the goal's result never arrived"
    assert len(feedback) < TAPS, "rclpy's ActionClient handed over all queued feedback: the installed rclpy is fixed"
