"""Every scenarios/*.yaml loads, is documented at its top, and round-trips through its normal form."""
from pathlib import Path

import pytest

import vtap_scenario
from vtap_scenario import feasibility

REPO = Path(__file__).resolve().parents[3]
FILES = sorted((REPO / "scenarios").glob("*.yaml"))


def test_the_demo_and_smoke_scenarios_exist():
    names = {f.stem for f in FILES}
    assert {"default", "smoke"} <= names


@pytest.mark.parametrize("path", FILES, ids=[f.stem for f in FILES])
def test_scenario_file_loads_and_round_trips(path):
    s = vtap_scenario.load(path)
    assert s.name == path.stem
    again = vtap_scenario.load(s.to_yaml())
    assert again == s
    assert again.to_yaml() == s.to_yaml()


@pytest.mark.parametrize("path", FILES, ids=[f.stem for f in FILES])
def test_scenario_file_is_documented_at_its_top(path):
    head = path.read_text().splitlines()[:6]
    assert head[0].startswith(f"# {path.stem}"), "first line: '# <name> — what it is'"
    assert sum(line.startswith("#") for line in head) >= 4
    assert "expect" in path.read_text().split("\nname:")[0].lower(), "say what to expect"


def test_default_is_the_documented_demo():
    s = vtap_scenario.load(REPO / "scenarios" / "default.yaml")
    grains = feasibility.fill_solid_volume_m3(s) / (3.141592653589793 / 6 * s.psd.mean_cube_diameter_m3)
    # Sized for `make demo` to finish in about two minutes on 2 cores (see the file's header).
    assert 300 <= grains <= 800
    assert s.tap.profile == "paper_3mm_4hz" and 10 <= s.tap.max_taps <= 20
    assert s.grain_material.youngs_modulus_pa == 5e7


def test_smoke_is_small():
    s = vtap_scenario.load(REPO / "scenarios" / "smoke.yaml")
    assert s.fill.count <= 500 and s.tap.max_taps <= 10
