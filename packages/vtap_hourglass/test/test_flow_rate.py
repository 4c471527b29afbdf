"""Unit tests of the flow-rate analysis on series made by hand (no engine): the steady window, its rate and parts."""
import numpy as np
import pytest

from vtap_hourglass.flow_rate import binned_rate, discharged_mass_kg, steady_rate
from vtap_hourglass.reversal import gravity_at, turn_angle_rad


def test_constant_rate_is_found_in_its_window_and_parts_agree():
    t = np.arange(0.0, 2.0, 0.005)
    m = np.clip(0.05 * (t - 0.1), 0.0, None)  # 50 g/s after a 0.1 s delay, 0.1 kg fill
    level = 0.1 - m                            # any monotonic level
    fit = steady_rate(t, m, level, feed_mass_kg=0.1, from_fraction=0.1, to_fraction=0.6)
    assert fit is not None and fit.complete
    assert fit.rate_kgps == pytest.approx(0.05, rel=1e-9)
    assert fit.max_relative_deviation == pytest.approx(0.0, abs=1e-9)
    assert fit.discharged_fraction[0] == pytest.approx(0.1, abs=0.01)
    assert fit.discharged_fraction[1] == pytest.approx(0.6, abs=0.01)


def test_a_slowing_flow_shows_in_the_parts_and_a_short_run_is_incomplete():
    t = np.arange(0.0, 1.0, 0.005)
    m = 0.1 * (1 - np.exp(-t / 0.5))  # rate falls with time
    fit = steady_rate(t, m, m, feed_mass_kg=0.1, from_fraction=0.05, to_fraction=0.99)
    assert fit is not None and not fit.complete
    assert fit.part_rates_kgps[0] > fit.part_rates_kgps[-1]
    assert fit.max_relative_deviation > 0.2
    assert steady_rate(t[:5], m[:5], m[:5], 0.1, 0.05, 0.5) is None


def test_discharge_after_a_turn_counts_upward_crossings_as_outflow():
    t = np.linspace(0, 1, 11)
    net = np.r_[np.linspace(0, 0.05, 6), np.linspace(0.04, 0.0, 5)]  # down, then back up
    tt, m = discharged_mass_kg(t, net, 0.5, 1.0, direction=-1)
    assert m[0] == 0.0 and m[-1] == pytest.approx(0.05)
    centres, rates = binned_rate(tt, m, 0.25)
    assert np.allclose(rates, 0.1)


def test_turn_angle_runs_smoothly_from_upright_to_upside_down():
    assert turn_angle_rad(0.0, 1.0) == 0.0 and turn_angle_rad(1.0, 1.0) == pytest.approx(np.pi)
    assert turn_angle_rad(0.5, 1.0) == pytest.approx(np.pi / 2)
    assert gravity_at(np.pi, 9.81) == pytest.approx((0.0, 0.0, 9.81), abs=1e-12)
