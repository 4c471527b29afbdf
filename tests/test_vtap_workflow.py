"""The workflow as a user runs it: `vtap run` (a whole test through ROS, the report), `vtap up` (a supervised node
set that reports a killed node), and the same tap curve whatever the machine's load."""
import json
import os
import pathlib
import re
import signal
import subprocess
import sys
import time

import pytest

from vtap_bringup.commands.run import _goal_from_scenario
from vtap_bringup.experiment_client import ExperimentClient
from vtap_bringup.supervisor import NodeSet

import vtap_scenario

REPO = pathlib.Path(__file__).resolve().parent.parent
VTAP = pathlib.Path(sys.prefix) / "bin" / "vtap"
SUCCEEDED = 4


def vtap_run(scenario: str, out: pathlib.Path, timeout_s: float, *extra: str) -> subprocess.CompletedProcess:
    return subprocess.run([str(VTAP), "run", scenario, "--out", str(out), "--quiet", *extra], cwd=REPO,
                          capture_output=True, text=True, timeout=timeout_s)


def check_report(out: pathlib.Path, name: str) -> dict:
    report = json.loads((out / "report.json").read_text())
    assert report["format"] == "vtap-report" and report["version"] == 1 and report["scenario"] == name
    r, taps = report["report"], report["taps"]
    assert taps["success"] and taps["tap_index"] == list(range(len(taps["tap_index"])))
    assert r["total_taps"] == taps["tap_index"][-1]
    assert r["hausner_ratio"] == pytest.approx(r["initial_volume_m3"] / r["final_volume_m3"])
    assert r["bulk_density_kgpm3"] == pytest.approx(report["pour"]["bulk_density_kgpm3"])
    assert r["tapped_density_kgpm3"] == pytest.approx(taps["apparent_density_kgpm3"][-1])
    assert r["reading_taps"][-1] == r["total_taps"]
    summary = (out / "summary.txt").read_text()
    assert "Hausner ratio" in summary and "flow character" in summary
    return report


def test_vtap_run_does_the_whole_test_through_ros_and_writes_the_report(tmp_path):
    # (recording is tested in test_recorder.py; here it is switched off, which is tested too)
    out = vtap_run("scenarios/tiny.yaml", tmp_path / "run", 600, "--no-record")
    assert out.returncode == 0, out.stdout[-3000:] + out.stderr[-3000:]
    report = check_report(tmp_path / "run", "tiny")
    assert report["pour"]["particle_count"] == 120
    assert "Hausner ratio" in out.stdout
    assert "bag" not in report and not (tmp_path / "run" / "run").exists()
    assert not (tmp_path / "run" / "logs" / "recorder.log").exists()
    check_plots_and_summary(tmp_path / "run", report)


def check_plots_and_summary(out: pathlib.Path, report: dict) -> None:
    """The report `vtap run` writes at its end (vtap_report): PNGs, Markdown + HTML, the capture's extras."""
    for name in ("tap_curve.png", "layer_profiles.png"):
        assert (out / "report" / name).read_bytes()[:4] == b"\x89PNG", name
    md = (out / "report" / "report.md").read_text()
    assert "Hausner ratio" in md and "inverse-logarithmic" in md and "| seed | 3 |" in md
    assert (out / "report" / "report.html").is_file()
    assert [p["tap_index"] for p in report["profiles"]] == report["taps"]["tap_index"]
    assert len(report["grains"]["before"]["z_m"]) == len(report["grains"]["after"]["z_m"]) == 120
    assert report["provenance"]["engine_version"]


