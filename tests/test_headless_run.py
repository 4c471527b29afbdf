"""The headless runner gives the readings `vtap run` gives: the same steps as the node set, without ROS.

`vtap run scenarios/tiny.yaml` (pour, bulk reading, RunTaps through the tapper and the simulation node, real DDS)
and vtap_bringup.headless_run.run_headless on the same scenario must agree: the same taps read, the same apparent
density after every tap, the same bulk packing, the same tester's report. The physics is deterministic and the
plate protocol makes it independent of message timing, so the agreement is to rounding (1e-12 relative, the
densities go through float64 messages unchanged); a mismatch means the runner does not take the node set's steps.
A pour-only variant (tap.schedule: []) gives the same bulk reading through `vtap run` and headless. tiny.yaml rests
0.15 s before each of its program's readings (tap.rest_before_reading_s), so the agreement also shows that the
tapper node plans the same rests as the headless runner; the last test shows what the rest does to a reading.
"""
import json
import pathlib
import subprocess
import sys

import pytest
import yaml

import vtap_scenario
from vtap_bringup.headless_run import clock_time_s, run_headless
from vtap_scenario.variants import with_changes

REPO = pathlib.Path(__file__).resolve().parent.parent
VTAP = pathlib.Path(sys.prefix) / "bin" / "vtap"
REL = 1e-12


def vtap_run(scenario: pathlib.Path, out: pathlib.Path) -> dict:
    done = subprocess.run([str(VTAP), "run", str(scenario), "--out", str(out), "--quiet", "--no-record"], cwd=REPO,
                          capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stdout[-3000:] + done.stderr[-3000:]
    return json.loads((out / "report.json").read_text())


def test_headless_readings_are_those_of_vtap_run(tmp_path):
    path = REPO / "scenarios" / "tiny.yaml"
    ros = vtap_run(path, tmp_path / "ros")
    headless = run_headless(vtap_scenario.load_file(path)).to_dict()
    assert headless["taps"]["tap_index"] == ros["taps"]["tap_index"]
    assert headless["taps"]["apparent_density_kgpm3"] == pytest.approx(ros["taps"]["apparent_density_kgpm3"], rel=REL)
    assert headless["taps"]["bed_height_m"] == pytest.approx(ros["taps"]["bed_height_m"], rel=REL)
    assert headless["pour"]["bulk_packing_fraction"] == pytest.approx(ros["pour"]["bulk_packing_fraction"], rel=REL)
    assert headless["pour"]["particle_count"] == ros["pour"]["particle_count"] == 120
    for key in ("hausner_ratio", "compressibility_index_percent", "tapped_packing_fraction", "total_taps"):
        assert headless["report"][key] == pytest.approx(ros["report"][key], rel=REL), key
    assert headless["report"]["reading_taps"] == ros["report"]["reading_taps"]
    assert headless["taps"]["message"] == ros["taps"]["message"]


def test_a_pour_only_scenario_runs_headless_and_through_vtap_run(tmp_path):
    data = yaml.safe_load((REPO / "scenarios" / "tiny.yaml").read_text())
    data["name"] = "tiny_pour_only"
    data["tap"] = {"schedule": [], "extension_taps": 0}
    path = tmp_path / "tiny_pour_only.yaml"
    path.write_text(yaml.safe_dump(data))
    ros = vtap_run(path, tmp_path / "ros")
    assert ros["pour_only"] is True and "taps" not in ros
    headless = run_headless(vtap_scenario.load_file(path))
    assert headless.readings == [] and headless.report is None
    assert headless.bulk.bulk_packing_fraction == pytest.approx(ros["pour"]["bulk_packing_fraction"], rel=REL)
    assert headless.bulk.apparent_density_kgpm3 == pytest.approx(ros["pour"]["bulk_density_kgpm3"], rel=REL)


def test_the_program_reads_the_bed_at_the_end_of_the_rest_when_it_is_still():
    tiny = vtap_scenario.load_file(REPO / "scenarios" / "tiny.yaml")
    rest_s = tiny.tap.rest_before_reading_s
    assert rest_s == 0.15
    rested = run_headless(tiny)
    hurried = run_headless(with_changes(tiny, "tiny", {"tap.rest_before_reading_s": 0.0}))
    program = [tap for tap, _ in rested.program_readings]
    assert program[:2] == [2, 4] and rested.taps == list(range(program[-1] + 1))  # the taps and their indices stay
    assert hurried.taps[:5] == rested.taps[:5]
    # reading times: tap i ends at t0 + i / f plus the rests taken up to and including its own reading
    f = tiny.tap.frequency_hz
    t0 = clock_time_s(rested.bulk.time_s)
    for r in rested.readings:
        rests = sum(1 for tap in program if tap <= r.tap_index)
        assert r.t_s == pytest.approx(t0 + r.tap_index / f + rests * rest_s, abs=1e-9), r.tap_index
        assert 0.0 <= r.state.time_s - r.t_s < 1e-5  # the first step at or after it (dt = 2.2 us here)
    # before the first rest both runs are the same run, bit for bit
    for a, b in zip(rested.readings[:2], hurried.readings[:2], strict=True):
        assert (a.t_s, a.state.bed_height_m, a.state.kinetic_energy_j) == (b.t_s, b.state.bed_height_m,
                                                                           b.state.kinetic_energy_j)
    # the first program reading (tap 2) after the rest: the bed has stopped moving. Measured (2026-12-15, the
    # generic and the x86-64-v3 build of the engine, which round differently and so give two realizations):
    # kinetic energy 3.7e-11 / 1.6e-11 J after the 0.15 s rest against 4.7e-7 / 5.4e-7 J at the end of the cycle
    # (>10000x less); asserted: 100x less, and below the pour's own "settled" threshold per grain (fill.settle,
    # 1e-9 J here; measured 3e-13 J). After 0.1 s the two builds gave 7.5e-10 and 1.5e-8 J: a few grains still
    # creep, which is why tiny.yaml rests 0.15 s.
    still, moving = rested.readings[2].state, hurried.readings[2].state
    assert still.kinetic_energy_j < 0.01 * moving.kinetic_energy_j
    assert still.kinetic_energy_j / still.particle_count < tiny.fill.settle.kinetic_energy_per_grain_j


def test_the_headless_pour_reports_its_progress_until_the_bed_settles():
    # progress(sim time since the pour started, kinetic energy per grain, fastest grain) after every batch of
    # steps: what vtap validate's status lines during a long pour are made of
    from vtap_bringup.headless_run import pour
    from vtap_sim.experiment import Experiment

    exp = Experiment(vtap_scenario.load_file(REPO / "scenarios" / "tiny.yaml"), threads=1)
    calls = []
    finished = pour(exp, progress=lambda t, ke, v: calls.append((t, ke, v)))
    assert finished.settled and len(calls) > 1
    times = [t for t, _, _ in calls]
    assert times == sorted(times) and 0.0 < times[0] and times[-1] <= finished.state.time_s
    assert all(ke >= 0.0 and v >= 0.0 for _, ke, v in calls)
    assert calls[0][2] > calls[-1][2]  # the grains fall, then come to rest
