"""The rest before a scheduled reading (tap.rest_before_reading_s) in the plate plan: pure functions, no ROS.

A step's last chunk ends with the container held at rest for rest_s after its last tap, and the step's reading
is taken at the end of that rest; the feedback readings after the other taps are not moved; every later tap starts
k rests later (k = the readings the program has taken); a zero rest gives the plan without rests bit for bit.
"""
import numpy as np
import pytest

from vtap_scenario import FieldError, resolve_profile
from vtap_tapper.goal import validate_goal
from vtap_tapper.hermite import check_knots, hermite_evaluate
from vtap_tapper.plate_plan import plan_chunk, plan_step, split_step
from vtap_tapper.tap_profiles import knots_for_taps
from vtap_tapper.tap_program import RunTaps, TapProgram

P = resolve_profile("paper_3mm_4hz")   # period 0.25 s
T0 = 0.123456789
REST = 0.3


def whole_program(profile, t0, schedule, rest_s, per_chunk, extension_taps=0, max_taps=None):
    """Plan every step of a program as the tapper does (readings decided by a fixed, shrinking volume)."""
    program = TapProgram(schedule=schedule, extension_taps=extension_taps, max_taps=max_taps or schedule[-1])
    steps = []
    step = program.next_step()
    volume = 1.0
    while isinstance(step, RunTaps):
        steps.append(list(plan_step(profile, t0, step.reading_at - step.taps + 1, step.taps, per_chunk, rest_s,
                                    rests_before=len(program.readings))))
        volume *= 0.5  # always still changing: the extension runs to the cap
        step = program.record_reading(step.reading_at, volume)
    return steps


def test_zero_rest_is_the_plan_without_rests_exactly():
    for per_chunk in (1, 2, 3, 40):
        old = [plan_chunk(P, T0, first, n) for first, n in split_step(1, 10, per_chunk)]
        old += [plan_chunk(P, T0, first, n) for first, n in split_step(11, 490, per_chunk)]
        new = [c for step in whole_program(P, T0, (10, 500), 0.0, per_chunk) for c in step]
        assert len(old) == len(new)
        for a, b in zip(old, new, strict=True):
            assert np.array_equal(a.t_s, b.t_s) and np.array_equal(a.z_m, b.z_m)
            assert np.array_equal(a.vz_mps, b.vz_mps)
            assert a.reading_tap_index == b.reading_tap_index and a.reading_t_s == b.reading_t_s


def test_the_rest_comes_only_before_the_scheduled_readings_and_shifts_all_later_taps():
    steps = whole_program(P, T0, (2, 5), REST, per_chunk=2)
    chunks = [c for step in steps for c in step]
    assert [(c.first_tap, c.n_taps) for c in chunks] == [(1, 2), (3, 2), (5, 1)]
    readings = dict(zip(sum((c.reading_tap_index for c in chunks), ()), sum((c.reading_t_s for c in chunks), ()),
                        strict=True))
    f = P.frequency_hz
    # the untapped bed at t0; tap 1 at the end of its dwell; tap 2 (scheduled) one rest later
    assert readings[0] == T0 and readings[1] == pytest.approx(T0 + 1 / f, abs=1e-12)
    assert readings[2] == pytest.approx(T0 + 2 / f + REST, abs=1e-12)
    # taps 3-5 start one rest later; tap 5 (scheduled) gets the second rest
    assert readings[3] == pytest.approx(T0 + 3 / f + REST, abs=1e-12)
    assert readings[4] == pytest.approx(T0 + 4 / f + REST, abs=1e-12)
    assert readings[5] == pytest.approx(T0 + 5 / f + 2 * REST, abs=1e-12)
    # chunks join exactly (the same float), and the rest is the container held still at its rest level
    for a, b in zip(chunks, chunks[1:], strict=False):
        assert a.t_s[-1] == b.t_s[0]
    for c, has_rest in zip(chunks, (True, False, True), strict=True):
        check_knots(c.t_s, c.z_m, c.vz_mps)
        assert c.horizon_s == c.reading_t_s[-1]
        gap = c.t_s[-1] - c.t_s[-2]
        if has_rest:
            assert gap == pytest.approx(REST, abs=1e-12)
            assert c.z_m[-1] == c.z_m[-2] == 0.0 and c.vz_mps[-1] == c.vz_mps[-2] == 0.0
            tq = np.linspace(c.t_s[-2], c.t_s[-1], 50)
            z, v, a = hermite_evaluate(c.t_s, c.z_m, c.vz_mps, tq)
            assert not z.any() and not v.any() and not a.any()
        else:
            assert gap < P.period_s  # the last knot is the end of a dwell, not a rest
    # the taps' own knots are those of the plan without rests, shifted by the rests taken before them
    shifted = knots_for_taps(P, 3, 3, T0 + REST)
    t = np.concatenate([chunks[1].t_s, chunks[2].t_s[1:-1]])
    assert np.array_equal(t, shifted.t_s)


