"""vtap_ros_util: a node's process from rclpy.init to shutdown (node_process.ros_node), and parameter descriptors
whose ranges rclpy enforces (parameters)."""
import pytest
import rclpy
from rclpy.node import Node
from rclpy.parameter import Parameter
from vtap_ros_util.node_process import ros_node
from vtap_ros_util.parameters import float_param, int_param, string_param


class _Recording(Node):
    """A node that notes the calls of ros_node's exit path."""

    calls: list = []

    def __init__(self) -> None:
        super().__init__("vtap_test_node_process")
        self.declare_parameter("period_s", 0.5, float_param("a period", 0.1, 1.0))
        self.declare_parameter("count", 3, int_param("a count", 1, 10))
        self.declare_parameter("name", "a", string_param("a name", read_only=True))

    def stop(self) -> None:
        _Recording.calls.append(("stop", rclpy.ok()))  # still inside rclpy's lifetime

    def destroy_node(self) -> None:
        _Recording.calls.append(("destroy", rclpy.ok()))
        super().destroy_node()


@pytest.fixture(autouse=True)
def _fresh_calls():
    _Recording.calls = []
    yield
    assert not rclpy.ok()  # every way out of ros_node shuts rclpy down


def test_leaving_the_block_stops_destroys_and_shuts_down():
    with ros_node(_Recording) as node:
        assert rclpy.ok() and node.get_name() == "vtap_test_node_process"
    assert _Recording.calls == [("stop", True), ("destroy", True)]


@pytest.mark.parametrize("interrupt", [KeyboardInterrupt, rclpy.executors.ExternalShutdownException])
def test_ctrl_c_and_an_external_shutdown_end_the_block_quietly(interrupt):
    with ros_node(_Recording):
        raise interrupt()
    assert _Recording.calls == [("stop", True), ("destroy", True)]


def test_an_error_in_the_block_reaches_the_caller_after_the_node_is_stopped():
    with pytest.raises(ValueError, match="spin failed"):
        with ros_node(_Recording):
            raise ValueError("spin failed")
    assert _Recording.calls == [("stop", True), ("destroy", True)]


def test_a_node_that_cannot_start_reports_its_error_after_rclpy_is_shut_down():
    def cannot_start() -> Node:
        raise RuntimeError("port 8765 is taken")

    with pytest.raises(RuntimeError, match="port 8765"):
        with ros_node(cannot_start):
            pytest.fail("the block must not run without a node")


def test_a_node_without_stop_is_destroyed_only():
    class Plain(Node):
        def destroy_node(self) -> None:
            _Recording.calls.append(("destroy", rclpy.ok()))
            super().destroy_node()

    with ros_node(lambda: Plain("vtap_test_plain_node")):
        pass
    assert _Recording.calls == [("destroy", True)]


def test_parameter_ranges_are_enforced_with_the_range_in_the_reason():
    with ros_node(_Recording) as node:
        too_long, ok, too_many, renamed = node.set_parameters([
            Parameter("period_s", value=2.0), Parameter("period_s", value=0.2), Parameter("count", value=11),
            Parameter("name", value="b")])
        assert not too_long.successful and "0.1" in too_long.reason and "1.0" in too_long.reason
        assert ok.successful and node.get_parameter("period_s").value == 0.2
        assert not too_many.successful and "10" in too_many.reason
        assert not renamed.successful and "read-only" in renamed.reason
        assert node.describe_parameter("count").integer_range[0].to_value == 10
