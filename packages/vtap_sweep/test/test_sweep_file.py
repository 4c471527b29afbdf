"""The sweep file and its points: expansion, ids, and errors that name the field."""
import math

import pytest

from vtap_scenario import FieldError
from vtap_sweep import points, sweep_file


def _sweep(**overrides):
    data = {"name": "s", "base": "/tmp/base.yaml", "parameters": [{"path": "tap.profile", "values": ["a", "b"]}]}
    data.update(overrides)
    return sweep_file.from_mapping(data)


def test_simplex_points_sum_to_one_and_respect_the_minimum():
    pts = sweep_file.simplex_points(3, 0.1, 0.1)
    assert all(math.isclose(sum(p), 1.0) and min(p) >= 0.1 - 1e-12 for p in pts)
    assert (0.7, 0.2, 0.1) in pts and len(pts) == 36  # compositions of 10 into 3 parts >= 1: C(9, 2)
    assert len(sweep_file.simplex_points(3, 0.1)) == 66  # parts >= 0: C(12, 2)


def test_product_times_seeds_and_stable_ids():
    s = _sweep(parameters=[{"path": "tap.profile", "values": ["a", "b"]},
                           {"path": "container.diameter_m", "grid": {"start": 0.01, "stop": 0.03, "num": 3}}],
               seeds={"count": 2, "first": 5})
    pts = points.expand(s)
    assert len(pts) == 2 * 3 * 2
    assert pts[0].changes == {"tap.profile": "a", "container.diameter_m": 0.01} and pts[0].seed == 5
    assert [p.point_id for p in pts] == [p.point_id for p in points.expand(s)]
    assert len({p.point_id for p in pts}) == len(pts)


def test_zip_needs_equal_lengths():
    with pytest.raises(FieldError, match="zip"):
        _sweep(combine="zip", parameters=[{"path": "a.b", "values": [1, 2]}, {"path": "c.d", "values": [1]}])
    s = _sweep(combine="zip", parameters=[{"path": "a.b", "values": [1, 2]}, {"path": "c.d", "values": [3, 4]}])
    assert [p.changes for p in points.expand(s)] == [{"a.b": 1, "c.d": 3}, {"a.b": 2, "c.d": 4}]


def test_random_values_are_drawn_once_from_the_sweep_seed():
    p = {"path": "fill.count", "random": {"low": 300, "high": 900, "n": 4, "integer": True}}
    a = _sweep(parameters=[p], sweep_seed=3).parameters[0].values
    assert a == _sweep(parameters=[p], sweep_seed=3).parameters[0].values
    assert a != _sweep(parameters=[p], sweep_seed=4).parameters[0].values
    assert all(300 <= v <= 900 and isinstance(v, int) for v in a)


@pytest.mark.parametrize("bad, field", [
    ({"parameters": [{"path": "x.y", "grid": {"start": 0, "stop": 1, "num": 0}}]}, r"parameters\[0\]\.grid\.num"),
    ({"parameters": [{"path": "x.y", "random": {"low": 1, "high": 1, "n": 2}}]}, r"parameters\[0\]\.random\.high"),
    ({"parameters": [{"path": "x.y", "simplex": {"components": 3, "step": 0.3}}]}, r"parameters\[0\]\.simplex\.step"),
    ({"parameters": [{"path": "x.y", "values": [1], "grid": {}}]}, r"parameters\[0\] = .*exactly one"),
    ({"parameters": [{"path": "x..y", "values": [1]}]}, r"parameters\[0\]\.path"),
    ({"seeds": [1, 1]}, "seeds = .*distinct"),
    ({"combine": "cross"}, "combine"),
    ({"colour": "red"}, "colour = .*unknown field"),
])
def test_bad_fields_are_named(bad, field):
    with pytest.raises(FieldError, match=field):
        _sweep(**bad)
