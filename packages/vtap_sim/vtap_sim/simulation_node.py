"""The vtap_sim node: owns one engine World (through vtap_sim.experiment.Experiment) and steps it in sim time.

Stepping happens on a physics thread of the node, in batches of batch_steps engine steps (World.step releases the
GIL), so the executor's callbacks (services, actions, the plate subscription) are never starved; every access to
the World goes through one lock. The world steps only while pouring or while a tap program has commanded motion
ahead (see vtap_sim.plate_commands); idle it is frozen, so results do not depend on when commands arrive.

Names (under vtap/ in the node's namespace, so /vtap/... by default): /clock (rosgraph_msgs/Clock, the sim time),
particles (sensor_msgs/PointCloud2: x, y, z, radius, vx, vy, vz float32, species uint32), packing_metrics
(PackingMetrics, periodic and at every commanded reading), container_pose (geometry_msgs/PoseStamped),
/diagnostics; subscribes plate_trajectory (PlateTrajectory). Services: load_scenario (LoadScenario), reset, pause,
resume (std_srvs/Trigger), save_checkpoint, load_checkpoint (Checkpoint). Action: pour (Pour). The standard
simulator API (simulation_interfaces: get_simulator_features, step_simulation, simulate_steps, ...) is attached by
vtap_sim.simulator_api.SimulatorApi.
"""
from __future__ import annotations

import threading
import time
from typing import Optional

import rclpy
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from geometry_msgs.msg import PoseStamped
from rclpy.action import ActionServer, CancelResponse, GoalResponse
from rclpy.callback_groups import ReentrantCallbackGroup
from rclpy.executors import MultiThreadedExecutor
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import PointCloud2
from std_srvs.srv import Trigger
from vtap_interfaces.action import Pour
from vtap_interfaces.msg import PackingMetrics, PlateTrajectory
from vtap_interfaces.srv import Checkpoint, LoadScenario

from vtap_ros_util.node_process import ros_node
from vtap_ros_util.parameters import float_param, int_param, string_param
import vtap_scenario
from vtap_scenario import FieldError
from vtap_sim import ros_conversions as conv
from vtap_sim import world_builder
from vtap_sim.experiment import POURING, READY, Experiment, PourFinished, ProgramFinished, Reading
from vtap_sim.simulator_api import SimulatorApi

QOS_CLOCK = QoSProfile(depth=1, reliability=ReliabilityPolicy.BEST_EFFORT, durability=DurabilityPolicy.VOLATILE)
QOS_PARTICLES = QoSProfile(depth=2, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.VOLATILE)
QOS_METRICS = QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.VOLATILE)
QOS_POSE = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.VOLATILE)
QOS_PLATE = QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.VOLATILE)
QOS_DIAGNOSTICS = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.VOLATILE)

IDLE_CLOCK_PERIOD_S = 0.1  # wall time: /clock is repeated while the world is frozen, for late joiners


