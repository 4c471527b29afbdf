"""The tap program state machine on synthetic volume sequences."""
import pytest

from vtap_scenario import FieldError, load
from vtap_tapper.tap_program import (DONE_CANCELLED, DONE_CONVERGED, DONE_MAX_TAPS, DONE_SCHEDULE, Done, RunTaps,
                                     TapProgram, relative_change_percent)


def drive(program, volume_after):
    """Run a program to the end, reading volume_after(taps); returns the steps taken and the final Done."""
    steps = []
    step = program.next_step()
    while isinstance(step, RunTaps):
        steps.append(step)
        step = program.record_reading(step.reading_at, volume_after(step.reading_at))
    return steps, step


def test_usp_schedule_converges_without_extension():
    program = TapProgram(schedule=(10, 500, 1250), extension_taps=1250, extension_tolerance_percent=2.0)
    volumes = {10: 100.0, 500: 90.0, 1250: 89.0}  # 500 -> 1250 changes 1.1 %
    steps, done = drive(program, volumes.__getitem__)
    assert [(s.taps, s.reading_at, s.phase) for s in steps] == [(10, 10, "schedule"), (490, 500, "schedule"),
                                                                 (750, 1250, "schedule")]
    assert done == Done(DONE_CONVERGED, 1250, True)
    assert program.done and program.taps_done == 1250


def test_extension_rule_repeats_until_within_tolerance():
    program = TapProgram(schedule=(10, 500, 1250), extension_taps=1250, extension_tolerance_percent=2.0)
    volumes = {10: 100.0, 500: 95.0, 1250: 90.0, 2500: 87.0, 3750: 86.0}  # 5.3 %, 3.3 %, then 1.15 %
    steps, done = drive(program, volumes.__getitem__)
    assert [s.reading_at for s in steps] == [10, 500, 1250, 2500, 3750]
    assert [s.phase for s in steps[3:]] == ["extension", "extension"]
    assert done.reason == DONE_CONVERGED and done.total_taps == 3750


def test_exactly_at_the_tolerance_is_converged():
    program = TapProgram(schedule=(5, 10), extension_taps=5, extension_tolerance_percent=2.0)
    _, done = drive(program, {5: 100.0, 10: 98.0}.__getitem__)
    assert done.reason == DONE_CONVERGED


def test_max_taps_caps_the_extension():
    program = TapProgram(schedule=(10, 500, 1250), extension_taps=1250, extension_tolerance_percent=2.0,
                         max_taps=3000)
    steps, done = drive(program, lambda taps: 100.0 - taps / 100.0)
    # 99.9, 95, 87.5 (7.9 %), 75 at 2500 (14 %), 70 at 3000 (the extension capped to 500 taps), still 6.7 %
    assert [s.reading_at for s in steps] == [10, 500, 1250, 2500, 3000]
    assert steps[-1].taps == 500
    assert done == Done(DONE_MAX_TAPS, 3000, False)


def test_no_extension_rule():
    program = TapProgram(schedule=(10, 20), extension_taps=0)
    steps, done = drive(program, lambda n: 50.0 - n)
    assert len(steps) == 2 and done == Done(DONE_SCHEDULE, 20, None)


def test_single_reading_schedule_always_extends_once():
    program = TapProgram(schedule=(20,), extension_taps=10, extension_tolerance_percent=1.0, max_taps=100)
    steps, done = drive(program, {20: 80.0, 30: 79.9}.__getitem__)
    assert [s.reading_at for s in steps] == [20, 30] and done.reason == DONE_CONVERGED


def test_cancel():
    program = TapProgram(schedule=(10, 20))
    program.record_reading(10, 1.0)
    assert program.cancel() == Done(DONE_CANCELLED, 10, None)
    assert program.next_step().reason == DONE_CANCELLED
    with pytest.raises(FieldError):
        program.record_reading(20, 1.0)


def test_readings_must_be_the_ones_asked_for():
    program = TapProgram(schedule=(10, 20))
    with pytest.raises(FieldError) as info:
        program.record_reading(11, 1.0)
    assert info.value.field == "tap_index" and "10" in info.value.allowed
    for bad in (0.0, -1.0, float("nan")):
        with pytest.raises(FieldError) as info:
            program.record_reading(10, bad)
        assert info.value.field == "volume_m3"


@pytest.mark.parametrize("kwargs, field", [
    (dict(schedule=()), "schedule"),
    (dict(schedule=(10, 10)), "schedule[1]"),
    (dict(schedule=(0, 10)), "schedule[0]"),
    (dict(extension_taps=-1), "extension_taps"),
    (dict(extension_tolerance_percent=0.0), "extension_tolerance_percent"),
    (dict(extension_tolerance_percent=float("nan")), "extension_tolerance_percent"),
    (dict(schedule=(10, 500, 1250), max_taps=600), "max_taps"),
])
def test_bad_programs(kwargs, field):
    with pytest.raises(FieldError) as info:
        TapProgram(**kwargs)
    assert info.value.field == field


def test_accepts_ros_style_sequences():
    import array
    program = TapProgram(schedule=array.array("I", [2, 4]), extension_taps=0)
    assert program.schedule == (2, 4)


def test_from_the_smoke_scenario():
    from pathlib import Path
    s = load(Path(__file__).resolve().parents[3] / "scenarios" / "smoke.yaml")
    program = TapProgram.from_tap_section(s.tap)
    steps, done = drive(program, lambda n: 10.0 / (1 + 0.1 * n))  # keeps changing by > 5 %
    assert [st.reading_at for st in steps] == [2, 4, 6, 8] and done.reason == DONE_MAX_TAPS


def test_relative_change():
    assert relative_change_percent(100.0, 98.0) == pytest.approx(2.0)
    assert relative_change_percent(98.0, 100.0) == pytest.approx(2.0 / 0.98)
