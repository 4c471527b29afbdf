"""A tap test driven through the public ROS interfaces only, as an external lab-automation client would do it.

    client = ExperimentClient()                       # a node of its own in a background executor
    client.load_scenario("scenarios/smoke.yaml")      # LoadScenario
    poured = client.pour()                            # Pour action -> bulk reading
    result = client.run_taps(goal, on_feedback=...)   # RunTaps action, feedback after every tap
    client.load_checkpoint("bed.vtap")                # Checkpoint: a saved bed instead of a pour
    client.close()
"""
from __future__ import annotations

import threading
import time
from typing import Callable, Optional

import rclpy
from rclpy.executors import MultiThreadedExecutor
from rclpy.node import Node
from std_srvs.srv import Trigger
from vtap_interfaces.action import Pour, RunTaps
from vtap_interfaces.srv import Checkpoint, LoadScenario, StartRecording

from vtap_bringup.action_client import TrackedActionClient

NAMESPACE = "/vtap"
DISCOVERY_SETTLE_S = 1.0


class ClientError(RuntimeError):
    """A step of the workflow failed; the message says which and why."""


class ExperimentClient:
    def __init__(self, namespace: str = NAMESPACE, check: Optional[Callable[[], None]] = None) -> None:
        self._context = rclpy.Context()
        rclpy.init(context=self._context)
        self.node = Node("vtap_run", context=self._context)
        self._executor = MultiThreadedExecutor(num_threads=2, context=self._context)
        self._executor.add_node(self.node)
        self._thread = threading.Thread(target=self._executor.spin, daemon=True)
        self._thread.start()
        self._check = check or (lambda: None)
        ns = namespace.rstrip("/")
        self._load = self.node.create_client(LoadScenario, f"{ns}/load_scenario")
        self._reset = self.node.create_client(Trigger, f"{ns}/reset")
        self._load_checkpoint = self.node.create_client(Checkpoint, f"{ns}/load_checkpoint")
        self._pour = TrackedActionClient(self.node, Pour, f"{ns}/pour")
        self._taps = TrackedActionClient(self.node, RunTaps, f"{ns}/run_taps")
        self._rec_start = self.node.create_client(StartRecording, f"{ns}/recorder/start")
        self._rec_stop = self.node.create_client(Trigger, f"{ns}/recorder/stop")

    def close(self) -> None:
        self._executor.shutdown(timeout_sec=2.0)
        self.node.destroy_node()
        rclpy.try_shutdown(context=self._context)

    # ---- helpers -----------------------------------------------------------------------------------------------
    def _wait(self, future, what: str, timeout_s: Optional[float], poll: Optional[Callable[[], None]] = None):
        deadline = None if timeout_s is None else time.monotonic() + timeout_s
        while not future.done():
            self._check()
            if poll is not None:
                poll()
            if deadline is not None and time.monotonic() > deadline:
                raise ClientError(f"{what}: no answer within {timeout_s:g} s")
            time.sleep(0.02)
        return future.result()

    def wait_for_nodes(self, timeout_s: float = 30.0, tapper_only: bool = False, sim_only: bool = False) -> None:
        """Wait until the servers are discovered (the tapper's alone with tapper_only, the simulation's with
        sim_only)."""
        deadline = time.monotonic() + timeout_s
        servers = [("load_scenario", lambda: self._load.wait_for_service(timeout_sec=0.1)),
                   ("pour", lambda: self._pour.wait_for_server(timeout_sec=0.1)),
                   ("run_taps", lambda: self._taps.wait_for_server(timeout_sec=0.1))]
        for name, ready in servers[2:] if tapper_only else servers[:2] if sim_only else servers:
            while not ready():
                self._check()
                if time.monotonic() > deadline:
                    raise ClientError(f"{NAMESPACE}/{name} not found within {timeout_s:g} s (is `vtap up` running?)")
        # Seeing a server's request topic does not mean it sees our response topic yet (DDS discovers each pair on
        # its own). vtap's nodes wait 2 s for that before answering (vtap_ros_util.service_profile); a node run
        # with a profiles file of the user's may not, so give discovery a moment to finish as well.
        time.sleep(DISCOVERY_SETTLE_S)

    def nodes_present(self, timeout_s: float = 2.0) -> bool:
        return self._load.wait_for_service(timeout_sec=timeout_s)

    def recorder_present(self, timeout_s: float = 2.0) -> bool:
        return self._rec_start.wait_for_service(timeout_sec=timeout_s) and self._rec_stop.wait_for_service(
            timeout_sec=timeout_s)

    # ---- recording (vtap_recorder) ------------------------------------------------------------------------------
    def start_recording(self, bag_name: str, output_dir: str, scenario_yaml: str = "", scenario_path: str = "",
                        metadata: Optional[dict] = None, timeout_s: float = 30.0) -> StartRecording.Response:
        metadata = metadata or {}
        request = StartRecording.Request(bag_name=bag_name, output_dir=output_dir, scenario_yaml=scenario_yaml,
                                         scenario_path=scenario_path, metadata_keys=list(metadata),
                                         metadata_values=[str(v) for v in metadata.values()])
        return self._wait(self._rec_start.call_async(request), "recorder/start", timeout_s)

    def stop_recording(self, timeout_s: float = 30.0) -> Trigger.Response:
        return self._wait(self._rec_stop.call_async(Trigger.Request()), "recorder/stop", timeout_s)

    # ---- the workflow ------------------------------------------------------------------------------------------
    def load_scenario(self, path: str = "", yaml_text: str = "", timeout_s: float = 60.0) -> LoadScenario.Response:
        request = LoadScenario.Request(scenario_path=path, scenario_yaml=yaml_text)
        return self._wait(self._load.call_async(request), "load_scenario", timeout_s)

    def reset(self, timeout_s: float = 60.0) -> Trigger.Response:
        return self._wait(self._reset.call_async(Trigger.Request()), "reset", timeout_s)

    def load_checkpoint(self, path: str, timeout_s: float = 60.0) -> Checkpoint.Response:
        """Restore a World.save checkpoint into the loaded scenario (a poured bed, ready to tap)."""
        return self._wait(self._load_checkpoint.call_async(Checkpoint.Request(path=str(path))), "load_checkpoint",
                          timeout_s)

    def pour(self, goal: Optional[Pour.Goal] = None, on_feedback=None, timeout_s: Optional[float] = None,
             cancel: Optional[threading.Event] = None):
        """(status, Pour.Result); setting `cancel` (from any thread) requests a cancel of the goal."""
        return self._run_action(self._pour, goal or Pour.Goal(), on_feedback, "pour", timeout_s, cancel=cancel)

    def run_taps(self, goal: RunTaps.Goal, on_feedback=None, timeout_s: Optional[float] = None,
                 cancel_after_taps: Optional[int] = None, cancel: Optional[threading.Event] = None):
        """(status, RunTaps.Result); cancel_after_taps requests a cancel once that tap's feedback arrived, setting
        `cancel` (from any thread) requests one at once."""
        return self._run_action(self._taps, goal, on_feedback, "run_taps", timeout_s, cancel_after_taps, cancel)

    def _run_action(self, client: TrackedActionClient, goal, on_feedback, what: str, timeout_s: Optional[float],
                    cancel_after_taps: Optional[int] = None, cancel: Optional[threading.Event] = None):
        handle_box = []

        def feedback(msg) -> None:
            if on_feedback is not None:
                on_feedback(msg.feedback)
            if cancel_after_taps is not None and msg.feedback.tap_index >= cancel_after_taps and handle_box:
                if len(handle_box) == 1:
                    handle_box.append(handle_box[0].cancel_goal_async())

        handle = self._wait(client.send_goal_async(goal, feedback_callback=feedback), f"{what} goal", 30.0)
        if not handle.accepted:
            raise ClientError(f"{what}: goal rejected")
        handle_box.append(handle)

        def cancel_when_asked() -> None:
            if cancel is not None and cancel.is_set() and len(handle_box) == 1:
                handle_box.append(handle.cancel_goal_async())

        response = self._wait(handle.get_result_async(), f"{what} result", timeout_s, poll=cancel_when_asked)
        return response.status, response.result
