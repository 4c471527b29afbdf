"""The node set as real processes on an isolated domain (tests/conftest.py), driven through its ROS interfaces only:
bad inputs then good ones, what the simulation publishes, a goal while another runs, cancellation."""
import math
import pathlib
import threading
import time

import numpy as np
import pytest
from geometry_msgs.msg import PoseStamped
from rclpy.qos import QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import PointCloud2
from vtap_interfaces.action import Pour, RunTaps


REPO = pathlib.Path(__file__).resolve().parent.parent
TINY = REPO / "scenarios" / "tiny.yaml"
SUCCEEDED, CANCELED, ABORTED = 4, 5, 6


def tiny_goal(**fields):
    base = dict(profile="custom", amplitude_m=1e-3, frequency_hz=10.0, tap_schedule=[2], extension_taps=0)
    base.update(fields)
    return RunTaps.Goal(**base)


def load_and_pour(lab):
    response = lab.load_scenario(path=str(TINY))
    assert response.accepted, response.message
    status, result = lab.pour()
    assert status == SUCCEEDED and result.success, result.message
    return result


def test_bad_scenarios_are_rejected_naming_the_field_then_a_good_one_loads(lab):
    text = TINY.read_text()
    impossible = text.replace("  count: 120\n", "  count: 120\n  column:\n    height_m: 0.005\n")
    response = lab.load_scenario(yaml_text=impossible)
    assert not response.accepted and response.message.startswith("fill.column.height_m"), response.message
    too_big_dt = text + "time_step:\n  dt_s: 1.0e-3\n"
    response = lab.load_scenario(yaml_text=too_big_dt)
    assert not response.accepted and response.message.startswith("time_step.dt_s"), response.message
    assert "stable limit" in response.message
    response = lab.load_scenario(path="/nonexistent/scenario.yaml")
    assert not response.accepted and "/nonexistent/scenario.yaml" in response.message
    response = lab.load_scenario(path=str(TINY))
    assert response.accepted and response.scenario_name == "tiny" and "seed: 3" in response.normalised_yaml


def test_pour_publishes_clock_particles_pose_and_metrics(lab):
    clouds, poses = [], []
    qos = QoSProfile(depth=5, reliability=ReliabilityPolicy.RELIABLE)
    sub_cloud = lab.node.create_subscription(PointCloud2, "/vtap/particles", clouds.append, qos)
    sub_pose = lab.node.create_subscription(PoseStamped, "/vtap/container_pose", poses.append, qos)
    try:
        poured = load_and_pour(lab)
        deadline = time.monotonic() + 10
        while not (clouds and poses) and time.monotonic() < deadline:
            time.sleep(0.05)
    finally:
        lab.node.destroy_subscription(sub_cloud)
        lab.node.destroy_subscription(sub_pose)
    m = poured.metrics
    assert m.particle_count == 120 and m.tap_index == 0 and m.bed_height_m > 0
    assert poured.bulk_density_kgpm3 == pytest.approx(m.apparent_density_kgpm3)
    assert poured.bulk_volume_m3 == pytest.approx(m.total_mass_kg / m.apparent_density_kgpm3)
    cloud = clouds[-1]
    assert [f.name for f in cloud.fields] == ["x", "y", "z", "radius", "vx", "vy", "vz", "species"]
    assert cloud.point_step == 32 and cloud.width == 120
    points = np.frombuffer(bytes(cloud.data), dtype=np.float32).reshape(120, 8)
    assert np.all((points[:, 3] >= 0.8e-3 - 1e-9) & (points[:, 3] <= 1.2e-3 + 1e-9))  # radii of the PSD
    assert poses[-1].pose.position.z == 0.0


@pytest.mark.parametrize("goal, field", [
    (tiny_goal(amplitude_m=math.nan), "amplitude_m"),
    (tiny_goal(amplitude_m=-1e-3), "amplitude_m"),
    (tiny_goal(frequency_hz=50.0), "frequency_hz"),
    (tiny_goal(profile="usp_999"), "profile"),
    (tiny_goal(tap_schedule=[]), "tap_count"),
    (tiny_goal(lift_shape="square"), "lift_shape"),
    (tiny_goal(lift_fraction=1.5), "lift_fraction"),
    (tiny_goal(impact_duration_s=math.nan), "impact_duration_s"),
    (tiny_goal(rest_before_reading_s=-0.1), "rest_before_reading_s"),
    (tiny_goal(rest_before_reading_s=math.inf), "rest_before_reading_s"),
])
def test_bad_goals_are_refused_with_the_field(lab, goal, field):
    status, result = lab.run_taps(goal, timeout_s=30)
    assert status == ABORTED and not result.success
    assert result.message.startswith(f"rejected: {field}"), result.message


