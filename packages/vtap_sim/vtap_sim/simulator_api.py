"""The standard ROS 2 simulator API (package simulation_interfaces) on the vtap_sim node.

SimulatorApi attaches to a SimulationNode and offers, relative to the node's namespace (so /get_simulator_features
etc. in the root namespace; upstream names no services, these are the snake_case type names other simulators use):

  get_simulator_features  GetSimulatorFeatures   what is listed here, nothing more
  get_simulation_state    GetSimulationState     PLAYING / PAUSED / STOPPED, NO_WORLD before a scenario is loaded
  set_simulation_state    SetSimulationState     PLAYING = resume, PAUSED = pause, STOPPED = pause + reset,
                                                 QUITTING = shut the node down
  step_simulation         StepSimulation         N engine steps while paused, then paused again
  simulate_steps          SimulateSteps (action) the same with feedback per batch, cancellable between batches
  reset_simulation        ResetSimulation        SCOPE_DEFAULT / SCOPE_ALL only: the loaded scenario rebuilt, empty

The plate-command protocol stays intact: stepping is refused while a pour or a tap program runs (both have their own
stepping rules: settle checks, commanded horizons), and stops at the next batch boundary if a tap program becomes
active meanwhile, so an explicit step never goes past a commanded horizon. ResetSimulation and SetSimulationState
STOPPED are refused while a pour or a tap program runs (cancel the Pour / RunTaps goal first).
"""
from __future__ import annotations

import threading
from typing import TYPE_CHECKING, Optional

import rclpy
from rclpy.action import ActionServer, CancelResponse, GoalResponse
from simulation_interfaces.action import SimulateSteps
from simulation_interfaces.msg import Result, SimulationState, SimulatorFeatures
from simulation_interfaces.srv import (GetSimulationState, GetSimulatorFeatures, ResetSimulation,
                                       SetSimulationState, StepSimulation)

from vtap_sim.experiment import EMPTY, POURING

if TYPE_CHECKING:
    from vtap_sim.simulation_node import SimulationNode

MAX_STEPS_PER_REQUEST = 100_000_000  # one request; a bigger N is refused (split it, or resume the simulation)
FULL_RESET_SCOPES = (ResetSimulation.Request.SCOPE_DEFAULT, ResetSimulation.Request.SCOPE_ALL,
                     ResetSimulation.Request.SCOPE_TIME | ResetSimulation.Request.SCOPE_STATE
                     | ResetSimulation.Request.SCOPE_SPAWNED)
FEATURES = (SimulatorFeatures.SIMULATION_RESET, SimulatorFeatures.SIMULATION_STATE_GETTING,
            SimulatorFeatures.SIMULATION_STATE_SETTING, SimulatorFeatures.SIMULATION_STATE_PAUSE,
            SimulatorFeatures.STEP_SIMULATION_SINGLE, SimulatorFeatures.STEP_SIMULATION_MULTIPLE,
            SimulatorFeatures.STEP_SIMULATION_ACTION)
STATE_NAMES = {SimulationState.STATE_STOPPED: "STATE_STOPPED", SimulationState.STATE_PLAYING: "STATE_PLAYING",
               SimulationState.STATE_PAUSED: "STATE_PAUSED", SimulationState.STATE_QUITTING: "STATE_QUITTING",
               SimulationState.STATE_NO_WORLD: "STATE_NO_WORLD",
               SimulationState.STATE_LOADING_WORLD: "STATE_LOADING_WORLD"}


def _result(code: int, message: str = "") -> Result:
    return Result(result=code, error_message=message)


