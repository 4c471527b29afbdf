"""The standard simulator API (simulation_interfaces) of vtap_sim, over DDS between real processes: a peer written
like a tool for another simulator (tests/ros_peers/simulator_api_client.py) pauses, steps, simulates steps with
feedback, cancels, changes states and resets; bad requests get upstream's result codes with clear messages; and
stepping is refused while a pour or a tap program has the stepping (the plate-command protocol stays intact)."""
import json
import pathlib
import subprocess
import sys
import threading

from simulation_interfaces.msg import Result, SimulationState, SimulatorFeatures
from simulation_interfaces.srv import GetSimulationState, ResetSimulation, SetSimulationState, StepSimulation
from vtap_interfaces.action import Pour, RunTaps

from vtap_bringup.experiment_client import ExperimentClient

REPO = pathlib.Path(__file__).resolve().parent.parent
TINY = REPO / "scenarios" / "tiny.yaml"
SUCCEEDED, CANCELED = 4, 5
OK, UNSUPPORTED, INCORRECT_STATE, FAILED = (Result.RESULT_OK, Result.RESULT_FEATURE_UNSUPPORTED,
                                            Result.RESULT_INCORRECT_STATE, Result.RESULT_OPERATION_FAILED)
S = SimulationState
R = SetSimulationState.Response


def call(lab, srv_type, name, request):
    client = lab.node.create_client(srv_type, f"/{name}")
    try:
        assert client.wait_for_service(timeout_sec=10)
        return lab._wait(client.call_async(request), name, 60)
    finally:
        lab.node.destroy_client(client)


def load_and_pour(lab):
    response = lab.load_scenario(path=str(TINY))
    assert response.accepted, response.message
    status, result = lab.pour()
    assert status == SUCCEEDED and result.success, result.message


def test_a_peer_pauses_steps_simulates_cancels_stops_and_resets(lab, run_peer):
    load_and_pour(lab)
    proc = run_peer("simulator_api_client.py")
    out, err = proc.communicate(timeout=240)
    assert proc.returncode == 0, (out, err)
    r = json.loads(out.strip().splitlines()[-1])
    F = SimulatorFeatures
    assert sorted(r["features"]) == sorted([F.SIMULATION_RESET, F.SIMULATION_STATE_GETTING,
                                            F.SIMULATION_STATE_SETTING, F.SIMULATION_STATE_PAUSE,
                                            F.STEP_SIMULATION_SINGLE, F.STEP_SIMULATION_MULTIPLE,
                                            F.STEP_SIMULATION_ACTION])
    assert r["state_initial"] == S.STATE_PLAYING
    assert r["step_while_playing"]["code"] == FAILED and "playing" in r["step_while_playing"]["message"]
    assert r["pause"]["code"] == OK and r["state_paused"] == S.STATE_PAUSED
    assert r["pause_again"]["code"] == R.ALREADY_IN_TARGET_STATE
    # sim time advances by exactly N dt (the clock carries integer nanoseconds: 1 ns rounding at each end)
    dt, (t0, t1, t2) = r["dt_s"], r["clock_ns"]
    assert r["step_250"]["code"] == OK and r["step_1"]["code"] == OK
    assert abs((t1 - t0) - 250 * dt * 1e9) <= 2.0
    assert abs((t2 - t1) - dt * 1e9) <= 2.0
    sim = r["simulate_600"]
    assert sim["status"] == SUCCEEDED and sim["code"] == OK, sim
    done = [c for c, _ in sim["feedback"]]
    assert done == sorted(done) and done[-1] == 600 and all(c + left == 600 for c, left in sim["feedback"])
    assert abs((r["clock_after_simulate_ns"] - t2) - 600 * dt * 1e9) <= 2.0
    cancelled = r["simulate_cancelled"]
    assert cancelled["status"] == CANCELED and "cancelled after" in cancelled["message"], cancelled
    assert r["state_after_cancel"] == S.STATE_PAUSED
    # bad requests: upstream's codes, clear messages
    assert r["step_0"]["code"] == FAILED and "steps = 0" in r["step_0"]["message"]
    assert r["unknown_state"]["code"] == R.INCORRECT_TRANSITION and "42" in r["unknown_state"]["message"]
    assert r["set_loading_world"]["code"] == R.INCORRECT_TRANSITION
    assert r["reset_time_only"]["code"] == UNSUPPORTED and "scope = 1" in r["reset_time_only"]["message"]
    # stopped = paused + reset (t = 0, container empty); stopped -> paused -> playing
    assert r["stop"]["code"] == OK and r["state_stopped"] == S.STATE_STOPPED and r["clock_after_stop_ns"] == 0
    assert r["step_empty"]["code"] == INCORRECT_STATE and "empty" in r["step_empty"]["message"]
    assert r["stopped_to_paused"]["code"] == OK and r["state_after"] == S.STATE_PAUSED
    assert r["play"]["code"] == OK and r["state_playing"] == S.STATE_PLAYING
    assert r["reset_all"]["code"] == OK and r["state_end"] == S.STATE_PLAYING


