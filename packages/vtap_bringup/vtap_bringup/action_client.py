"""An rclpy ActionClient whose requests cannot be answered before it tracks them.

rclpy 7.1.6 (the newest ros-jazzy-rclpy wheel) sends a goal, cancel or result request and only then records its
sequence number; a client whose node spins in another thread can take and handle the server's response in between,
log "Ignoring unexpected goal response. There may be more than one action server ..." and leave the request's
future pending for ever (ros2/rclpy#1123, fixed upstream by a lock in ros2/rclpy#1308 and its backports, not in
this wheel). The same lock here: a request is sent and recorded, and a response handled, one at a time.

It also keeps the feedback that is queued when a goal's result arrives. rclpy takes one feedback message per wake of
the wait set and forgets a goal's feedback callback as soon as its result is handled (the result future's done
callback, run at once); a client that was not scheduled for a while (a loaded machine) finds the rest of the goal's
feedback and its result ready together, and all but one feedback message were dropped. Here the feedback waiting in
the reader is handed to the callbacks, in the order it came, before the result completes its future.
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
            if "result" in taken_data:
                queued = [taken_data.pop("feedback")] if "feedback" in taken_data else []
                for message in queued + self._take_waiting_feedback():
                    await super().execute({"feedback": message})
            return await super().execute(taken_data)

    def _take_waiting_feedback(self) -> list:
        messages = []
        while (message := self._client_handle.take_feedback(self._action_type.Impl.FeedbackMessage)) is not None:
            messages.append(message)
        return messages