class SimulatorApi:
    """The simulation_interfaces services and action of one SimulationNode (uses its lock, pause flag and reset)."""

    def __init__(self, node: "SimulationNode", callback_group) -> None:
        self._node = node
        self._stopped = False                 # paused and reset since (STATE_STOPPED rather than STATE_PAUSED)
        self._stepping = threading.Lock()     # one explicit stepping request at a time
        self._quitting = False
        node.create_service(GetSimulatorFeatures, "get_simulator_features", self._on_features,
                            callback_group=callback_group)
        node.create_service(GetSimulationState, "get_simulation_state", self._on_get_state,
                            callback_group=callback_group)
        node.create_service(SetSimulationState, "set_simulation_state", self._on_set_state,
                            callback_group=callback_group)
        node.create_service(StepSimulation, "step_simulation", self._on_step, callback_group=callback_group)
        node.create_service(ResetSimulation, "reset_simulation", self._on_reset, callback_group=callback_group)
        self._action = ActionServer(node, SimulateSteps, "simulate_steps", execute_callback=self._execute_steps,
                                    goal_callback=lambda _goal: GoalResponse.ACCEPT,
                                    cancel_callback=lambda _goal: CancelResponse.ACCEPT,
                                    callback_group=callback_group)

    # ---- state -------------------------------------------------------------------------------------------------
    def state(self) -> int:
        """The upstream SimulationState code of the node now."""
        if self._quitting:
            return SimulationState.STATE_QUITTING
        if self._node._experiment is None:
            return SimulationState.STATE_NO_WORLD
        if not self._node._paused:
            return SimulationState.STATE_PLAYING
        return SimulationState.STATE_STOPPED if self._stopped else SimulationState.STATE_PAUSED

    def _busy(self) -> str:
        """'' or why the world is not ours to step or reset now (a pour or a tap program has the stepping)."""
        exp = self._node._experiment
        if exp is None:
            return "no scenario is loaded (call vtap/load_scenario first)"
        if exp.mode == POURING:
            return "a pour is running (it steps until settled; cancel the Pour goal first)"
        if exp.plate.active:
            return (f"a tap program is running ({exp.plate.describe()}): stepping past its commanded horizon "
                    "would break the plate-command protocol; cancel the RunTaps goal first")
        return ""

    def on_reset(self) -> None:
        """Called by the node after a reset or a new scenario: a paused world that was reset counts as stopped."""
        self._stopped = bool(self._node._paused)

    # ---- services ----------------------------------------------------------------------------------------------
    def _on_features(self, _request, response: GetSimulatorFeatures.Response):
        response.features.features = list(FEATURES)
        response.features.spawn_formats = []
        response.features.custom_info = (
            "vtap virtual tapped-density tester (DEM). A step is one engine step of dt_s (see /diagnostics); "
            "stepping is refused while a pour or a tap program runs. Reset: SCOPE_DEFAULT/SCOPE_ALL only (the "
            "loaded scenario rebuilt, container empty). Scenarios: vtap/load_scenario. See vtap_sim/README.md.")
        return response

    def _on_get_state(self, _request, response: GetSimulationState.Response):
        with self._node._lock:
            response.state.state = self.state()
        response.result = _result(Result.RESULT_OK)
        return response

    def _on_set_state(self, request: SetSimulationState.Request, response: SetSimulationState.Response):
        target = int(request.state.state)
        codes = SetSimulationState.Response
        node = self._node
        with node._lock:
            current = self.state()
            if target not in STATE_NAMES:
                response.result = _result(codes.INCORRECT_TRANSITION, f"state.state = {target}: unknown state "
                                          f"(allowed: STATE_STOPPED 0, STATE_PLAYING 1, STATE_PAUSED 2, "
                                          f"STATE_QUITTING 3)")
                return response
            name = STATE_NAMES[target]
            if target in (SimulationState.STATE_NO_WORLD, SimulationState.STATE_LOADING_WORLD):
                response.result = _result(codes.INCORRECT_TRANSITION, f"{name} is reported, not set (load a "
                                          "scenario with vtap/load_scenario)")
                return response
            if target == current:
                response.result = _result(codes.ALREADY_IN_TARGET_STATE, f"already {name}")
                return response
            if target == SimulationState.STATE_QUITTING:
                self._quitting = True
                node._paused = True
                node.create_timer(0.2, self._quit, callback_group=None)
                response.result = _result(Result.RESULT_OK, "quitting: the node shuts down")
                return response
            if current == SimulationState.STATE_NO_WORLD:
                response.result = _result(codes.INCORRECT_TRANSITION, f"cannot go to {name}: no scenario is "
                                          "loaded (call vtap/load_scenario first)")
                return response
            if target == SimulationState.STATE_PLAYING:
                node._paused = False
                node._waiting_since = None  # the program timeout counts wall time while playing only
                self._stopped = False
                node._wake.set()
            elif target == SimulationState.STATE_PAUSED:
                node._paused = True
                self._stopped = False       # stopped -> paused: start paused, nothing stepped
            elif target == SimulationState.STATE_STOPPED:
                busy = self._busy()
                if busy:
                    response.result = _result(codes.STATE_TRANSITION_ERROR, f"cannot stop: {busy}")
                    return response
                node._paused = True
                ok, message = node.reset_world()
                if not ok:
                    response.result = _result(codes.STATE_TRANSITION_ERROR, f"stop failed: {message}")
                    return response
                self._stopped = True
        response.result = _result(Result.RESULT_OK, f"{STATE_NAMES[current]} -> {name}")
        node.get_logger().info(f"set_simulation_state: {STATE_NAMES[current]} -> {name}")
        return response

    def _quit(self) -> None:
        self._node.get_logger().info("set_simulation_state STATE_QUITTING: shutting down")
        rclpy.try_shutdown(context=self._node.context)

    def _on_reset(self, request: ResetSimulation.Request, response: ResetSimulation.Response):
        scope = int(request.scope)
        if scope not in FULL_RESET_SCOPES:
            response.result = _result(Result.RESULT_FEATURE_UNSUPPORTED, (
                f"scope = {scope}: only a full reset is supported (SCOPE_DEFAULT 0, SCOPE_ALL 255, or "
                "SCOPE_TIME|SCOPE_STATE|SCOPE_SPAWNED 7): the loaded scenario rebuilt, container empty, t = 0"))
            return response
        with self._node._lock:
            busy = self._busy()
            if busy:
                response.result = _result(Result.RESULT_INCORRECT_STATE, f"cannot reset: {busy}")
                return response
            ok, message = self._node.reset_world()
        response.result = _result(Result.RESULT_OK if ok else Result.RESULT_OPERATION_FAILED, message)
        return response

    # ---- stepping ----------------------------------------------------------------------------------------------
    def _check_step_request(self, steps: int) -> Optional[Result]:
        """None if steps may be taken now, else the Result that refuses them. Call with the node lock held."""
        if steps < 1 or steps > MAX_STEPS_PER_REQUEST:
            return _result(Result.RESULT_OPERATION_FAILED, f"steps = {steps}: allowed 1 .. {MAX_STEPS_PER_REQUEST}")
        busy = self._busy()
        if busy:
            return _result(Result.RESULT_INCORRECT_STATE, f"cannot step: {busy}")
        if self._node._experiment.mode == EMPTY:
            return _result(Result.RESULT_INCORRECT_STATE, "cannot step: the container is empty (the engine steps "
                           "grains; pour first with vtap/pour)")
        if not self._node._paused:
            return _result(Result.RESULT_OPERATION_FAILED, "cannot step: the simulation is playing (set "
                           "STATE_PAUSED first)")
        return None

    def _step_batches(self, steps: int, on_batch=None, cancelled=None) -> tuple[int, Optional[Result]]:
        """Take `steps` engine steps in batches of the node's batch_steps, each under the node lock. Returns (steps
        taken, None) or (steps taken, the Result that stopped it early)."""
        node = self._node
        done = 0
        while done < steps:
            if cancelled is not None and cancelled():
                return done, _result(Result.RESULT_OPERATION_FAILED, f"cancelled after {done} of {steps} steps; "
                                     "the simulation stays paused")
            with node._lock:
                refusal = self._check_step_request(steps - done)
                if refusal is not None:
                    return done, _result(refusal.result, f"stopped after {done} of {steps} steps: "
                                         f"{refusal.error_message}")
                exp = node._experiment
                n = min(steps - done, int(node.get_parameter("batch_steps").value))
                try:
                    exp.world.step(n)
                except (ValueError, RuntimeError) as exc:  # a blow-up: reported like the physics thread does
                    node._on_fault(exc)
                    return done, _result(Result.RESULT_OPERATION_FAILED, f"the engine failed after {done} of "
                                         f"{steps} steps: {type(exc).__name__}: {exc}")
                done += n
                self._stopped = False
                node._publish_due(exp)
                if done == steps:
                    node._publish_clock(exp)
            if on_batch is not None:
                on_batch(done)
        return done, None

    def _on_step(self, request: StepSimulation.Request, response: StepSimulation.Response):
        steps = int(request.steps)
        if not self._stepping.acquire(blocking=False):
            response.result = _result(Result.RESULT_INCORRECT_STATE, "another step request is running")
            return response
        try:
            with self._node._lock:
                refusal = self._check_step_request(steps)
            if refusal is not None:
                response.result = refusal
                return response
            done, stopped = self._step_batches(steps)
        finally:
            self._stepping.release()
        response.result = stopped or _result(Result.RESULT_OK, f"{done} steps, t = {self._node_time_s():.9f} s")
        return response

    def _node_time_s(self) -> float:
        with self._node._lock:
            exp = self._node._experiment
            return exp.time_s if exp is not None else 0.0

    def _execute_steps(self, goal_handle) -> SimulateSteps.Result:
        steps = int(goal_handle.request.steps)
        result = SimulateSteps.Result()
        if not self._stepping.acquire(blocking=False):
            result.result = _result(Result.RESULT_INCORRECT_STATE, "another step request is running")
            goal_handle.abort()
            return result
        try:
            with self._node._lock:
                refusal = self._check_step_request(steps)
            if refusal is not None:
                result.result = refusal
                goal_handle.abort()
                return result

            def feedback(done: int) -> None:
                goal_handle.publish_feedback(SimulateSteps.Feedback(completed_steps=done,
                                                                    remaining_steps=steps - done))

            done, stopped = self._step_batches(steps, on_batch=feedback,
                                               cancelled=lambda: goal_handle.is_cancel_requested)
        finally:
            self._stepping.release()
        if stopped is None:
            result.result = _result(Result.RESULT_OK, f"{done} steps, t = {self._node_time_s():.9f} s")
            goal_handle.succeed()
        elif goal_handle.is_cancel_requested:
            result.result = stopped
            goal_handle.canceled()
        else:
            result.result = stopped
            goal_handle.abort()
        return result
