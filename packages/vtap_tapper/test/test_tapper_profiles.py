"""The tap cycle as knots: documented presets, exact free fall, impact at sqrt(2 g h), never below the rest level,
period 1/f, chunking-independent knot times, and clear errors for bad profiles."""
import math

import numpy as np
import pytest

from vtap_scenario import FieldError
from vtap_tapper.hermite import hermite_evaluate
from vtap_tapper.tap_profiles import (LIFT_SHAPES, MIN_DWELL_S, PRESETS, cycle_knots, knots_for_taps,
                                      resolve_profile, tap_start_time_s)

G = 9.81
ALL = [(name, shape) for name in PRESETS for shape in LIFT_SHAPES]


def profile(name, shape):
    return resolve_profile(name, lift_shape=shape)


def test_presets_have_the_documented_numbers():
    p = PRESETS["paper_3mm_4hz"]
    assert (p.amplitude_m, p.frequency_hz, p.taps_per_min) == (3e-3, 4.0, 240.0)
    p = PRESETS["usp616_method2_low_drop"]
    assert p.amplitude_m == 3.0e-3 and abs(p.taps_per_min - 250.0) < 1e-9
    p = PRESETS["usp616_method1_high_drop"]
    assert p.amplitude_m == 14e-3 and abs(p.taps_per_min - 300.0) < 1e-9
    for p in PRESETS.values():
        assert p.lift_shape in LIFT_SHAPES and 0.5 <= p.lift_fraction <= 0.8 and p.impact_duration_s == 1e-3
        assert p.dwell_s >= MIN_DWELL_S


@pytest.mark.parametrize("name, shape", ALL)
def test_knots_strictly_increasing_and_container_never_below_rest(name, shape):
    p = profile(name, shape)
    for z_rest in (0.0, 0.05):
        t, z, v = knots_for_taps(p, 1, 3, t0_s=0.25, z_rest_m=z_rest)
        assert np.all(np.diff(t) > 0)
        tq = np.linspace(t[0] - 0.01, t[-1] + 0.01, 200001)
        zq, vq, _ = hermite_evaluate(t, z, v, tq)
        assert zq.min() >= z_rest - 1e-15  # sampled every ~4 us, finer than the engine's dt
        assert zq.max() <= z_rest + p.peak_height_m * (1 + 1e-9)
        assert t[0] == 0.25 and z[0] == z_rest and z[-1] == z_rest and v[0] == 0 and v[-1] == 0


@pytest.mark.parametrize("name, shape", ALL)
def test_free_fall_is_exactly_g_and_impact_speed_is_sqrt_2gh(name, shape):
    p = profile(name, shape)
    k = knots_for_taps(p, 1, 2, t0_s=0.0)
    t, z, v = k
    release = k.start_t_s[0] + p.lift_time_s
    impact = k.impact_t_s[0]
    tau = np.linspace(release, impact, 2001)[1:-1]
    zq, vq, aq = hermite_evaluate(t, z, v, tau)
    np.testing.assert_allclose(aq, -G, rtol=1e-6)
    np.testing.assert_allclose(zq, p.peak_height_m - 0.5 * G * (tau - release) ** 2, atol=1e-12)
    _, v_hit, _ = hermite_evaluate(t, z, v, [impact - 1e-9])
    assert abs(-v_hit[0] / math.sqrt(2 * G * p.amplitude_m) - 1) < 0.005
    # the free fall covers the drop height exactly: from peak to the point of impact
    z_release, _, _ = hermite_evaluate(t, z, v, [release])
    z_impact, _, _ = hermite_evaluate(t, z, v, [impact])
    assert abs((z_release[0] - z_impact[0]) - p.amplitude_m) < 1e-12


@pytest.mark.parametrize("name, shape", ALL)
def test_impact_stops_the_container_at_rest_in_the_documented_time(name, shape):
    p = profile(name, shape)
    k = knots_for_taps(p, 1, 1, t0_s=0.0)
    t, z, v = k
    tau = np.linspace(k.impact_t_s[0], k.rest_t_s[0], 501)[1:-1]
    zq, vq, aq = hermite_evaluate(t, z, v, tau)
    np.testing.assert_allclose(aq, p.impact_speed_mps / p.impact_duration_s, rtol=1e-6)
    assert np.all(zq >= 0) and np.all(vq <= 0)
    zr, vr, _ = hermite_evaluate(t, z, v, np.linspace(k.rest_t_s[0], k.reading_t_s[0], 101))
    assert np.all(zr == 0.0) and np.all(vr == 0.0)  # dwell: at rest on the anvil


