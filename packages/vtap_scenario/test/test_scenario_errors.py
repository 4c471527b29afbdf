"""Bad input: each error names the field (dotted path), the value and the allowed range."""
import math

import pytest
import yaml

import vtap_scenario
from vtap_scenario import ScenarioError, from_mapping


def error_for(data) -> ScenarioError:
    with pytest.raises(ScenarioError) as info:
        from_mapping(data) if not isinstance(data, str) else vtap_scenario.load(data)
    return info.value


def test_the_minimal_scenario_is_valid(minimal):
    s = from_mapping(minimal)
    assert s.fill.mass_kg == 0.018 and s.tap.frequency_hz == 4.0


def test_negative_mass_message_names_field_value_and_range(minimal):
    minimal["fill"]["mass_kg"] = -1.0
    err = error_for(minimal)
    assert str(err) == "fill.mass_kg = -1.0: allowed > 0 kg"
    assert err.field == "fill.mass_kg" and err.value == -1.0 and "kg" in err.allowed
    assert isinstance(err, ValueError)


@pytest.mark.parametrize("section, key, typo, suggestion", [
    ("fill", "mass_kg", "mas_kg", "mass_kg"),
    ("container", "diameter_m", "diameter", "diameter_m"),
    (None, "contact_model", "contact_modle", "contact_model"),
])
def test_unknown_keys_are_errors_with_a_suggestion(minimal, section, key, typo, suggestion):
    target = minimal if section is None else minimal[section]
    target[typo] = target.pop(key, "hertz_mindlin")
    err = error_for(minimal)
    assert err.field == (typo if section is None else f"{section}.{typo}")
    assert f"did you mean {suggestion!r}" in str(err)


def test_unknown_key_deep_in_a_section(minimal):
    minimal["fill"]["settle"] = {"kinetic_energy_per_grain": 1e-10}
    err = error_for(minimal)
    assert err.field == "fill.settle.kinetic_energy_per_grain"
    assert "kinetic_energy_per_grain_j" in str(err)


def test_missing_required_field(minimal):
    del minimal["container"]["diameter_m"]
    err = error_for(minimal)
    assert err.field == "container.diameter_m" and "missing" in str(err)


def test_missing_section(minimal):
    del minimal["fill"]
    assert error_for(minimal).field == "fill.material"


@pytest.mark.parametrize("dt", [0.0, -1e-5])
def test_dt_must_be_positive(minimal, dt):
    minimal["time_step"] = {"dt_s": dt}
    err = error_for(minimal)
    assert err.field == "time_step.dt_s" and err.value == dt and "(0," in err.allowed


def test_dt_and_critical_fraction_are_alternatives(minimal):
    minimal["time_step"] = {"dt_s": 1e-5, "critical_fraction": 0.5}
    assert error_for(minimal).field == "time_step.critical_fraction"
    minimal["time_step"] = {"dt_s": 1e-5}
    s = from_mapping(minimal)
    assert s.time_step.dt_s == 1e-5 and s.time_step.critical_fraction is None


def test_mass_and_count_are_alternatives(minimal):
    minimal["fill"]["count"] = 100
    err = error_for(minimal)
    assert err.field == "fill.count" and "exactly one" in err.allowed
    del minimal["fill"]["mass_kg"]
    assert from_mapping(minimal).fill.count == 100
    del minimal["fill"]["count"]
    assert error_for(minimal).field == "fill.count"


def test_fill_that_cannot_fit_its_insertion_column(minimal):
    minimal["fill"]["mass_kg"] = 0.2  # ~19000 grains: a 0.25 column would be ~0.7 m tall in a 0.12 m cylinder
    err = error_for(minimal)
    assert err.field == "fill.mass_kg" and err.value == 0.2
    assert "kg" in err.allowed and "insertion column" in str(err)
    # the allowed amount really is the limit
    limit = float(err.allowed.split()[1])
    minimal["fill"]["mass_kg"] = 0.99 * limit
    from_mapping(minimal)


def test_fill_by_count_that_cannot_fit(minimal):
    del minimal["fill"]["mass_kg"]
    minimal["fill"]["count"] = 20000
    err = error_for(minimal)
    assert err.field == "fill.count" and "grains" in err.allowed


def test_fixed_column_too_short_for_the_grains(minimal):
    minimal["fill"]["column"] = {"height_m": 0.02}  # 18 g of glass in a 2 cm column: packing ~0.9
    err = error_for(minimal)
    assert err.field == "fill.column.height_m" and "packing fraction" in str(err)
    minimal["fill"]["column"] = {"height_m": 0.02, "packing_fraction": 0.3}
    assert error_for(minimal).field == "fill.column.packing_fraction"


def test_insertion_packing_fraction_range(minimal):
    minimal["fill"]["column"] = {"packing_fraction": 0.6}
    err = error_for(minimal)
    assert err.field == "fill.column.packing_fraction" and "0.5]" in err.allowed


