"""`vtap report`: PNGs and a Markdown/HTML summary from a bag (rosbags, mcap writer) and from a run directory in
the format `vtap run` writes (report_dict + the capture), with errors that name the file and field."""
import json
import pathlib
import subprocess
import sys

import numpy as np
import pytest
import synthetic_bag

from vtap_report.report_builder import write_report
from vtap_report.run_capture import CaptureState
from vtap_report.run_data import RunDataError, load_run

VTAP = pathlib.Path(sys.prefix) / "bin" / "vtap"
PNG = b"\x89PNG\r\n\x1a\n"


def assert_png(path: pathlib.Path) -> None:
    data = path.read_bytes()
    assert data[:8] == PNG and len(data) > 10_000, path


def test_report_from_a_rosbags_bag(rosbags_bag, tmp_path):
    result = write_report(rosbags_bag, tmp_path / "r")
    names = {p.name for p in result.files}
    assert names == {"tap_curve.png", "layer_profiles.png", "segregation.png", "report.md", "report.html",
                     "fits.json"}
    for name in ("tap_curve.png", "layer_profiles.png", "segregation.png"):
        assert_png(tmp_path / "r" / name)
    fit = result.fits["inverse_log"]
    assert fit.ok and fit.values["rho_f"] == pytest.approx(synthetic_bag.LAW["rho_f"], rel=1e-6)
    data = result.data
    assert data.tap_report_computed
    assert data.tap_report["hausner_ratio"] == pytest.approx(synthetic_bag.density(12) / synthetic_bag.density(0))
    assert data.tap_report["bulk_packing_fraction"] == pytest.approx(synthetic_bag.density(0) / 2500 * 1.01)
    np.testing.assert_allclose(data.apparent_packing_fraction, [synthetic_bag.density(n) / 2500 for n in range(13)])
    md = (tmp_path / "r" / "report.md").read_text()
    for text in ("Hausner ratio", "Carr compressibility index", "flowability (USP <1174>)", "excellent",
                 "rho_f", "beta", "+/-", "Segregation by species", "| 1 |", "computed here from the tap curve"):
        assert text in md, text
    html = (tmp_path / "r" / "report.html").read_text()
    assert html.startswith("<!DOCTYPE html>") and "<img src='tap_curve.png'" in html
    # species 1 sinks in the synthetic bag: its mean height drops below that of species 0 after tapping
    b, a = data.grains_before, data.grains_after
    assert a.z_m[a.species == 1].mean() < a.z_m[a.species == 0].mean()
    assert abs(b.z_m[b.species == 1].mean() - b.z_m[b.species == 0].mean()) < 5e-4
    fits = json.loads((tmp_path / "r" / "fits.json").read_text())
    assert set(fits) == {"inverse_log", "stretched_exp"}


def test_the_recorded_tap_report_and_scenario_are_used(tmp_path):
    recorded = {"method": "usp616_method2_low_drop", "drop_height_m": 0.003, "set_speed_taps_per_min": 250.0,
                "total_taps": 12, "sample_mass_kg": 0.002, "initial_volume_m3": 1.4e-6, "final_volume_m3": 1.3e-6,
                "bulk_density_kgpm3": 1428.6, "tapped_density_kgpm3": 1538.5, "hausner_ratio": 1.0769,
                "compressibility_index_percent": 7.14, "flowability_class": "excellent", "reading_taps": [4, 12],
                "reading_volumes_m3": [1.35e-6, 1.3e-6], "bulk_packing_fraction": 0.57,
                "tapped_packing_fraction": 0.61}
    mcap = synthetic_bag.write_mcap(tmp_path / "with_report.mcap", tap_report=recorded)
    data = load_run(mcap)
    assert not data.tap_report_computed
    assert data.tap_report == recorded
    assert data.scenario["seed"] == 11
    result = write_report(mcap)
    assert result.out_dir == tmp_path / "with_report-report"
    md = (result.out_dir / "report.md").read_text()
    assert "usp616_method2_low_drop" in md and "| seed | 11 |" in md and "4 taps: 1.3500 mL" in md


