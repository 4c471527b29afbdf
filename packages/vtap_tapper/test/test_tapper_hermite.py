"""hermite_evaluate interpolates knots as the engine does: exact for quadratics, holding outside the knots."""
import numpy as np
import pytest

from vtap_tapper.hermite import hermite_evaluate


def test_a_quadratic_is_reproduced_exactly():
    g, h = 9.81, 3e-3
    t_end = np.sqrt(2 * h / g)
    t = np.linspace(0, t_end, 1001)
    z, v, a = hermite_evaluate([0.0, t_end], [h, 0.0], [0.0, -g * t_end], t)
    np.testing.assert_allclose(z, h - 0.5 * g * t**2, atol=1e-15)
    np.testing.assert_allclose(v, -g * t, atol=1e-12)
    np.testing.assert_allclose(a[:-1], -g, rtol=1e-9)


def test_holds_before_and_after_at_zero_velocity():
    z, v, a = hermite_evaluate([1.0, 2.0], [0.5, 0.7], [3.0, -2.0], [0.0, 1.001, 2.0 + 1e-12, 5.0])
    assert z[0] == 0.5 and z[2] == 0.7 and z[3] == 0.7
    assert v[0] == 0.0 and v[3] == 0.0 and a[3] == 0.0
    assert abs(v[1] - 3.0) < 0.05  # inside: the knot velocity is approached
    z, v, _ = hermite_evaluate([1.0, 2.0], [0.5, 0.7], [3.0, -2.0], [1.0, 2.0])
    assert list(v) == [3.0, -2.0]  # the closed interval, as the engine: the end knots' own velocities


def test_position_and_velocity_match_at_knots():
    t, zk, vk = [0.0, 0.1, 0.3], [0.0, 1.0, 0.5], [0.0, 2.0, -1.0]
    z, v, _ = hermite_evaluate(t, zk, vk, [0.1 - 1e-12, 0.1 + 1e-12])
    assert np.allclose(z, 1.0, atol=1e-9) and np.allclose(v, 2.0, atol=1e-7)


@pytest.mark.parametrize("t", [[0.0, 0.0], [0.0, -1.0], [0.0, float("nan")]])
def test_rejects_what_the_engine_rejects(t):
    with pytest.raises(ValueError):
        hermite_evaluate(t, [0.0, 0.0], [0.0, 0.0], [0.0])
