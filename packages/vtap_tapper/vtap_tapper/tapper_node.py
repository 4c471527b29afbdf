"""The vtap_tapper node: the machine's drive. Serves RunTaps; turns the program into PlateTrajectory chunks.

A goal is validated (vtap_tapper.goal: the field is named in the message), then run as the TapProgram state
machine: each program step (n taps, then the reading that decides what follows) is sent as chunks of whole taps
(vtap_tapper.plate_plan) ahead of sim time, up to command_horizon_s ahead of the last reading; the simulation
measures the bed at the end of every tap (PackingMetrics stamped at the commanded time), which gives the feedback
after every tap, and at the end of the step's rest (the goal's rest_before_reading_s, the plate held still after
the step's last tap), which gives the program's volume readings. Sim time comes from /clock (use_sim_time); a
program starts at the simulation's frozen idle time, so the same bed and goal give the same tap curve whatever the
load.

Goals that are invalid, or that arrive while a program runs, are accepted and at once aborted with a result whose
message says why (the action protocol's rejection carries no reason). Cancelling stops sending motion: the taps
already commanded finish (at most command_horizon_s of sim time), the container comes to rest on the anvil, the
bed stays as it is, and the result holds the curve so far.
"""
from __future__ import annotations

import threading
import time
import uuid
from dataclasses import dataclass, field
from typing import Dict, List, Optional

import rclpy
from rclpy.action import ActionServer, CancelResponse, GoalResponse
from rclpy.callback_groups import ReentrantCallbackGroup
from rclpy.executors import MultiThreadedExecutor
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from vtap_interfaces.action import RunTaps
from vtap_interfaces.msg import PackingMetrics, PlateTrajectory, TapReport

from vtap_ros_util.node_process import ros_node
from vtap_ros_util.parameters import float_param, string_param
from vtap_scenario import FieldError
from vtap_tapper import tap_report
from vtap_tapper.goal import ValidGoal, validate_goal
from vtap_tapper.plate_plan import PlannedChunk, plan_step, taps_per_chunk
from vtap_tapper.tap_profiles import PROFILE_NAMES
from vtap_tapper.tap_program import Done, RunTaps as ProgramStep

QOS_METRICS = QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.VOLATILE)
QOS_PLATE = QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.VOLATILE)
QOS_REPORT = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL)
MATCH_TOLERANCE_S = 1e-6


class ProgramError(RuntimeError):
    """The program cannot go on (no simulation, no readings); the message says why."""


@dataclass
class _Run:
    """The program in progress: what was commanded and what was read."""

    program_id: str
    goal: ValidGoal
    t0_s: float
    chunk_index: int = 0
    expected: Dict[int, float] = field(default_factory=dict)   # tap index -> commanded reading time
    readings: Dict[int, PackingMetrics] = field(default_factory=dict)
    last_commanded_tap: int = 0


