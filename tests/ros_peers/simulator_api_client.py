"""A peer process driving vtap_sim through the standard simulator API (simulation_interfaces) only, as a tool
written for another simulator would. Expects a poured bed and the simulation playing; prints one JSON line."""
import json
import sys
import time

import rclpy
from diagnostic_msgs.msg import DiagnosticArray
from rclpy.node import Node
from rclpy.qos import QoSProfile, ReliabilityPolicy
from rosgraph_msgs.msg import Clock
from simulation_interfaces.action import SimulateSteps
from simulation_interfaces.msg import SimulationState
from simulation_interfaces.srv import (GetSimulationState, GetSimulatorFeatures, ResetSimulation,
                                       SetSimulationState, StepSimulation)
from vtap_bringup.action_client import TrackedActionClient

TIMEOUT_S = 60.0


class Peer:
    def __init__(self) -> None:
        self.node = Node("simulator_api_client")
        self.clock_ns = None
        self.dt_s = None
        self.node.create_subscription(Clock, "/clock", self._on_clock,
                                      QoSProfile(depth=10, reliability=ReliabilityPolicy.BEST_EFFORT))
        self.node.create_subscription(DiagnosticArray, "/diagnostics", self._on_diag, 10)
        self.clients = {name: self.node.create_client(srv, name) for name, srv in [
            ("get_simulator_features", GetSimulatorFeatures), ("get_simulation_state", GetSimulationState),
            ("set_simulation_state", SetSimulationState), ("step_simulation", StepSimulation),
            ("reset_simulation", ResetSimulation)]}
        self.steps = TrackedActionClient(self.node, SimulateSteps, "simulate_steps")

    def _on_clock(self, msg: Clock) -> None:
        self.clock_ns = msg.clock.sec * 1_000_000_000 + msg.clock.nanosec

    def _on_diag(self, msg: DiagnosticArray) -> None:
        for status in msg.status:
            for kv in status.values:
                if kv.key == "dt_s":
                    self.dt_s = float(kv.value)

    def spin_until(self, done, timeout_s: float = TIMEOUT_S):
        deadline = time.monotonic() + timeout_s
        while not done() and time.monotonic() < deadline:
            rclpy.spin_once(self.node, timeout_sec=0.05)
        if not done():
            raise TimeoutError("timed out")

    def call(self, name: str, request):
        client = self.clients[name]
        if not client.wait_for_service(timeout_sec=TIMEOUT_S):
            raise TimeoutError(f"{name} not found")
        future = client.call_async(request)
        self.spin_until(future.done)
        return future.result()

    def result(self, name: str, request) -> dict:
        r = self.call(name, request).result
        return {"code": int(r.result), "message": r.error_message}

    def state(self) -> int:
        return int(self.call("get_simulation_state", GetSimulationState.Request()).state.state)

    def set_state(self, state: int) -> dict:
        return self.result("set_simulation_state", SetSimulationState.Request(state=SimulationState(state=state)))

    def fresh_clock_ns(self) -> int:
        """The next /clock received from now on (the frozen clock is repeated every 0.1 s)."""
        self.clock_ns = None
        self.spin_until(lambda: self.clock_ns is not None)
        return self.clock_ns

    def simulate(self, steps: int, cancel_after_feedback: bool = False) -> dict:
        assert self.steps.wait_for_server(timeout_sec=TIMEOUT_S)
        feedback = []
        sent = self.steps.send_goal_async(SimulateSteps.Goal(steps=steps),
                                          feedback_callback=lambda m: feedback.append(
                                              (int(m.feedback.completed_steps), int(m.feedback.remaining_steps))))
        self.spin_until(sent.done)
        handle = sent.result()
        if cancel_after_feedback:
            self.spin_until(lambda: feedback)
            cancel = handle.cancel_goal_async()
            self.spin_until(cancel.done)
        result = handle.get_result_async()
        self.spin_until(result.done)
        end = time.monotonic() + 1.0  # feedback travels on its own topic: drain it
        while time.monotonic() < end:
            rclpy.spin_once(self.node, timeout_sec=0.05)
        r = result.result()
        return {"status": int(r.status), "code": int(r.result.result.result),
                "message": r.result.result.error_message, "feedback": feedback}


def main() -> int:
    rclpy.init()
    p = Peer()
    S = SimulationState
    out = {}
    try:
        features = p.call("get_simulator_features", GetSimulatorFeatures.Request()).features
        out["features"] = [int(f) for f in features.features]
        out["custom_info"] = features.custom_info
        out["state_initial"] = p.state()
        out["step_while_playing"] = p.result("step_simulation", StepSimulation.Request(steps=10))
        out["pause"] = p.set_state(S.STATE_PAUSED)
        out["pause_again"] = p.set_state(S.STATE_PAUSED)
        out["state_paused"] = p.state()
        p.spin_until(lambda: p.dt_s is not None)
        out["dt_s"] = p.dt_s
        t0 = p.fresh_clock_ns()
        out["step_250"] = p.result("step_simulation", StepSimulation.Request(steps=250))
        t1 = p.fresh_clock_ns()
        out["step_1"] = p.result("step_simulation", StepSimulation.Request())  # the default: steps = 1
        t2 = p.fresh_clock_ns()
        out["clock_ns"] = [t0, t1, t2]
        out["simulate_600"] = p.simulate(600)
        out["clock_after_simulate_ns"] = p.fresh_clock_ns()
        out["simulate_cancelled"] = p.simulate(10_000_000, cancel_after_feedback=True)
        out["state_after_cancel"] = p.state()
        out["step_0"] = p.result("step_simulation", StepSimulation.Request(steps=0))
        out["unknown_state"] = p.set_state(42)
        out["set_loading_world"] = p.set_state(S.STATE_LOADING_WORLD)
        scope = ResetSimulation.Request
        out["reset_time_only"] = p.result("reset_simulation", scope(scope=scope.SCOPE_TIME))
        out["stop"] = p.set_state(S.STATE_STOPPED)
        out["state_stopped"] = p.state()
        out["clock_after_stop_ns"] = p.fresh_clock_ns()
        out["step_empty"] = p.result("step_simulation", StepSimulation.Request(steps=5))
        out["stopped_to_paused"] = p.set_state(S.STATE_PAUSED)
        out["state_after"] = p.state()
        out["play"] = p.set_state(S.STATE_PLAYING)
        out["state_playing"] = p.state()
        out["reset_all"] = p.result("reset_simulation", scope(scope=scope.SCOPE_ALL))
        out["state_end"] = p.state()
    except Exception as exc:  # report what was reached
        out["error"] = f"{type(exc).__name__}: {exc}"
    print(json.dumps(out), flush=True)
    p.node.destroy_node()
    rclpy.try_shutdown()
    return 0 if "error" not in out else 1


if __name__ == "__main__":
    sys.exit(main())