def run_dir_like_vtap_run(path: pathlib.Path, species=(0, 1)) -> pathlib.Path:
    """report.json exactly as `vtap run` writes it: report_dict over real interface messages + the capture fed
    with the simulation's own message conversions."""
    from geometry_msgs.msg import PoseStamped
    from vtap_interfaces.action import Pour, RunTaps
    from vtap_interfaces.msg import PackingMetrics
    from vtap_interfaces.srv import LoadScenario
    from vtap_sim.ros_conversions import point_cloud

    import vtap_scenario
    from vtap_bringup.commands.run import report_dict

    scenario = vtap_scenario.load_file(synthetic_bag.REPO / "scenarios" / "tiny.yaml")
    taps = list(range(0, 9))
    rho = [synthetic_bag.density(n) for n in taps]
    capture = CaptureState()
    rng = np.random.default_rng(3)
    n = 40
    sp = np.array([species[i % len(species)] for i in range(n)], dtype=np.uint32)
    for k in taps:
        t = 0.1 * k
        m = PackingMetrics(tap_index=k, apparent_density_kgpm3=rho[k], layer_edges_m=[0.0, 0.002, 0.004, 0.006],
                           layer_packing_fraction=[0.6, 0.58 + 0.002 * k, 0.5 + 0.005 * k])
        m.header.stamp.sec, m.header.stamp.nanosec = int(t), int(round((t % 1) * 1e9))
        capture.on_metrics(m)
        z = rng.uniform(0.001, 0.006, n) - (sp * 2e-4 * k)
        capture.on_cloud(point_cloud(np.column_stack([np.zeros(n), np.zeros(n), z]), np.full(n, 1e-3),
                                     np.zeros((n, 3)), sp, t + 0.01))
        pose = PoseStamped()
        pose.header.stamp.sec, pose.header.stamp.nanosec = int(t + 0.02), int(round(((t + 0.02) % 1) * 1e9))
        pose.pose.position.z = 5e-4
        capture.on_pose(pose)
    loaded = LoadScenario.Response(accepted=True, normalised_yaml=scenario.to_yaml())
    poured = Pour.Result(success=True, message="settled", bulk_volume_m3=1e-6, bulk_density_kgpm3=rho[0])
    poured.metrics.particle_count, poured.metrics.total_mass_kg = n, 0.002
    result = RunTaps.Result(success=True, message="done", tap_index=taps, apparent_density_kgpm3=rho,
                            packing_fraction=[r / 2500 for r in rho], bed_height_m=[0.006 - 1e-4 * k for k in taps])
    r = result.report
    r.method, r.total_taps, r.sample_mass_kg, r.hausner_ratio = "custom", 8, 0.002, rho[-1] / rho[0]
    r.initial_volume_m3, r.final_volume_m3 = 0.002 / rho[0], 0.002 / rho[-1]
    r.flowability_class, r.compressibility_index_percent = "excellent", 100 * (1 - rho[0] / rho[-1])
    r.reading_taps, r.reading_volumes_m3 = [2, 4, 8], [0.002 / rho[2], 0.002 / rho[4], 0.002 / rho[8]]
    report = report_dict(scenario, loaded, poured, result, 1.5)
    report.update(capture.to_dict())
    path.mkdir(parents=True)
    (path / "report.json").write_text(json.dumps(report, indent=2))
    return path


def test_report_from_a_run_dir_in_the_vtap_run_format(tmp_path):
    run = run_dir_like_vtap_run(tmp_path / "run")
    proc = subprocess.run([str(VTAP), "report", str(run)], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    out = run / "report"
    for name in ("tap_curve.png", "layer_profiles.png", "segregation.png"):
        assert_png(out / name)
    md = (out / "report.md").read_text()
    assert "# vtap tapped-density report: tiny" in md and "computed here" not in md
    assert "| seed | 3 |" in md and "| engine version | " in md and "8 taps:" in md
    data = load_run(run)
    assert [p.tap_index for p in data.profiles] == list(range(9))
    assert data.bulk_packing_fraction is not None and len(data.bulk_packing_fraction) == 9
    assert data.grains_before is not None and data.grains_after is not None
    assert "rho_f" in proc.stdout and "6 files" in proc.stdout


def test_the_capture_takes_before_from_frames_stamped_before_the_container_moved():
    from geometry_msgs.msg import PoseStamped
    from vtap_sim.ros_conversions import point_cloud

    capture = CaptureState()
    moving = PoseStamped()
    moving.header.stamp.sec, moving.pose.position.z = 2, 1e-4
    capture.on_pose(moving)                                  # arrives first, stamped t = 2 s
    for t, z in ((1.0, 0.003), (3.0, 0.002)):                # the frame at 1 s arrives late: still "before"
        capture.on_cloud(point_cloud(np.array([[0.0, 0.0, z]]), np.array([1e-3]), np.zeros((1, 3)),
                                     np.array([0], dtype=np.uint32), t))
    d = capture.to_dict()
    assert d["grains"]["before"]["sim_time_s"] == 1.0 and d["grains"]["after"]["sim_time_s"] == 3.0
    assert d["provenance"]["engine_version"]


def test_bad_run_dirs_name_the_file_and_the_field(tmp_path):
    run = run_dir_like_vtap_run(tmp_path / "run", species=(0,))
    report = json.loads((run / "report.json").read_text())
    del report["taps"]["tap_index"]
    (run / "report.json").write_text(json.dumps(report))
    with pytest.raises(RunDataError, match=r"report.json: taps: missing field 'tap_index'"):
        load_run(run)
    report["taps"]["tap_index"] = [0, 1]
    (run / "report.json").write_text(json.dumps(report))
    with pytest.raises(RunDataError, match="differ in length"):
        load_run(run)
    report["version"] = 99
    (run / "report.json").write_text(json.dumps(report))
    with pytest.raises(RunDataError, match="field 'version' is 99"):
        load_run(run)
    proc = subprocess.run([str(VTAP), "report", str(tmp_path / "nothing")], capture_output=True, text=True,
                          timeout=60)
    assert proc.returncode == 1 and "no such run directory or bag" in proc.stderr


def test_one_species_gives_no_segregation_plot(tmp_path):
    run = run_dir_like_vtap_run(tmp_path / "run", species=(0,))
    result = write_report(run)
    assert "segregation.png" not in {p.name for p in result.files}
    assert "One species" in (run / "report" / "report.md").read_text()
