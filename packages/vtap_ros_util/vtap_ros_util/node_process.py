"""A node's process from rclpy.init to shutdown, so that each node's main() only says how it spins."""
from __future__ import annotations

from contextlib import contextmanager
from typing import Callable, Iterator, List, Optional, TypeVar

import rclpy
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node

from vtap_ros_util.service_profile import use_service_profile

N = TypeVar("N", bound=Node)


@contextmanager
def ros_node(make_node: Callable[[], N], args: Optional[List[str]] = None) -> Iterator[N]:
    """rclpy.init (with the Fast DDS profile of service_profile), the node made by make_node, and on leaving the
    block (normally, Ctrl-C or an external shutdown: the latter two end the block quietly) the node's stop() if it
    has one (its worker threads, an open recording), destroy_node and rclpy.try_shutdown. An exception make_node
    raises reaches the caller after rclpy is shut down."""
    use_service_profile()
    rclpy.init(args=args)
    node = None
    try:
        node = make_node()
        yield node
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        if node is not None:
            stop = getattr(node, "stop", None)
            if stop is not None:
                stop()
            node.destroy_node()
        rclpy.try_shutdown()
