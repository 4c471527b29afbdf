"""An rclpy ActionClient whose requests cannot be answered before it tracks them.

rclpy 7.1.6 (the newest ros-jazzy-rclpy wheel) sends a goal, cancel or result request and only then records its
sequence number; a client whose node spins in another thread can take and handle the server's response in between,
log "Ignoring unexpected goal response. There may be more than one action server ..." and leave the request's
future pending for ever (ros2/rclpy#1123, fixed upstream by a lock in ros2/rclpy#1308 and its backports, not in
this wheel). The same lock here: a request is sent and recorded, and a response handled, one at a time.
"""
from __future__ import annotations

import threading

from rclpy.action import ActionClient


class TrackedActionClient(ActionClient):
    """ActionClient with ros2/rclpy#1308's lock: use it exactly like ActionClient."""

    def __init__(self, *args, **kwargs) -> None:
        # re-entrant: a feedback callback runs inside execute and may cancel its goal
        self._requests_lock = threading.RLock()
        super().__init__(*args, **kwargs)

    def send_goal_async(self, *args, **kwargs):
        with self._requests_lock:
            return super().send_goal_async(*args, **kwargs)

    def _cancel_goal_async(self, *args, **kwargs):
        with self._requests_lock:
            return super()._cancel_goal_async(*args, **kwargs)

    def _get_result_async(self, *args, **kwargs):
        with self._requests_lock:
            return super()._get_result_async(*args, **kwargs)

    async def execute(self, taken_data):
        with self._requests_lock:
            return await super().execute(taken_data)