def test_stepping_and_resetting_are_refused_while_a_pour_or_a_tap_program_runs(lab):
    response = lab.load_scenario(path=str(TINY))
    assert response.accepted, response.message
    # a pour that cannot settle (kinetic energy per grain below 1e-30 J) within its 1e4 s limit runs until cancelled,
    # so the step request surely meets a running pour however fast the engine is (the tiny pour settles within the
    # node's 0.25 s feedback period on a fast machine); it goes out from the first feedback, from a thread, since the
    # feedback callback must return, and the pour is cancelled once the answer is in
    endless_fill = {"material": "glass_softer", "count": 120,
                    "settle": {"kinetic_energy_per_grain_j": 1e-30, "min_time_s": 0.08, "max_time_s": 1e4}}
    during_pour = {}
    answered = threading.Event()

    def step_during_pour():
        during_pour["step"] = call(lab, StepSimulation, "step_simulation", StepSimulation.Request(steps=5)).result
        answered.set()

    def on_pour_feedback(fb):
        if not during_pour:
            during_pour["thread"] = threading.Thread(target=step_during_pour)
            during_pour["thread"].start()

    status, result = lab.pour(Pour.Goal(fill_yaml=json.dumps(endless_fill)), on_feedback=on_pour_feedback,
                              timeout_s=120, cancel=answered)
    assert status == CANCELED, result.message
    during_pour["thread"].join(timeout=60)
    answer = during_pour["step"]
    assert answer.result == INCORRECT_STATE and "pour is running" in answer.error_message
    load_and_pour(lab)  # then a pour that settles, for the tap program

    seen = {}

    def refused_calls():  # while the program runs (from a thread: the feedback callback must return)
        seen["step"] = call(lab, StepSimulation, "step_simulation", StepSimulation.Request(steps=5)).result
        seen["reset"] = call(lab, ResetSimulation, "reset_simulation", ResetSimulation.Request()).result
        seen["stop"] = call(lab, SetSimulationState, "set_simulation_state",
                            SetSimulationState.Request(state=S(state=S.STATE_STOPPED))).result

    def on_feedback(fb):
        if fb.tap_index == 1 and not seen:
            seen["thread"] = threading.Thread(target=refused_calls)
            seen["thread"].start()

    goal = RunTaps.Goal(profile="custom", amplitude_m=1e-3, frequency_hz=10.0, tap_schedule=[8], extension_taps=0)
    status, result = lab.run_taps(goal, on_feedback=on_feedback, timeout_s=300)
    assert status == SUCCEEDED, result.message
    seen["thread"].join(timeout=60)
    assert seen["step"].result == INCORRECT_STATE and "tap program is running" in seen["step"].error_message
    assert "horizon" in seen["step"].error_message
    assert seen["reset"].result == INCORRECT_STATE and "tap program" in seen["reset"].error_message
    assert seen["stop"].result == R.STATE_TRANSITION_ERROR and "tap program" in seen["stop"].error_message
    # the node stays healthy: once the program is over, pausing and stepping work again
    state = call(lab, GetSimulationState, "get_simulation_state", GetSimulationState.Request())
    assert state.result.result == OK and state.state.state == S.STATE_PLAYING
    pause = call(lab, SetSimulationState, "set_simulation_state",
                 SetSimulationState.Request(state=S(state=S.STATE_PAUSED)))
    assert pause.result.result == OK, pause.result.error_message
    step = call(lab, StepSimulation, "step_simulation", StepSimulation.Request(steps=3)).result
    assert step.result == OK, step.error_message
    assert call(lab, SetSimulationState, "set_simulation_state",
                SetSimulationState.Request(state=S(state=S.STATE_PLAYING))).result.result == OK
    lab.nodes.check()


def test_quitting_shuts_the_sim_node_down_cleanly(tmp_path):
    # a sim of its own, in its own namespace (the module's sim serves the root names)
    log = open(tmp_path / "sim.log", "w")  # noqa: SIM115 (closed below)
    proc = subprocess.Popen([sys.executable, "-m", "vtap_bringup.cli", "node", "sim", "--ros-args", "-r",
                             "__ns:=/quit_test"], stdout=log, stderr=subprocess.STDOUT)
    client = ExperimentClient()
    try:
        state = call(client, GetSimulationState, "quit_test/get_simulation_state", GetSimulationState.Request())
        assert state.state.state == S.STATE_NO_WORLD
        refused = call(client, SetSimulationState, "quit_test/set_simulation_state",
                       SetSimulationState.Request(state=S(state=S.STATE_PLAYING))).result
        assert refused.result == R.INCORRECT_TRANSITION and "no scenario" in refused.error_message
        quit_ = call(client, SetSimulationState, "quit_test/set_simulation_state",
                     SetSimulationState.Request(state=S(state=S.STATE_QUITTING))).result
        assert quit_.result == OK
        assert proc.wait(timeout=30) == 0
    finally:
        client.close()
        if proc.poll() is None:
            proc.kill()
            proc.wait()
        log.close()
