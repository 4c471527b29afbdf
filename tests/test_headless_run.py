"""The headless runner gives the readings `vtap run` gives: the same steps as the node set, without ROS.

`vtap run scenarios/tiny.yaml` (pour, bulk reading, RunTaps through the tapper and the simulation node, real DDS)
and vtap_bringup.headless_run.run_headless on the same scenario must agree: the same taps read, the same apparent
density after every tap, the same bulk packing, the same tester's report. The physics is deterministic and the
plate protocol makes it independent of message timing, so the agreement is to rounding (1e-12 relative, the
densities go through float64 messages unchanged); a mismatch means the runner does not take the node set's steps.
A pour-only variant (tap.schedule: []) gives the same bulk reading through `vtap run` and headless.
"""
import json
import pathlib
import subprocess
import sys

import pytest
import yaml

import vtap_scenario
from vtap_bringup.headless_run import run_headless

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