class SimulationNode(Node):
    """The simulation: one World, stepped by a physics thread, published and controlled over ROS."""

    def __init__(self) -> None:
        super().__init__("vtap_sim")
        self.declare_parameter("scenario_path", "", string_param(
            "scenario YAML loaded at start-up ('' = wait for load_scenario)", read_only=True))
        self.declare_parameter("threads", 1, int_param("engine threads, 0 = all cores (results do not depend "
                                                       "on it)", 0, 256, read_only=True))
        self.declare_parameter("batch_steps", 200, int_param("engine steps per batch between ROS callbacks",
                                                             1, 100000))
        self.declare_parameter("real_time_factor", 0.0, float_param(
            "0 = as fast as the machine allows; > 0 paces sim time to this multiple of wall time", 0.0, 1000.0))
        self.declare_parameter("clock_publish_period_s", 0.001, float_param(
            "sim-time period of /clock and container_pose while stepping", 1e-5, 1.0))
        self.declare_parameter("particles_publish_period_s", 0.05, float_param(
            "sim-time period of the particle cloud (a loaded scenario's outputs section overrides it)", 1e-3, 10.0))
        self.declare_parameter("metrics_publish_period_s", 0.05, float_param(
            "sim-time period of PackingMetrics, also sent at every reading (the scenario's outputs override it)",
            1e-3, 10.0))
        self.declare_parameter("diagnostics_period_s", 1.0, float_param("wall-time period of /diagnostics",
                                                                         0.1, 60.0))
        self.declare_parameter("program_timeout_s", 60.0, float_param(
            "wall time a tap program may leave the world waiting at its horizon before it is abandoned", 1.0, 3600.0))

        self._lock = threading.RLock()
        self._wake = threading.Event()
        self._stop = threading.Event()
        self._paused = False
        self._experiment: Optional[Experiment] = None
        self._pour_done = threading.Event()
        self._pour_outcome: Optional[PourFinished] = None
        self._fault = ""
        self._particles_period_s = self.get_parameter("particles_publish_period_s").value
        self._metrics_period_s = self.get_parameter("metrics_publish_period_s").value
        self._next_particles_s = 0.0
        self._next_metrics_s = 0.0
        self._next_clock_s = 0.0
        self._waiting_since: Optional[float] = None
        self._rate_steps = 0
        self._rate_wall = time.monotonic()
        self._rate_sim = 0.0
        self._rate_step_wall = 0.0
        self._last_rate = (0.0, 0.0, 0.0)
        self._simulator_api: Optional[SimulatorApi] = None

        group = ReentrantCallbackGroup()
        self._clock_pub = self.create_publisher(Clock, "/clock", QOS_CLOCK)
        self._particles_pub = self.create_publisher(PointCloud2, "vtap/particles", QOS_PARTICLES)
        self._metrics_pub = self.create_publisher(PackingMetrics, "vtap/packing_metrics", QOS_METRICS)
        self._pose_pub = self.create_publisher(PoseStamped, "vtap/container_pose", QOS_POSE)
        self._diag_pub = self.create_publisher(DiagnosticArray, "/diagnostics", QOS_DIAGNOSTICS)
        self.create_subscription(PlateTrajectory, "vtap/plate_trajectory", self._on_plate, QOS_PLATE,
                                 callback_group=group)
        self.create_service(LoadScenario, "vtap/load_scenario", self._on_load_scenario, callback_group=group)
        self.create_service(Trigger, "vtap/reset", self._on_reset, callback_group=group)
        self.create_service(Trigger, "vtap/pause", self._on_pause, callback_group=group)
        self.create_service(Trigger, "vtap/resume", self._on_resume, callback_group=group)
        self.create_service(Checkpoint, "vtap/save_checkpoint", self._on_save, callback_group=group)
        self.create_service(Checkpoint, "vtap/load_checkpoint", self._on_load_checkpoint, callback_group=group)
        self._pour_server = ActionServer(self, Pour, "vtap/pour", execute_callback=self._execute_pour,
                                         goal_callback=lambda _goal: GoalResponse.ACCEPT,
                                         cancel_callback=lambda _goal: CancelResponse.ACCEPT, callback_group=group)
        self.create_timer(IDLE_CLOCK_PERIOD_S, self._on_idle_clock, callback_group=group)
        self.create_timer(self.get_parameter("diagnostics_period_s").value, self._on_diagnostics,
                          callback_group=group)
        self._simulator_api = SimulatorApi(self, group)

        path = self.get_parameter("scenario_path").value
        if path:
            ok, message, _ = self._load(lambda: vtap_scenario.load_file(path))
            self._log(ok, message)
        self._physics = threading.Thread(target=self._physics_loop, name="vtap_sim physics", daemon=True)
        self._physics.start()

    def _log(self, ok: bool, message: str) -> None:
        # rclpy refuses two severities from one call site: one line per severity
        if ok:
            self.get_logger().info(message)
        else:
            self.get_logger().warning(message)

    # ---- lifecycle ---------------------------------------------------------------------------------------------
    def stop(self) -> None:
        """Stop the physics thread (before the node is destroyed)."""
        self._stop.set()
        self._wake.set()
        self._physics.join(timeout=10.0)

    # ---- the physics thread ------------------------------------------------------------------------------------
    def _physics_loop(self) -> None:
        while not self._stop.is_set():
            try:
                stepped = self._tick()
            except Exception as exc:  # a blow-up or an engine error: report, stop the program, stay alive
                self._on_fault(exc)
                stepped = False
            if not stepped:
                self._wake.wait(0.02)
                self._wake.clear()

    def _tick(self) -> bool:
        """One batch. Returns whether the world stepped (False: idle, paused or waiting at a horizon)."""
        with self._lock:
            exp = self._experiment
            if exp is None or self._paused:
                return False
            t_before = exp.time_s
            until = min(self._next_particles_s, self._next_metrics_s, self._next_clock_s)
            result = exp.advance(int(self.get_parameter("batch_steps").value),
                                 until_s=until if until > t_before else None)
            self._handle_events(exp, result.events)
            self._count_rate(result.steps, exp.time_s - t_before, exp.step_wall_s)
            if result.steps:
                self._publish_due(exp)
            self._check_program_timeout(exp, result.steps)
        self._pace(result.steps, exp)
        return result.steps > 0

    def _handle_events(self, exp: Experiment, events: list) -> None:
        for ev in events:
            if isinstance(ev, Reading):
                self._metrics_pub.publish(conv.packing_metrics(ev.state, ev.t_s))
            elif isinstance(ev, PourFinished):
                self._publish_clock(exp)
                self._metrics_pub.publish(conv.packing_metrics(ev.state, exp.time_s))
                self._pour_outcome = ev
                self._pour_done.set()
            elif isinstance(ev, ProgramFinished):
                self._publish_clock(exp)
                self.get_logger().info(f"tap program {ev.program_id} finished at t = {ev.time_s:.6f} s")

    def _publish_due(self, exp: Experiment) -> None:
        t = exp.time_s
        if t >= self._next_clock_s:
            self._publish_clock(exp)
            self._next_clock_s = t + self.get_parameter("clock_publish_period_s").value
        if self._particles_period_s > 0 and t >= self._next_particles_s:
            self._publish_particles(exp)
            self._next_particles_s = t + self._particles_period_s
        if self._metrics_period_s > 0 and t >= self._next_metrics_s:
            self._metrics_pub.publish(conv.packing_metrics(exp.measure(), t))
            self._next_metrics_s = t + self._metrics_period_s

    def _publish_clock(self, exp: Experiment) -> None:
        t = exp.time_s
        self._clock_pub.publish(conv.clock_msg(t))
        self._pose_pub.publish(conv.container_pose(exp.container_z_m, t))

    def _publish_particles(self, exp: Experiment) -> None:
        w = exp.world
        if w.n_particles:
            self._particles_pub.publish(conv.point_cloud(w.positions, w.radii, w.velocities, w.species, exp.time_s))

    def _check_program_timeout(self, exp: Experiment, steps: int) -> None:
        if steps or not exp.plate.waiting(exp.time_s):
            self._waiting_since = None
            return
        now = time.monotonic()
        if self._waiting_since is None:
            self._waiting_since = now
        elif now - self._waiting_since > self.get_parameter("program_timeout_s").value:
            self.get_logger().error(f"abandoning {exp.plate.describe()}: no command for "
                                    f"{now - self._waiting_since:.0f} s; the container holds at rest")
            exp.plate.abort()
            self._waiting_since = None

    def _pace(self, steps: int, exp: Experiment) -> None:
        rtf = self.get_parameter("real_time_factor").value
        if rtf > 0 and steps:
            time.sleep(min(1.0, exp.world.dt_s * steps / rtf))

    def _count_rate(self, steps: int, sim_dt: float, step_wall_s: float) -> None:
        """Rates over windows of >= 1 s of wall time: steps/s, real-time factor, and the share of the wall time the
        engine stepped (World.step; the rest is this node's publishing, bookkeeping and waiting)."""
        self._rate_steps += steps
        self._rate_sim += sim_dt
        now = time.monotonic()
        if now - self._rate_wall >= 1.0:
            wall = now - self._rate_wall
            share = (step_wall_s - self._rate_step_wall) / wall
            self._last_rate = (self._rate_steps / wall, self._rate_sim / wall, share)
            self._rate_steps, self._rate_sim, self._rate_wall = 0, 0.0, now
            self._rate_step_wall = step_wall_s

    def _on_fault(self, exc: Exception) -> None:
        self._fault = f"{type(exc).__name__}: {exc}"
        self.get_logger().error(f"simulation stopped: {self._fault}")
        with self._lock:
            exp = self._experiment
            if exp is not None:
                exp.plate.abort()
                if exp.mode == POURING:
                    exp.cancel_pour()
                    self._pour_outcome = PourFinished(False, f"the engine failed: {self._fault}", exp.measure(0))
                    self._pour_done.set()

    # ---- idle and diagnostics timers ---------------------------------------------------------------------------
    def _on_idle_clock(self) -> None:
        """Repeat the (frozen) sim time for late joiners and for the tapper, which starts programs from it."""
        with self._lock:
            if self._experiment is not None:
                self._publish_clock(self._experiment)

    def _on_diagnostics(self) -> None:
        with self._lock:
            values = self._experiment.diagnostics() if self._experiment else {"mode": "no scenario"}
            name = self._experiment.scenario.name if self._experiment else ""
        steps_per_s, rtf, share = self._last_rate
        values = {"scenario": name, "paused": self._paused, "steps_per_s": steps_per_s, "real_time_factor": rtf,
                  "engine_time_share": share, **values}
        level = DiagnosticStatus.ERROR if self._fault else DiagnosticStatus.OK
        status = conv.diagnostic_status("vtap_sim: engine", level, self._fault or values["mode"], values)
        msg = DiagnosticArray(status=[status])
        msg.header.stamp = self.get_clock().now().to_msg()
        self._diag_pub.publish(msg)

    # ---- commands ----------------------------------------------------------------------------------------------
    def _on_plate(self, msg: PlateTrajectory) -> None:
        with self._lock:
            exp = self._experiment
            if exp is None or exp.mode != READY:
                state = "no scenario is loaded" if exp is None else f"the world is {exp.mode}"
                self.get_logger().error(f"plate_trajectory {msg.program_id}#{msg.chunk_index} rejected: {state}")
                return
            try:
                exp.plate.submit(conv.plate_chunk(msg), exp.time_s)
            except FieldError as exc:
                self.get_logger().error(f"plate_trajectory {msg.program_id}#{msg.chunk_index} rejected: {exc}")
                return
        self._wake.set()

    def _load(self, make_scenario) -> tuple[bool, str, Optional[vtap_scenario.Scenario]]:
        try:
            scenario = make_scenario()
            world_builder.check_time_step(scenario)
            exp = Experiment(scenario, threads=int(self.get_parameter("threads").value))
        except (ValueError, RuntimeError) as exc:
            return False, str(exc), None
        with self._lock:
            self._install(exp)
        return True, f"loaded scenario {scenario.name!r}: {scenario.description}", scenario

    def _install(self, exp: Experiment) -> None:
        self._experiment = exp
        self._rate_step_wall = exp.step_wall_s  # a new World: its own stepping-time counter
        self._fault = ""
        out = exp.scenario.outputs
        self._particles_period_s = out.particle_publish_period_s
        self._metrics_period_s = out.metrics_period_s
        t = exp.time_s
        self._next_particles_s = self._next_metrics_s = self._next_clock_s = t
        self._publish_clock(exp)
        if self._simulator_api is not None:
            self._simulator_api.on_reset()

    def _on_load_scenario(self, request: LoadScenario.Request, response: LoadScenario.Response):
        if bool(request.scenario_yaml) == bool(request.scenario_path):
            response.accepted = False
            response.message = "give exactly one of scenario_yaml and scenario_path"
            return response
        if request.scenario_yaml:
            ok, message, scenario = self._load(lambda: vtap_scenario.load_text(request.scenario_yaml))
        else:
            ok, message, scenario = self._load(lambda: vtap_scenario.load_file(request.scenario_path))
        response.accepted, response.message = ok, message
        if scenario is not None:
            response.scenario_name = scenario.name or ""
            response.normalised_yaml = scenario.to_yaml()
        self._log(ok, f"load_scenario: {message}")
        return response

    def reset_world(self) -> tuple[bool, str]:
        """Rebuild the loaded scenario's world (container empty, t = 0). Returns (ok, message)."""
        with self._lock:
            if self._experiment is None:
                return False, "no scenario is loaded"
            scenario = self._experiment.scenario
            ok, message, _ = self._load(lambda: scenario)
        return ok, (f"reset: {scenario.name} rebuilt, container empty" if ok else message)

    def _on_reset(self, _request: Trigger.Request, response: Trigger.Response):
        response.success, response.message = self.reset_world()
        return response

    def _on_pause(self, _request: Trigger.Request, response: Trigger.Response):
        self._paused = True
        response.success, response.message = True, "paused"
        return response

    def _on_resume(self, _request: Trigger.Request, response: Trigger.Response):
        self._paused = False
        self._waiting_since = None  # the program timeout counts wall time while playing only
        self._wake.set()
        response.success, response.message = True, "resumed"
        return response

    def _on_save(self, request: Checkpoint.Request, response: Checkpoint.Response):
        with self._lock:
            exp = self._experiment
            if exp is None or exp.mode == POURING or exp.plate.active:
                state = "no scenario is loaded" if exp is None else \
                    "a pour is running" if exp.mode == POURING else "a tap program is running"
                response.success, response.message = False, f"cannot save now: {state}"
                return response
            try:
                exp.world.save(request.path)
            except (ValueError, RuntimeError, OSError) as exc:
                response.success, response.message = False, f"path = {request.path!r}: {exc}"
                return response
            response.success = True
            response.message = f"saved {exp.world.n_particles} grains at t = {exp.time_s:.6f} s to {request.path}"
        return response

    def _on_load_checkpoint(self, request: Checkpoint.Request, response: Checkpoint.Response):
        with self._lock:
            exp = self._experiment
            if exp is None:
                response.success, response.message = False, "load a scenario first (it names the container)"
                return response
            try:
                restored = Experiment.from_checkpoint(exp.scenario, request.path,
                                                      threads=int(self.get_parameter("threads").value))
            except (ValueError, RuntimeError, OSError) as exc:
                response.success, response.message = False, f"path = {request.path!r}: {exc}"
                return response
            self._install(restored)
            response.success = True
            response.message = f"restored {restored.world.n_particles} grains at t = {restored.time_s:.6f} s"
        return response

    # ---- the Pour action ---------------------------------------------------------------------------------------
    def _start_pour(self, goal: Pour.Goal) -> str:
        """Start the pour; returns '' or why it cannot start."""
        with self._lock:
            exp = self._experiment
            if exp is None:
                return "no scenario is loaded (call load_scenario first)"
            try:
                fill = psd = None
                if goal.fill_yaml:
                    fill = vtap_scenario.parse_fill(goal.fill_yaml)
                elif goal.psd_yaml:
                    psd = vtap_scenario.load_psd(goal.psd_yaml)
                    amount = {"mass_kg": float(goal.mass_kg)} if goal.mass_kg > 0 else {"count": int(goal.count)}
                    base = exp.scenario.fill
                    fill = vtap_scenario.parse_fill({"material": base.material, **amount})
                ke = float(goal.settle_kinetic_energy_per_grain_j)
                if not ke >= 0:
                    raise FieldError("settle_kinetic_energy_per_grain_j", ke, ">= 0 J (0 = the scenario's)")
                self._pour_done.clear()
                self._pour_outcome = None
                exp.start_pour(fill=fill, psd=psd, settle_ke_per_grain_j=ke)
            except (ValueError, RuntimeError) as exc:
                return str(exc)
        self._wake.set()
        return ""

    def _execute_pour(self, goal_handle) -> Pour.Result:
        result = Pour.Result()
        error = self._start_pour(goal_handle.request)
        if error:
            result.success, result.message = False, error
            goal_handle.abort()
            return result
        while not self._pour_done.wait(0.25):
            if goal_handle.is_cancel_requested:
                with self._lock:
                    exp = self._experiment
                    if exp is not None:
                        exp.cancel_pour()
                        state = exp.measure(0)
                result.success, result.message = False, "cancelled: the bed stays as it fell so far"
                result.metrics = conv.packing_metrics(state, state.time_s)
                goal_handle.canceled()
                return result
            with self._lock:
                exp = self._experiment
                if exp is None or exp.mode != POURING:
                    break
                _, ke, _ = exp.pour_progress()
                placed, batches = exp.pour_batches()
                inserted, total = exp.pour_grains()  # a pour in batches (fill.stages) inserts as it goes
                feedback = Pour.Feedback(phase="inserting" if placed < batches else "falling", inserted=inserted,
                                         total=total, kinetic_energy_j=ke * exp.world.n_particles,
                                         sim_time_s=exp.time_s)
            goal_handle.publish_feedback(feedback)
        outcome = self._pour_outcome
        if outcome is None:
            result.success, result.message = False, "the pour was interrupted (reset or a new scenario)"
            goal_handle.abort()
            return result
        goal_handle.publish_feedback(Pour.Feedback(phase="settled", inserted=outcome.state.particle_count,
                                                   total=outcome.state.particle_count,
                                                   kinetic_energy_j=outcome.state.kinetic_energy_j,
                                                   sim_time_s=outcome.state.time_s))
        result.success, result.message = outcome.settled, outcome.message
        result.metrics = conv.packing_metrics(outcome.state, outcome.state.time_s)
        result.bulk_volume_m3 = outcome.state.volume_m3
        result.bulk_density_kgpm3 = outcome.state.apparent_density_kgpm3
        if outcome.settled:
            goal_handle.succeed()
        else:
            goal_handle.abort()
        return result


def main(args=None) -> None:
    with ros_node(SimulationNode, args) as node:
        rclpy.spin(node, MultiThreadedExecutor(num_threads=4))


if __name__ == "__main__":
    main()