class TapperNode(Node):
    """Serves RunTaps on top of the simulation's plate_trajectory and packing_metrics."""

    def __init__(self) -> None:
        super().__init__("vtap_tapper")
        self.declare_parameter("default_profile", "paper_3mm_4hz", string_param(
            "profile used when a goal leaves it empty: " + " | ".join(PROFILE_NAMES)))
        self.declare_parameter("command_horizon_s", 0.5, float_param(
            "how far ahead of the last reading plate motion is commanded (sim time); also sets the chunk size",
            0.05, 10.0))
        self.declare_parameter("reading_timeout_s", 120.0, float_param(
            "wall time to wait for the next reading before the program is aborted, per tap period of sim time "
            "between the two readings (a reading after a rest may take longer)", 1.0, 3600.0))
        self.declare_parameter("clock_stable_s", 0.3, float_param(
            "the sim clock must stand still this long (wall time) before a program starts from it", 0.05, 10.0))
        self.declare_parameter("gravity_mps2", 9.81, float_param("free-fall acceleration of the drop", 0.1, 100.0))

        # The machine runs on the simulation's clock, whatever a params file says.
        self.set_parameters([Parameter("use_sim_time", Parameter.Type.BOOL, True)])

        self._busy = threading.Lock()
        self._cond = threading.Condition()
        self._run: Optional[_Run] = None
        group = ReentrantCallbackGroup()
        self._plate_pub = self.create_publisher(PlateTrajectory, "vtap/plate_trajectory", QOS_PLATE)
        self._report_pub = self.create_publisher(TapReport, "vtap/tap_report", QOS_REPORT)
        self.create_subscription(PackingMetrics, "vtap/packing_metrics", self._on_metrics, QOS_METRICS,
                                 callback_group=group)
        self._server = ActionServer(self, RunTaps, "vtap/run_taps", execute_callback=self._execute,
                                    goal_callback=lambda _goal: GoalResponse.ACCEPT,
                                    cancel_callback=lambda _goal: CancelResponse.ACCEPT, callback_group=group)

    # ---- readings ----------------------------------------------------------------------------------------------
    def _on_metrics(self, msg: PackingMetrics) -> None:
        with self._cond:
            run = self._run
            if run is None or msg.tap_index not in run.expected or msg.tap_index in run.readings:
                return
            stamp = msg.header.stamp.sec + msg.header.stamp.nanosec * 1e-9
            if abs(stamp - run.expected[msg.tap_index]) <= MATCH_TOLERANCE_S:
                run.readings[msg.tap_index] = msg
                self._cond.notify_all()

    def _wait_reading(self, run: _Run, tap: int) -> PackingMetrics:
        # the simulation needs longer for a reading after a rest: allow the timeout per tap period of sim time
        with self._cond:
            gap_s = run.expected.get(tap, run.t0_s) - run.expected.get(tap - 1, run.t0_s)
        periods = max(1.0, gap_s / run.goal.profile.period_s)
        timeout = self.get_parameter("reading_timeout_s").value * periods
        with self._cond:
            if not self._cond.wait_for(lambda: tap in run.readings, timeout=timeout):
                raise ProgramError(f"no reading for tap {tap} from the simulation within {timeout:g} s (is a "
                                   "scenario loaded and poured, and the simulation running? see its log)")
            return run.readings[tap]

    # ---- commands ----------------------------------------------------------------------------------------------
    def _send(self, run: _Run, chunk: Optional[PlannedChunk], final: bool = False) -> None:
        msg = PlateTrajectory()
        msg.header.stamp = self.get_clock().now().to_msg()
        msg.header.frame_id = "container"
        msg.program_id = run.program_id
        msg.chunk_index = run.chunk_index
        msg.final = final
        if chunk is not None:
            msg.t_s = chunk.t_s.tolist()
            msg.z_m = chunk.z_m.tolist()
            msg.vz_mps = chunk.vz_mps.tolist()
            msg.horizon_s = chunk.horizon_s
            msg.reading_tap_index = list(chunk.reading_tap_index)
            msg.reading_t_s = list(chunk.reading_t_s)
            with self._cond:
                run.expected.update(zip(chunk.reading_tap_index, chunk.reading_t_s, strict=True))
            run.last_commanded_tap = chunk.last_tap
        self._plate_pub.publish(msg)
        run.chunk_index += 1

    def _stable_sim_time(self) -> float:
        """The simulation's frozen sim time: /clock seen and unchanged for clock_stable_s (wall)."""
        stable_s = self.get_parameter("clock_stable_s").value
        deadline = time.monotonic() + min(30.0, self.get_parameter("reading_timeout_s").value)
        last = self.get_clock().now().nanoseconds
        since = time.monotonic()
        while time.monotonic() < deadline:
            time.sleep(0.05)
            now = self.get_clock().now().nanoseconds
            if now != last:
                last, since = now, time.monotonic()
            elif last > 0 and time.monotonic() - since >= stable_s:
                return last * 1e-9
        raise ProgramError("no simulation clock, or it does not stand still (a pour still running?): a tap "
                           "program starts from the simulation's idle time")

    # ---- the action --------------------------------------------------------------------------------------------
    def _execute(self, goal_handle) -> RunTaps.Result:
        result = RunTaps.Result()
        g = goal_handle.request
        try:
            valid = validate_goal(g.profile, g.tap_count, list(g.tap_schedule), g.amplitude_m, g.frequency_hz,
                                  g.extension_taps, g.extension_tolerance_percent, g.max_taps,
                                  default_profile=self.get_parameter("default_profile").value,
                                  gravity_mps2=self.get_parameter("gravity_mps2").value, lift_shape=g.lift_shape,
                                  lift_fraction=g.lift_fraction, impact_duration_s=g.impact_duration_s,
                                  rest_before_reading_s=g.rest_before_reading_s)
        except (FieldError, ValueError) as exc:
            return self._abort(goal_handle, result, f"rejected: {exc}")
        if not self._busy.acquire(blocking=False):
            running = self._run.program_id if self._run else "?"
            return self._abort(goal_handle, result, f"rejected: busy, tap program {running} is running (cancel it "
                                                    "or wait for its result)")
        try:
            return self._run_program(goal_handle, valid, result)
        except (ProgramError, FieldError) as exc:
            if self._run is not None:  # end the program where it stands: the container rests at its horizon
                self._send(self._run, None, final=True)
            return self._abort(goal_handle, result, str(exc))
        finally:
            with self._cond:
                self._run = None
            self._busy.release()

    def _abort(self, goal_handle, result: RunTaps.Result, message: str) -> RunTaps.Result:
        self.get_logger().warning(message)
        result.success, result.message = False, message
        goal_handle.abort()
        return result

    def _run_program(self, goal_handle, valid: ValidGoal, result: RunTaps.Result) -> RunTaps.Result:
        if self._plate_pub.get_subscription_count() == 0:
            raise ProgramError("no simulation is listening on plate_trajectory (start vtap_sim)")
        profile, program = valid.profile, valid.program
        t0 = self._stable_sim_time()
        run = _Run(program_id=uuid.uuid4().hex[:12], goal=valid, t0_s=t0)
        with self._cond:
            self._run = run
        per_chunk = taps_per_chunk(profile, self.get_parameter("command_horizon_s").value)
        rest_s = valid.rest_before_reading_s
        self.get_logger().info(f"program {run.program_id}: {profile.name}, schedule {program.schedule}, from "
                               f"t = {t0:.6f} s, {per_chunk} taps per chunk, {rest_s:g} s at rest before each "
                               "reading")
        curve: List[PackingMetrics] = []
        cancelled = False
        collected = -1  # the last tap whose reading is in (tap 0 = the untapped bed, read at t0)
        step = program.next_step()
        while isinstance(step, ProgramStep):
            # every reading the program took came after a rest: later taps start that much later
            chunks = plan_step(profile, t0, step.reading_at - step.taps + 1, step.taps, per_chunk, rest_s,
                               rests_before=len(program.readings))
            upcoming = next(chunks, None)
            sent = 0
            while collected < step.reading_at:
                # keep the commanded motion command_horizon_s ahead of the last reading (and never cross a step)
                horizon = self.get_parameter("command_horizon_s").value
                last_t = run.expected[collected] if collected >= 0 else t0
                while upcoming is not None and (sent == 0 or run.expected[run.last_commanded_tap] - last_t < horizon):
                    self._send(run, upcoming)
                    sent += 1
                    upcoming = next(chunks, None)
                msg = self._wait_reading(run, collected + 1)
                collected += 1
                curve.append(msg)
                self._feedback(goal_handle, msg, step.reading_at)
                if goal_handle.is_cancel_requested:
                    cancelled = True
                    break
            if cancelled:
                break
            step = program.record_reading(step.reading_at, tap_report.volume_m3(curve[-1].total_mass_kg,
                                                                                curve[-1].apparent_density_kgpm3))
            if isinstance(step, ProgramStep) and goal_handle.is_cancel_requested:
                cancelled = True
                break
        self._send(run, None, final=True)
        if cancelled:
            # run out what was commanded: the container ends at rest on the anvil after the last commanded tap
            while collected < run.last_commanded_tap:
                collected += 1
                curve.append(self._wait_reading(run, collected))
            program.cancel()
        self._fill_result(result, curve, valid, run)
        if cancelled:
            result.success = False
            result.message = f"cancelled after {collected} taps; the container is at rest, the bed intact"
            goal_handle.canceled()
        else:
            assert isinstance(step, Done)
            result.success = True
            result.message = f"{step.reason} after {step.total_taps} taps"
            self._report_pub.publish(result.report)
            goal_handle.succeed()
        self.get_logger().info(f"program {run.program_id}: {result.message}")
        return result

    def _feedback(self, goal_handle, msg: PackingMetrics, planned: int) -> None:
        fb = RunTaps.Feedback(tap_index=msg.tap_index, taps_planned=planned,
                              apparent_density_kgpm3=msg.apparent_density_kgpm3,
                              packing_fraction=msg.apparent_packing_fraction, bed_height_m=msg.bed_height_m,
                              sim_time_s=msg.header.stamp.sec + msg.header.stamp.nanosec * 1e-9)
        goal_handle.publish_feedback(fb)

    def _fill_result(self, result: RunTaps.Result, curve: List[PackingMetrics], valid: ValidGoal, run: _Run) -> None:
        result.tap_index = [int(m.tap_index) for m in curve]
        result.apparent_density_kgpm3 = [float(m.apparent_density_kgpm3) for m in curve]
        result.packing_fraction = [float(m.apparent_packing_fraction) for m in curve]
        result.bed_height_m = [float(m.bed_height_m) for m in curve]
        result.report = self._report(curve, valid)

    def _report(self, curve: List[PackingMetrics], valid: ValidGoal) -> TapReport:
        report = TapReport()
        p, program = valid.profile, valid.program
        report.method = p.name
        report.drop_height_m = p.amplitude_m
        report.set_speed_taps_per_min = p.taps_per_min
        if not curve:
            return report
        first, last = curve[0], curve[-1]
        report.header.stamp = last.header.stamp
        report.header.frame_id = "container"
        report.total_taps = int(last.tap_index)
        report.sample_mass_kg = first.total_mass_kg
        v0 = tap_report.volume_m3(first.total_mass_kg, first.apparent_density_kgpm3)
        vf = tap_report.volume_m3(last.total_mass_kg, last.apparent_density_kgpm3)
        if v0 > 0 and vf > 0:
            numbers = tap_report.report_numbers(first.total_mass_kg, v0, vf)
            report.initial_volume_m3, report.final_volume_m3 = numbers.initial_volume_m3, numbers.final_volume_m3
            report.bulk_density_kgpm3 = numbers.bulk_density_kgpm3
            report.tapped_density_kgpm3 = numbers.tapped_density_kgpm3
            report.hausner_ratio = numbers.hausner_ratio
            report.compressibility_index_percent = numbers.compressibility_index_percent
            report.flowability_class = numbers.flowability_class
        taps: List[int] = [t for t, _ in program.readings]
        report.reading_taps = taps
        report.reading_volumes_m3 = [v for _, v in program.readings]
        report.bulk_packing_fraction = first.bulk_packing_fraction
        report.tapped_packing_fraction = last.bulk_packing_fraction
        return report


def main(args=None) -> None:
    with ros_node(TapperNode, args) as node:
        rclpy.spin(node, MultiThreadedExecutor(num_threads=4))


if __name__ == "__main__":
    main()
