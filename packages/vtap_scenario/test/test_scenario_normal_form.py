"""The normal form: every default filled in, plain-YAML readable, stable, and loading back to the same scenario."""
import dataclasses

import yaml

import vtap_scenario
from vtap_scenario import Scenario, from_mapping, load_psd, parse_fill


def test_defaults_are_filled(minimal):
    s = from_mapping(minimal)
    assert s.fill.column.packing_fraction == 0.25
    assert s.time_step.critical_fraction == 0.5
    assert s.tap.schedule == (10, 500, 1250) and s.tap.amplitude_m == 3e-3
    assert abs(s.measurement.layer_thickness_m - 2e-3) < 1e-9
    assert abs(s.measurement.wall_exclusion_m - 4e-3) < 1e-9
    assert s.grain_material.rolling_friction == 0.0
    assert s.fill_seed == 1


def test_round_trip_and_frozen(minimal):
    s = from_mapping(minimal)
    assert vtap_scenario.load(s.to_yaml()) == s
    try:
        s.seed = 3  # type: ignore[misc]
    except dataclasses.FrozenInstanceError:
        pass
    else:
        raise AssertionError("Scenario must be frozen")


def test_normal_form_reads_with_plain_safe_load(minimal):
    # other tools read the normalised text with yaml.safe_load (YAML 1.1): small numbers must stay numbers there
    s = from_mapping(minimal)
    data = yaml.safe_load(s.to_yaml())
    assert data["fill"]["settle"]["kinetic_energy_per_grain_j"] == 1e-10
    assert data["materials"]["glass"]["youngs_modulus_pa"] == 5e7
    assert from_mapping(data) == s


def test_name_defaults(minimal, tmp_path):
    del minimal["name"]
    assert from_mapping(minimal).name == "scenario"
    path = tmp_path / "my_case.yaml"
    path.write_text(yaml.safe_dump(minimal))
    assert vtap_scenario.load(path).name == "my_case"
    assert vtap_scenario.load(str(path)).name == "my_case"


def test_every_psd_kind_round_trips(minimal):
    kinds = [
        {"kind": "uniform", "min_m": 1.8e-3, "max_m": 2.2e-3},
        {"kind": "lognormal", "median_m": 1e-3, "geometric_std": 1.3, "min_m": 0.5e-3, "max_m": 2e-3},
        {"kind": "multimodal", "diameters_m": [3.5e-3, 0.5e-3, 0.1e-3], "mass_fractions": [70, 20, 10]},
        {"kind": "multimodal", "diameters_m": [3.5e-3, 0.5e-3], "mass_fractions": [70, 30], "relative_std": 0.1},
        {"kind": "multimodal", "diameters_m": [3.5e-3, 0.5e-3], "mass_fractions": [70, 30],
         "relative_std": [0.1, 0.2]},
        {"kind": "sieve", "edges_m": [1e-3, 1.5e-3, 2e-3], "mass_fractions": [1, 3]},
    ]
    for psd in kinds:
        minimal["psd"] = psd
        minimal["fill"]["mass_kg"] = 0.002
        s = from_mapping(minimal)
        d = s.psd.to_dict()
        for key, value in psd.items():
            assert d[key] == value or d[key] == [float(v) for v in value], (key, d[key], value)
        assert vtap_scenario.load(s.to_yaml()) == s


def test_psd_statistics():
    u = load_psd({"kind": "uniform", "min_m": 1e-3, "max_m": 3e-3})
    assert abs(u.mean_diameter_m - 2e-3) < 1e-12
    assert abs(u.mean_cube_diameter_m3 - (3e-3**4 - 1e-3**4) / (4 * 2e-3)) < 1e-15
    # the paper's mix: 70:20:10 by mass is ~98 % fines by count, so the number mean is near the fine size
    mix = load_psd({"kind": "multimodal", "diameters_m": [3.5e-3, 0.5e-3, 0.1e-3], "mass_fractions": [70, 20, 10]})
    assert mix.max_diameter_m == 3.5e-3 and mix.min_diameter_m == 0.1e-3
    assert mix.mean_diameter_m < 0.15e-3
    w = [70 / 3.5e-3**3, 20 / 0.5e-3**3, 10 / 0.1e-3**3]
    expected = sum(wi * d**3 for wi, d in zip(w, [3.5e-3, 0.5e-3, 0.1e-3], strict=True)) / sum(w)
    assert abs(mix.mean_cube_diameter_m3 / expected - 1) < 1e-12


def test_sections_load_on_their_own():
    fill = parse_fill("material: glass\ncount: 500\n")
    assert fill.count == 500 and fill.column.packing_fraction == 0.25
    psd = load_psd("kind: normal\nmean_m: 2e-3\nstd_m: 2e-4\nmin_m: 1.6e-3\nmax_m: 2.4e-3\n")
    assert psd.to_dict()["mean_m"] == 2e-3


def test_scenario_fields_are_documented():
    for f in dataclasses.fields(Scenario):
        assert f.metadata.get("doc"), f.name


def test_unambiguous_loaders(minimal, tmp_path):
    path = tmp_path / "case.yaml"
    path.write_text(yaml.safe_dump(minimal))
    assert vtap_scenario.load_file(path) == vtap_scenario.load_text(path.read_text())
    try:
        vtap_scenario.load_text(str(path))  # a path given as text is not a scenario
    except vtap_scenario.ScenarioError as err:
        assert err.field == "<scenario>"
    else:
        raise AssertionError("a path must not load as text")
