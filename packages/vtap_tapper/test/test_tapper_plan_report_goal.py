"""The tapper's pure parts: chunks equal the whole program's knots, the report numbers, goal validation."""
import math

import numpy as np
import pytest

from vtap_scenario import FieldError, resolve_profile
from vtap_tapper.goal import validate_goal
from vtap_tapper.plate_plan import plan_chunk, split_step, taps_per_chunk
from vtap_tapper.tap_profiles import knots_for_taps
from vtap_tapper.tap_report import flowability_class, report_numbers


def test_chunks_join_exactly_and_equal_the_program_sent_at_once():
    p = resolve_profile("paper_3mm_4hz")
    t0 = 0.123456789
    chunks = [plan_chunk(p, t0, first, n) for first, n in split_step(1, 7, 3)]
    assert [(c.first_tap, c.n_taps) for c in chunks] == [(1, 3), (4, 3), (7, 1)]
    for a, b in zip(chunks, chunks[1:], strict=False):
        assert a.t_s[-1] == b.t_s[0] and a.z_m[-1] == b.z_m[0] == 0.0
    whole = knots_for_taps(p, 1, 7, t0)
    t = np.concatenate([chunks[0].t_s] + [c.t_s[1:] for c in chunks[1:]])
    z = np.concatenate([chunks[0].z_m] + [c.z_m[1:] for c in chunks[1:]])
    assert np.array_equal(t, whole.t_s) and np.array_equal(z, whole.z_m)
    readings = sum((c.reading_tap_index for c in chunks), ())
    assert readings == tuple(range(0, 8))  # tap 0 (the untapped bed) and every tap
    assert chunks[0].reading_t_s[0] == t0 and chunks[-1].reading_t_s[-1] == chunks[-1].horizon_s


def test_taps_per_chunk_follows_the_horizon():
    p = resolve_profile("paper_3mm_4hz")
    assert taps_per_chunk(p, 0.5) == 2 and taps_per_chunk(p, 0.05) == 1 and taps_per_chunk(p, 10.0) == 40


def test_report_numbers_and_the_usp_1174_scale():
    r = report_numbers(mass_kg=0.1, initial_volume_m3=100e-6, final_volume_m3=80e-6)
    assert r.hausner_ratio == pytest.approx(1.25) and r.compressibility_index_percent == pytest.approx(20.0)
    assert r.bulk_density_kgpm3 == pytest.approx(1000.0) and r.tapped_density_kgpm3 == pytest.approx(1250.0)
    assert r.flowability_class == "fair"
    assert [flowability_class(c) for c in (5, 12, 18, 23, 28, 35, 40)] == [
        "excellent", "good", "fair", "passable", "poor", "very poor", "very, very poor"]
    assert flowability_class(math.nan) == "unknown"


GOOD = dict(profile="paper_3mm_4hz", tap_count=0, tap_schedule=[2, 4], amplitude_m=0.0, frequency_hz=0.0,
            extension_taps=2, extension_tolerance_percent=5.0, max_taps=8)


@pytest.mark.parametrize("change, field", [
    ({"amplitude_m": math.nan}, "amplitude_m"), ({"amplitude_m": -1e-3}, "amplitude_m"),
    ({"frequency_hz": 50.0}, "frequency_hz"), ({"profile": "usp617"}, "profile"),
    ({"tap_schedule": [4, 2]}, "tap_schedule[1]"), ({"tap_schedule": []}, "tap_count"),
    ({"max_taps": 3}, "max_taps"), ({"extension_tolerance_percent": -1.0}, "extension_tolerance_percent"),
    ({"profile": "custom"}, "amplitude_m"),
    ({"lift_shape": "square"}, "lift_shape"), ({"lift_fraction": 0.99}, "lift_fraction"),
    ({"lift_fraction": math.inf}, "lift_fraction"), ({"impact_duration_s": 0.1}, "impact_duration_s"),
    ({"impact_duration_s": -1e-3}, "impact_duration_s"),
])
def test_bad_goals_name_the_field(change, field):
    with pytest.raises(FieldError) as err:
        validate_goal(**{**GOOD, **change})
    assert err.value.field == field, str(err.value)
    assert str(err.value).startswith(field)


def test_zero_keeps_the_preset_and_defaults():
    g = validate_goal(**GOOD)
    assert g.profile.amplitude_m == 3e-3 and g.profile.frequency_hz == 4.0
    assert g.program.schedule == (2, 4) and g.program.max_taps == 8
    g = validate_goal(**{**GOOD, "tap_schedule": [], "tap_count": 5, "max_taps": 0, "profile": ""})
    assert g.program.schedule == (5,) and g.profile.name == "paper_3mm_4hz"
    assert (g.profile.lift_shape, g.profile.lift_fraction, g.profile.impact_duration_s) == ("cosine", 0.75, 1e-3)


def test_the_goal_sets_the_cam_cycle():
    g = validate_goal(**GOOD, lift_shape="cycloidal", lift_fraction=0.5, impact_duration_s=2e-3)
    assert (g.profile.lift_shape, g.profile.lift_fraction, g.profile.impact_duration_s) == ("cycloidal", 0.5, 2e-3)
    assert g.profile.amplitude_m == 3e-3  # the rest stays the preset's