def test_extension_readings_rest_too_and_the_tap_indices_stay():
    steps = whole_program(P, T0, (2,), REST, per_chunk=1, extension_taps=3, max_taps=8)
    # schedule 2, then extensions of 3 taps to the cap of 8: readings of the program at 2, 5, 8
    ends = [step[-1] for step in steps]
    assert [c.reading_tap_index[-1] for c in ends] == [2, 5, 8]
    f = P.frequency_hz
    for k, c in enumerate(ends, start=1):
        assert c.reading_t_s[-1] == pytest.approx(T0 + c.last_tap / f + k * REST, abs=1e-12)
    taps = sum((c.reading_tap_index for step in steps for c in step), ())
    assert taps == tuple(range(0, 9))


def test_a_long_step_rests_once_at_its_end():
    chunks = list(plan_step(P, T0, 11, 490, per_chunk=2, rest_s=REST, rests_before=1))
    gaps = [c.t_s[-1] - c.t_s[-2] for c in chunks]
    assert gaps[-1] == pytest.approx(REST, abs=1e-12)
    assert max(gaps[:-1]) < P.period_s
    assert chunks[0].t_s[0] == pytest.approx(T0 + 10 / P.frequency_hz + REST, abs=1e-12)


@pytest.mark.parametrize("rest", [-0.1, float("nan"), float("inf"), 61.0, "1", True])
def test_bad_rests_name_the_field(rest):
    with pytest.raises(FieldError) as err:
        plan_chunk(P, T0, 1, 2, rest_s=rest, rest_after=True)
    assert err.value.field == "rest_before_reading_s" and "[0, 60] s" in str(err.value)
    with pytest.raises(FieldError) as err:
        validate_goal(profile="paper_3mm_4hz", tap_count=0, tap_schedule=[2, 4], amplitude_m=0.0, frequency_hz=0.0,
                      extension_taps=0, extension_tolerance_percent=0.0, max_taps=0, rest_before_reading_s=rest)
    assert err.value.field == "rest_before_reading_s"


def test_the_goal_carries_the_rest():
    g = validate_goal(profile="paper_3mm_4hz", tap_count=0, tap_schedule=[2, 4], amplitude_m=0.0, frequency_hz=0.0,
                      extension_taps=0, extension_tolerance_percent=0.0, max_taps=0, rest_before_reading_s=0.0)
    assert g.rest_before_reading_s == 0.0
    g = validate_goal(profile="paper_3mm_4hz", tap_count=0, tap_schedule=[2, 4], amplitude_m=0.0, frequency_hz=0.0,
                      extension_taps=0, extension_tolerance_percent=0.0, max_taps=0, rest_before_reading_s=1.5)
    assert g.rest_before_reading_s == 1.5


def test_the_action_default_is_the_scenario_default():
    from vtap_interfaces.action import RunTaps

    from vtap_scenario.sections import DEFAULT_REST_BEFORE_READING_S

    # a client that leaves the field alone gets what a scenario that leaves it alone gets
    assert RunTaps.Goal().rest_before_reading_s == DEFAULT_REST_BEFORE_READING_S