def test_largest_grain_wider_than_the_cylinder(minimal):
    minimal["psd"] = {"kind": "multimodal", "diameters_m": [2e-3, 30e-3], "mass_fractions": [1, 1]}
    err = error_for(minimal)
    assert err.field == "psd.diameters_m" and "wider than the cylinder" in str(err)


@pytest.mark.parametrize("change, field", [
    ({"profile": "paper_3mm"}, "tap.profile"),
    ({"profile": "custom"}, "tap.amplitude_m"),
    ({"profile": "custom", "amplitude_m": 3e-3}, "tap.frequency_hz"),
    ({"amplitude_m": float("nan")}, "tap.amplitude_m"),
    ({"amplitude_m": -3e-3}, "tap.amplitude_m"),
    ({"frequency_hz": 50.0}, "tap.frequency_hz"),
    ({"frequency_hz": 0.0}, "tap.frequency_hz"),
    ({"lift_shape": "sine"}, "tap.lift_shape"),
    ({"schedule": [10, 5]}, "tap.schedule[1]"),
    ({"schedule": []}, "tap.extension_taps"),  # pour-only needs extension_taps: 0
    ({"schedule": {}}, "tap.schedule"),
    ({"schedule": [10, 500, 1250], "max_taps": 1000}, "tap.max_taps"),
    ({"extension_tolerance_percent": 0}, "tap.extension_tolerance_percent"),
    ({"rest_before_reading_s": -0.1}, "tap.rest_before_reading_s"),
    ({"rest_before_reading_s": float("nan")}, "tap.rest_before_reading_s"),
    ({"rest_before_reading_s": float("inf")}, "tap.rest_before_reading_s"),
    ({"rest_before_reading_s": 61.0}, "tap.rest_before_reading_s"),
    ({"rest_before_reading_s": None}, "tap.rest_before_reading_s"),
    ({"rest_before_reading_s": "0.2 s"}, "tap.rest_before_reading_s"),
])
def test_bad_tap_programs(minimal, change, field):
    minimal["tap"] = change
    err = error_for(minimal)
    assert err.field == field, str(err)


def test_unknown_preset_suggests_the_closest(minimal):
    minimal["tap"] = {"profile": "paper_3mm_4Hz"}
    assert "did you mean 'paper_3mm_4hz'" in str(error_for(minimal))


def test_drop_that_does_not_fit_the_cycle(minimal):
    minimal["tap"] = {"profile": "custom", "amplitude_m": 0.014, "frequency_hz": 8.0}
    err = error_for(minimal)
    assert err.field == "tap.frequency_hz" and "does not fit" in str(err)
    max_f = float(err.allowed.split()[1])
    minimal["tap"]["frequency_hz"] = max_f * 0.999
    from_mapping(minimal)


def test_custom_profile_is_filled_in(minimal):
    minimal["tap"] = {"profile": "custom", "amplitude_m": 5e-3, "frequency_hz": 2.0, "lift_shape": "cycloidal"}
    s = from_mapping(minimal)
    assert (s.tap.lift_fraction, s.tap.impact_duration_s) == (0.75, 1e-3)
    p = s.tap_profile()
    assert p.amplitude_m == 5e-3 and p.lift_shape == "cycloidal"


def test_unknown_material_reference(minimal):
    minimal["fill"]["material"] = "glas"
    err = error_for(minimal)
    assert err.field == "fill.material" and "did you mean 'glass'" in str(err)


def test_material_ranges(minimal):
    minimal["materials"]["glass"]["poisson_ratio"] = 0.5
    err = error_for(minimal)
    assert err.field == "materials.glass.poisson_ratio" and "0.5)" in err.allowed


def test_a_number_given_as_text_or_bool(minimal):
    minimal["container"]["height_m"] = "0.12"
    assert error_for(minimal).field == "container.height_m"
    minimal["container"]["height_m"] = True
    assert error_for(minimal).field == "container.height_m"


def test_wall_exclusion_larger_than_the_radius(minimal):
    minimal["measurement"] = {"wall_exclusion_m": 0.012}
    assert error_for(minimal).field == "measurement.wall_exclusion_m"