def test_vtap_up_reports_a_killed_node():
    proc = subprocess.Popen([str(VTAP), "up", "scenarios/tiny.yaml"], cwd=REPO, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)
    try:
        line = proc.stdout.readline()
        match = re.search(r"sim \(pid (\d+)\)", line)
        assert match, line
        sim_pid = int(match.group(1))
        time.sleep(2.0)
        assert proc.poll() is None, "vtap up ended before the kill"
        subprocess.run(["kill", "-KILL", str(sim_pid)], check=True)
        proc.wait(timeout=60)
        stderr = proc.stderr.read()
        assert proc.returncode == 1
        assert f"node sim (pid {sim_pid}) was killed by signal SIGKILL" in stderr, stderr
    finally:
        if proc.poll() is None:
            proc.send_signal(signal.SIGINT)
            proc.wait(timeout=30)
        proc.stdout.close()
        proc.stderr.close()


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM])
def test_vtap_up_stops_its_nodes_on_sigint_and_sigterm(sig):
    proc = subprocess.Popen([str(VTAP), "up", "scenarios/tiny.yaml", "--no-record"], cwd=REPO,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        line = proc.stdout.readline()
        pids = [int(p) for p in re.findall(r"\(pid (\d+)\)", line)]
        assert len(pids) == 2, line
        time.sleep(2.0)
        assert proc.poll() is None, "vtap up ended before the signal"
        proc.send_signal(sig)
        proc.wait(timeout=60)
        out = proc.stdout.read()
        assert proc.returncode == 0 and "vtap up: stopped" in out, (proc.returncode, out, proc.stderr.read())
        for pid in pids:  # the nodes were stopped and reaped, not left running
            with pytest.raises(ProcessLookupError):
                os.kill(pid, 0)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait(timeout=30)
        proc.stdout.close()
        proc.stderr.close()


def run_program(client: ExperimentClient, scenario_path: pathlib.Path):
    scenario = vtap_scenario.load_file(scenario_path)
    assert client.load_scenario(path=str(scenario_path)).accepted
    status, poured = client.pour()
    assert status == SUCCEEDED, poured.message
    status, result = client.run_taps(_goal_from_scenario(scenario), timeout_s=1200)
    assert status == SUCCEEDED and result.success, result.message
    return poured, result


@pytest.mark.slow
def test_same_program_same_tap_curve_under_cpu_load(tmp_path):
    scenario = REPO / "scenarios" / "tiny.yaml"
    nodes = NodeSet(["sim", "tapper"], log_dir=tmp_path / "logs").start()
    hogs = []
    client = None
    try:
        client = ExperimentClient(check=nodes.check)
        client.wait_for_nodes(timeout_s=60)
        quiet_pour, quiet = run_program(client, scenario)
        hogs = [subprocess.Popen([sys.executable, "-c", "while True: pass"]) for _ in range(3)]
        loaded_pour, loaded = run_program(client, scenario)
    finally:
        for hog in hogs:
            hog.kill()
            hog.wait()
        if client is not None:
            client.close()
        nodes.stop()
    assert loaded_pour.metrics.apparent_density_kgpm3 == quiet_pour.metrics.apparent_density_kgpm3
    assert list(loaded.tap_index) == list(quiet.tap_index)
    assert list(loaded.apparent_density_kgpm3) == list(quiet.apparent_density_kgpm3)  # exactly, bit for bit
    assert list(loaded.packing_fraction) == list(quiet.packing_fraction)
    assert list(loaded.bed_height_m) == list(quiet.bed_height_m)
    assert loaded.report.hausner_ratio == quiet.report.hausner_ratio


@pytest.mark.slow
def test_full_workflow_on_the_smoke_scenario(tmp_path):
    out = vtap_run("scenarios/smoke.yaml", tmp_path / "smoke", timeout_s=1800)
    assert out.returncode == 0, out.stdout[-3000:] + out.stderr[-3000:]
    report = check_report(tmp_path / "smoke", "smoke")
    assert report["pour"]["particle_count"] == 300
    assert report["report"]["reading_taps"][:2] == [2, 4]


def test_the_tapper_alone_refuses_a_goal_and_names_what_is_missing(tmp_path):
    from vtap_interfaces.action import RunTaps

    nodes = NodeSet(["tapper"], log_dir=tmp_path / "logs").start()
    client = None
    try:
        client = ExperimentClient(check=nodes.check)
        client.wait_for_nodes(timeout_s=60, tapper_only=True)
        status, result = client.run_taps(RunTaps.Goal(profile="paper_3mm_4hz", tap_count=2), timeout_s=60)
        assert status == 6 and "no simulation is listening" in result.message, result.message
        nodes.check()  # still alive
    finally:
        if client is not None:
            client.close()
        nodes.stop()