def test_after_bad_goals_a_good_goal_runs_with_feedback_after_every_tap(lab):
    load_and_pour(lab)
    feedback = []
    status, result = lab.run_taps(tiny_goal(), on_feedback=feedback.append, timeout_s=300)
    assert status == SUCCEEDED and result.success, result.message
    assert list(result.tap_index) == [0, 1, 2]
    assert [fb.tap_index for fb in feedback] == [0, 1, 2]
    # tap 1 is read at the end of its cycle; tap 2, the program's reading, after the goal's default rest (0.5 s)
    period_s = 1.0 / 10.0
    assert feedback[1].sim_time_s - feedback[0].sim_time_s == pytest.approx(period_s, abs=1e-6)
    assert feedback[2].sim_time_s - feedback[1].sim_time_s == pytest.approx(period_s + 0.5, abs=1e-6)
    r = result.report
    assert r.total_taps == 2 and list(r.reading_taps) == [2] and r.method == "custom"
    assert r.hausner_ratio == pytest.approx(r.initial_volume_m3 / r.final_volume_m3)
    assert r.compressibility_index_percent == pytest.approx(100 * (1 - r.final_volume_m3 / r.initial_volume_m3))
    assert r.bulk_density_kgpm3 == pytest.approx(result.apparent_density_kgpm3[0])
    assert r.tapped_density_kgpm3 == pytest.approx(result.apparent_density_kgpm3[-1])
    assert r.flowability_class


def test_a_goal_while_a_program_runs_is_refused_and_cancel_leaves_the_bed_at_rest(lab):
    load_and_pour(lab)
    second = {}

    def on_feedback(fb):
        if fb.tap_index == 1 and not second:
            second["started"] = True
            threading.Thread(target=lambda: second.update(answer=lab.run_taps(tiny_goal(), timeout_s=60))).start()

    status, result = lab.run_taps(tiny_goal(tap_schedule=[6]), on_feedback=on_feedback, timeout_s=300,
                                  cancel_after_taps=2)
    assert status == CANCELED and not result.success, result.message
    assert "at rest" in result.message
    taps = list(result.tap_index)
    assert taps == list(range(len(taps))) and 3 <= len(taps) <= 7  # tap 0 .. the last commanded tap
    deadline = time.monotonic() + 30
    while "answer" not in second and time.monotonic() < deadline:
        time.sleep(0.05)
    busy_status, busy = second["answer"]
    assert busy_status == ABORTED and "busy" in busy.message, busy.message
    # the bed is intact and the machine free: the next program starts from where the cancelled one stopped
    status, again = lab.run_taps(tiny_goal(tap_schedule=[1]), timeout_s=300)
    assert status == SUCCEEDED, again.message
    assert again.apparent_density_kgpm3[0] == pytest.approx(result.apparent_density_kgpm3[-1], rel=1e-6)


def test_a_pour_in_batches_reports_the_grains_inserted_so_far(lab):
    # a Pour goal's own fill in three batches (fill.stages): the feedback counts the grains placed against the fill's.
    # Each batch waits the whole max_interval_s (a release speed no bed reaches): 0.4 s of sim time inserting, about
    # a second of wall time here, against feedback every 0.25 s
    response = lab.load_scenario(path=str(TINY))
    assert response.accepted, response.message
    feedback = []
    fill = ("material: glass_softer\ncount: 120\n"
            "stages:\n  count: 3\n  release_speed_mps: 1.0e-9\n  max_interval_s: 0.2\n"
            "settle:\n  kinetic_energy_per_grain_j: 1.0e-9\n  min_time_s: 0.08\n  max_time_s: 0.6\n")
    status, result = lab.pour(Pour.Goal(fill_yaml=fill), on_feedback=feedback.append, timeout_s=300)
    assert status == SUCCEEDED and result.success, result.message
    assert "after the last of 3 batches" in result.message and result.metrics.particle_count == 120
    inserting = [fb for fb in feedback if fb.phase == "inserting"]
    assert inserting and all(fb.total == 120 and fb.inserted in (40, 80) for fb in inserting), feedback
    assert feedback[-1].phase == "settled" and feedback[-1].inserted == feedback[-1].total == 120


def test_checkpoint_pause_resume_and_reset(lab, tmp_path):
    from std_srvs.srv import Trigger
    from vtap_interfaces.srv import Checkpoint

    def call(srv_type, name, request):
        client = lab.node.create_client(srv_type, f"/vtap/{name}")
        try:
            assert client.wait_for_service(timeout_sec=10)
            return lab._wait(client.call_async(request), name, 60)
        finally:
            lab.node.destroy_client(client)

    load_and_pour(lab)
    path = str(tmp_path / "poured.ckpt")
    saved = call(Checkpoint, "save_checkpoint", Checkpoint.Request(path=path))
    assert saved.success, saved.message
    status, first = lab.run_taps(tiny_goal(tap_schedule=[1]), timeout_s=300)
    assert status == SUCCEEDED, first.message
    restored = call(Checkpoint, "load_checkpoint", Checkpoint.Request(path=path))
    assert restored.success and "120 grains" in restored.message, restored.message
    assert call(Trigger, "pause", Trigger.Request()).success
    feedback = []
    result_box = {}
    worker = threading.Thread(target=lambda: result_box.update(r=lab.run_taps(
        tiny_goal(tap_schedule=[1]), on_feedback=feedback.append, timeout_s=300)))
    worker.start()
    time.sleep(3.0)
    assert len(feedback) <= 1  # paused: at most the tap-0 reading (taken before any step)
    assert call(Trigger, "resume", Trigger.Request()).success
    worker.join(timeout=300)
    status, again = result_box["r"]
    assert status == SUCCEEDED, again.message
    # the restored bed continues exactly like the saved one
    assert list(again.apparent_density_kgpm3) == list(first.apparent_density_kgpm3)
    bad = call(Checkpoint, "load_checkpoint", Checkpoint.Request(path=str(tmp_path / "missing.ckpt")))
    assert not bad.success and "missing.ckpt" in bad.message
    reset = call(Trigger, "reset", Trigger.Request())
    assert reset.success and "container empty" in reset.message
