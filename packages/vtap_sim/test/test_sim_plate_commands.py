"""The simulation's side of the plate command protocol, without engine or ROS: validation and install rules."""
import numpy as np
import pytest

from vtap_scenario import FieldError
from vtap_sim.plate_commands import PlateChunk, PlateQueue


def chunk(index, t, readings=(), final=False, program="p"):
    t = np.asarray(t, dtype=float)
    z = np.zeros_like(t)
    if t.size > 2:
        z[1:-1] = 1e-3
    taps = tuple(k for k, _ in readings)
    times = tuple(float(s) for _, s in readings)
    return PlateChunk(program, index, t, z, np.zeros_like(t), float(t[-1]) if t.size else 0.0, taps, times, final)


def final_only(index, program="p"):
    e = np.zeros(0)
    return PlateChunk(program, index, e, e, e, 0.0, (), (), True)


def test_first_chunk_installs_at_once_later_ones_only_at_the_horizon():
    q = PlateQueue()
    q.submit(chunk(0, [1.0, 1.1, 1.25], [(0, 1.0), (1, 1.25)]), sim_time_s=1.0)
    q.submit(chunk(1, [1.25, 1.3, 1.5], [(2, 1.5)]), sim_time_s=1.0)  # arrives early: queued, not installed
    assert q.install_due(1.0).chunk_index == 0
    assert q.install_due(1.2) is None          # before the horizon: never
    assert q.step_limit_s() == 1.25
    assert q.pop_due_readings(1.0) == [(1.0, 0)]
    assert q.pop_due_readings(1.2) == []
    assert q.pop_due_readings(1.25) == [(1.25, 1)]
    assert q.install_due(1.25).chunk_index == 1
    assert q.step_limit_s() == 1.5
    assert q.end_if_done(1.5) is None          # no final yet: the program waits at the horizon
    assert q.waiting(1.5)
    q.submit(final_only(2), sim_time_s=1.5)
    assert q.pop_due_readings(1.5) == [(1.5, 2)]
    assert q.end_if_done(1.5) == "p" and not q.active


@pytest.mark.parametrize("bad, field", [
    (lambda: chunk(1, [1.0, 1.1]), "chunk_index"),
    (lambda: chunk(0, [0.5, 0.6]), "t_s[0]"),                       # starts in the past
    (lambda: chunk(0, [1.0, 1.0]), "t_s[1]"),                       # not increasing
    (lambda: chunk(0, [1.0, float("nan")]), "t_s[1]"),
    (lambda: chunk(0, [1.0, 1.2], [(1, 1.3)]), "reading_t_s[0]"),   # outside the chunk
    (lambda: chunk(0, [1.0, 1.2], program=""), "program_id"),
    (lambda: final_only(0), "final"),                               # nothing to end
])
def test_bad_chunks_are_rejected_naming_the_field(bad, field):
    q = PlateQueue()
    with pytest.raises(FieldError) as err:
        q.submit(bad(), sim_time_s=1.0)
    assert err.value.field == field
    assert not q.active


def test_a_second_program_or_a_gap_is_rejected_while_one_runs():
    q = PlateQueue()
    q.submit(chunk(0, [1.0, 1.25], [(0, 1.0), (1, 1.25)]), sim_time_s=1.0)
    with pytest.raises(FieldError, match="program_id"):
        q.submit(chunk(1, [1.25, 1.5], program="other"), sim_time_s=1.0)
    with pytest.raises(FieldError, match=r"t_s\[0\]"):
        q.submit(chunk(1, [1.3, 1.5]), sim_time_s=1.0)
    with pytest.raises(FieldError, match=r"reading_tap_index\[0\]"):
        q.submit(chunk(1, [1.25, 1.5], [(1, 1.5)]), sim_time_s=1.0)
    assert q.describe().startswith("program p: 1 chunks")
