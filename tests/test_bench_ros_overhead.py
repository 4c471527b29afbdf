"""The ROS overhead benchmark (python -m vtap_bringup.bench_ros_overhead) at a tiny size: it runs both sides (bare
engine and the real node process with a subscriber process over DDS) and reports sane, consistent fields. No timing
threshold: the machine is shared and the figures are what the benchmark is for, not what this test checks."""
import json
import math
import pathlib
import subprocess
import sys

import pytest

REPO = pathlib.Path(__file__).resolve().parent.parent


@pytest.fixture(scope="module")
def tiny_bench(tmp_path_factory):
    out = tmp_path_factory.mktemp("bench_ros")
    proc = subprocess.run([sys.executable, "-m", "vtap_bringup.bench_ros_overhead", "--scenario",
                           str(REPO / "scenarios" / "tiny.yaml"), "--taps", "1", "--rounds", "1",
                           "--batch-steps", "200,50", "-o", str(out), "--timeout-s", "120"],
                          cwd=REPO, capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    return out, proc, json.loads((out / "results.json").read_text())


def test_both_sides_step_the_same_phase(tiny_bench):
    _, _, res = tiny_bench
    assert res["grains"] == 120 and res["taps"] == 1
    sides = [(r["side"], r["batch_steps"]) for r in res["runs"]]
    assert sides == [("bare", None), ("node", 200), ("node", 50)]
    bare, *nodes = res["runs"]
    # the bare run steps from the program start to the first step at or after the last horizon: the planned count
    # (one step of slack for the rounding of the start time to the nanosecond, as /clock carries it)
    assert abs(bare["steps"] - res["phase_steps"]) <= 1
    for r in nodes:
        # the subscriber's window opens at the first /clock change (one clock period of 1 ms of sim time after the
        # start, i.e. a few hundred steps here) and closes at the end of the taps
        assert 0.9 * res["phase_steps"] <= r["window_steps"] <= res["phase_steps"] + 1
        assert r["window_sim_s"] == pytest.approx(r["window_steps"] * res["dt_s"], rel=1e-6)


def test_rates_ratios_and_messages_are_consistent(tiny_bench):
    _, proc, res = tiny_bench
    for r in res["runs"]:
        assert math.isfinite(r["steps_per_s"]) and r["steps_per_s"] > 0
        assert r["steps_per_s"] == pytest.approx(r["steps"] / r["wall_s"], rel=1e-3)
        assert r["load_1min"] >= 0.0
    s = res["summary"]
    assert s["bare_steps_per_s_median"] == res["runs"][0]["steps_per_s"]
    for b, run in zip(("200", "50"), res["runs"][1:], strict=True):
        n = s["node"][b]
        assert n["ratio"] == pytest.approx(run["steps_per_s"] / res["runs"][0]["steps_per_s"])
        # tiny.yaml publishes a cloud every 0.05 s and metrics every 0.1 s of sim time; one tap is 0.1 s: the
        # subscriber must have received clouds and /clock ticks within the window (the reading of tap 1 closes it)
        assert run["particles_messages"] >= 1 and run["particles_bytes_per_s"] > 0
        assert n["clock_changes_per_s_median"] > 0
    assert "of bare" in proc.stdout
    assert "bench-ros: round 1/1: bare engine" in proc.stderr


def test_plot_is_written(tiny_bench):
    out, _, _ = tiny_bench
    png = out / "bench_ros_overhead.png"
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_bad_batch_steps_is_refused_naming_the_option():
    proc = subprocess.run([sys.executable, "-m", "vtap_bringup.bench_ros_overhead", "--batch-steps", "0"],
                          cwd=REPO, capture_output=True, text=True, timeout=60)
    assert proc.returncode == 2
    assert "--batch-steps" in proc.stderr and "[1, 100000]" in proc.stderr