@pytest.mark.parametrize("psd, field", [
    ({"kind": "gaussian"}, "psd.kind"),
    ({"mean_m": 1e-3}, "psd.kind"),
    ({"kind": "normal", "mean_m": 2e-3, "std_m": 2e-4, "min_m": 1e-3}, "psd.max_m"),
    ({"kind": "normal", "mean_m": 2e-3, "std_m": 2e-4, "min_m": 1e-3, "max_m": 3e-3, "sd_m": 1}, "psd.sd_m"),
    ({"kind": "normal", "mean_m": 5e-3, "std_m": 2e-4, "min_m": 1e-3, "max_m": 3e-3}, "psd.mean_m"),
    ({"kind": "uniform", "min_m": 2e-3, "max_m": 1e-3}, "psd.max_m"),
    ({"kind": "lognormal", "median_m": 1e-3, "geometric_std": 0.9, "min_m": 1e-4, "max_m": 3e-3},
     "psd.geometric_std"),
    ({"kind": "multimodal", "diameters_m": [1e-3, 2e-3], "mass_fractions": [1]}, "psd.mass_fractions"),
    ({"kind": "multimodal", "diameters_m": [1e-3, -2e-3], "mass_fractions": [1, 1]}, "psd.diameters_m[1]"),
    ({"kind": "multimodal", "diameters_m": [1e-3], "mass_fractions": [1], "relative_std": 0.5}, "psd.relative_std"),
    ({"kind": "sieve", "edges_m": [1e-3, 1e-3, 2e-3], "mass_fractions": [1, 1]}, "psd.edges_m[1]"),
    ({"kind": "sieve", "edges_m": [1e-3, 2e-3], "mass_fractions": [0]}, "psd.mass_fractions"),
])
def test_bad_psds(minimal, psd, field):
    minimal["psd"] = psd
    assert error_for(minimal).field == field


def test_yaml_traps():
    # 1e-3 (no dot) is a float here, not the string plain YAML 1.1 would make of it
    text = yaml.safe_dump({"x": 1}).replace("x: 1", "")
    base = (
        "name: t\nmaterials:\n  g: {density_kgpm3: 2500, youngs_modulus_pa: 5e7, poisson_ratio: 0.3, "
        "restitution: 0.5, friction: 0.5}\ncontainer: {diameter_m: 24e-3, height_m: 0.12, material: g}\n"
        "psd: {kind: uniform, min_m: 1.8e-3, max_m: 2.2e-3}\nfill: {material: g, count: 100}\n" + text)
    s = vtap_scenario.load(base)
    assert s.container.diameter_m == 0.024 and s.grain_material.youngs_modulus_pa == 5e7
    # a repeated key is an error, not a silent override
    err = error_for(base + "seed: 1\nseed: 2\n")
    assert err.field == "seed" and "repeated" in str(err)
    # a syntax error names the line
    err = error_for(base + "fill: {material: g\n")
    assert err.field.startswith("<line")
    # NaN written in YAML
    err = error_for(base.replace("height_m: 0.12", "height_m: .nan"))
    assert err.field == "container.height_m" and math.isnan(err.value)


def test_not_a_mapping():
    assert error_for("- just\n- a list\n").field == "<scenario>"


def test_missing_file():
    err = error_for("/nonexistent/scenario.yaml")
    assert err.field == "<file>"


def test_an_empty_schedule_is_a_pour_only_experiment(minimal):
    minimal["tap"] = {"schedule": [], "extension_taps": 0}
    s = vtap_scenario.from_mapping(minimal)
    assert s.pour_only and s.tap.schedule == ()
    again = vtap_scenario.load_text(s.to_yaml())  # the normal form keeps it pour-only
    assert again == s and again.pour_only
    minimal["tap"] = {"schedule": [10]}
    assert not vtap_scenario.from_mapping(minimal).pour_only


def test_the_rest_before_a_reading_has_a_default_and_takes_zero(minimal):
    from vtap_scenario.sections import DEFAULT_REST_BEFORE_READING_S

    s = from_mapping(minimal)
    assert s.tap.rest_before_reading_s == DEFAULT_REST_BEFORE_READING_S > 0
    assert "rest_before_reading_s: " in s.to_yaml()  # the normal form states it
    minimal["tap"] = {"rest_before_reading_s": 0}
    assert from_mapping(minimal).tap.rest_before_reading_s == 0.0
    minimal["tap"] = {"rest_before_reading_s": -1.0}
    assert str(error_for(minimal)) == "tap.rest_before_reading_s = -1.0: allowed a number in [0, 60] s"


def test_fill_sampling_and_settle_speed_quantile_have_defaults_and_ranges(minimal):
    s = from_mapping(minimal)
    assert s.fill.sampling == "mixture" and s.fill.settle.speed_quantile == 1.0  # the draw and the test as before
    assert "sampling: mixture" in s.to_yaml() and "speed_quantile: 1.0" in s.to_yaml()
    minimal["fill"]["sampling"] = "per_class"
    minimal["fill"]["settle"] = {"speed_quantile": 0.99}
    s = from_mapping(minimal)
    assert s.fill.sampling == "per_class" and s.fill.settle.speed_quantile == 0.99
    assert vtap_scenario.load_text(s.to_yaml()) == s
    minimal["fill"]["sampling"] = "stratified"
    err = error_for(minimal)
    assert err.field == "fill.sampling" and "one of mixture, per_class" in str(err)
    minimal["fill"]["sampling"] = "per_class"
    minimal["fill"]["settle"] = {"speed_quantile": 0.0}
    err = error_for(minimal)
    assert err.field == "fill.settle.speed_quantile" and "(0, 1]" in str(err), str(err)