@pytest.mark.parametrize("name", PRESETS)
def test_cycle_period_is_one_over_f(name):
    p = PRESETS[name]
    k = knots_for_taps(p, 1, 5, t0_s=1.0)
    np.testing.assert_allclose(np.diff(k.reading_t_s), 1 / p.frequency_hz, rtol=1e-12)
    np.testing.assert_allclose(np.diff(k.impact_t_s), 1 / p.frequency_hz, rtol=1e-12)
    assert abs(k.end_t_s - (1.0 + 5 / p.frequency_hz)) < 1e-12
    assert list(k.tap_indices) == [1, 2, 3, 4, 5]


@pytest.mark.parametrize("name, shape", ALL)
def test_lift_is_smooth_and_monotone(name, shape):
    p = profile(name, shape)
    t, z, v = knots_for_taps(p, 1, 1, t0_s=0.0)
    tq = np.linspace(0.0, p.lift_time_s, 20001)
    zq, vq, _ = hermite_evaluate(t, z, v, tq)
    assert np.all(np.diff(zq) >= -1e-15) and np.all(vq >= -1e-12)
    if shape != "linear":
        exact = (0.5 * (1 - np.cos(np.pi * tq / p.lift_time_s)) if shape == "cosine" else
                 tq / p.lift_time_s - np.sin(2 * np.pi * tq / p.lift_time_s) / (2 * np.pi)) * p.peak_height_m
        assert np.max(np.abs(zq - exact)) < 1e-4 * p.peak_height_m


def test_chunks_give_identical_knots():
    p = PRESETS["usp616_method2_low_drop"]  # period 0.24 s is not a binary fraction: rounding would show
    whole = knots_for_taps(p, 1, 30, t0_s=12.345)
    a = knots_for_taps(p, 1, 7, t0_s=12.345)
    b = knots_for_taps(p, 8, 23, t0_s=12.345)
    assert a.t_s[-1] == b.t_s[0] and a.z_m[-1] == b.z_m[0]
    joined = [np.concatenate([x, y[1:]]) for x, y in zip(a, b, strict=True)]
    for x, y in zip(joined, whole, strict=True):
        assert np.array_equal(x, y)
    assert b.start_t_s[0] == tap_start_time_s(p, 12.345, 8)


def test_cycle_knots_shape():
    p = PRESETS["paper_3mm_4hz"]
    t, z, v = cycle_knots(p)
    assert t[-1] == p.rest_time_in_cycle_s and z[-1] == 0 and v[-1] == 0
    assert abs(p.peak_height_m - 3e-3 - 0.5 * math.sqrt(2 * G * 3e-3) * 1e-3) < 1e-15


@pytest.mark.parametrize("kwargs, field", [
    (dict(profile="paper_3mm"), "profile"),
    (dict(profile="custom"), "amplitude_m"),
    (dict(profile="custom", amplitude_m=3e-3), "frequency_hz"),
    (dict(amplitude_m=float("nan")), "amplitude_m"),
    (dict(amplitude_m=-1e-3), "amplitude_m"),
    (dict(amplitude_m=0.0), "amplitude_m"),
    (dict(frequency_hz=25.0), "frequency_hz"),
    (dict(frequency_hz=float("inf")), "frequency_hz"),
    (dict(lift_shape="square"), "lift_shape"),
    (dict(lift_fraction=0.99), "lift_fraction"),
    (dict(impact_duration_s=0.0), "impact_duration_s"),
    (dict(profile="custom", amplitude_m=0.014, frequency_hz=10.0), "frequency_hz"),  # drop does not fit
])
def test_bad_profiles_name_the_field(kwargs, field):
    with pytest.raises(FieldError) as info:
        resolve_profile(**kwargs)
    assert info.value.field == field and " = " in str(info.value) and "allowed" in str(info.value)


def test_field_prefix_for_goal_or_scenario_fields():
    with pytest.raises(FieldError) as info:
        resolve_profile("paper_3mm_4hz", amplitude_m=-1.0, field_prefix="tap.")
    assert info.value.field == "tap.amplitude_m"


@pytest.mark.parametrize("args, field", [
    ((0, 1, 0.0), "first_tap_index"),
    ((1, 0, 0.0), "n_taps"),
    ((1, 1.5, 0.0), "n_taps"),
    ((1, 1, float("nan")), "t0_s"),
])
def test_bad_knot_requests(args, field):
    with pytest.raises(FieldError) as info:
        knots_for_taps(PRESETS["paper_3mm_4hz"], *args)
    assert info.value.field == field
