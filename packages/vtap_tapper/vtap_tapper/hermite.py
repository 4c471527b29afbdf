"""The container-motion interpolation of the engine (vtap::ContainerTrajectory), in numpy: for tests and plots.

Knots (t_s, z_m, vz_mps); between two knots z is the cubic Hermite polynomial matching both positions and both
velocities (so position and velocity are continuous); before the first and after the last knot the container holds
that knot's position at zero velocity. Any quadratic in t (free fall, constant deceleration) is represented exactly
by one segment whose end velocities are the quadratic's.
"""
from __future__ import annotations

from typing import Tuple

import numpy as np


def check_knots(t_s: np.ndarray, z_m: np.ndarray, vz_mps: np.ndarray) -> None:
    """The engine's rules: same non-zero length, finite, strictly increasing times (ValueError otherwise)."""
    if not (t_s.ndim == z_m.ndim == vz_mps.ndim == 1 and len(t_s) == len(z_m) == len(vz_mps) > 0):
        raise ValueError(f"knots: lengths {len(t_s)}, {len(z_m)}, {len(vz_mps)}; allowed: equal and > 0")
    for name, a in (("t_s", t_s), ("z_m", z_m), ("vz_mps", vz_mps)):
        bad = np.flatnonzero(~np.isfinite(a))
        if bad.size:
            raise ValueError(f"knots {name}[{bad[0]}] = {a[bad[0]]!r}; allowed: finite")
    steps = np.diff(t_s)
    bad = np.flatnonzero(~(steps > 0))
    if bad.size:
        i = bad[0] + 1
        raise ValueError(f"knots t_s[{i}] = {t_s[i]!r}; allowed: > t_s[{i - 1}] = {t_s[i - 1]!r} (strictly increasing)")


def hermite_evaluate(t_s: np.ndarray, z_m: np.ndarray, vz_mps: np.ndarray,
                     t_query_s: np.ndarray) -> Tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(z, vz, az) at the query times, as the engine interpolates the knots."""
    t_s, z_m, vz_mps = (np.asarray(a, dtype=np.float64) for a in (t_s, z_m, vz_mps))
    check_knots(t_s, z_m, vz_mps)
    tq = np.asarray(t_query_s, dtype=np.float64)
    z = np.empty_like(tq)
    v = np.zeros_like(tq)
    a = np.zeros_like(tq)
    # As vtap::ContainerTrajectory::locate: inside is the closed interval [t_first, t_last] (the end knots' own
    # velocities apply there), outside it holds; a single knot always holds.
    before, after = tq < t_s[0], tq > t_s[-1]
    z[before], z[after] = z_m[0], z_m[-1]
    inside = ~(before | after)
    if len(t_s) == 1:
        z[inside] = z_m[0]
    elif inside.any():
        tt = tq[inside]
        k = np.clip(np.searchsorted(t_s, tt, side="right") - 1, 0, len(t_s) - 2)
        h = t_s[k + 1] - t_s[k]
        s = (tt - t_s[k]) / h
        z0, z1, m0, m1 = z_m[k], z_m[k + 1], vz_mps[k] * h, vz_mps[k + 1] * h
        s2, s3 = s * s, s * s * s
        z[inside] = (2 * s3 - 3 * s2 + 1) * z0 + (s3 - 2 * s2 + s) * m0 + (-2 * s3 + 3 * s2) * z1 + (s3 - s2) * m1
        v[inside] = ((6 * s2 - 6 * s) * z0 + (3 * s2 - 4 * s + 1) * m0 + (-6 * s2 + 6 * s) * z1
                     + (3 * s2 - 2 * s) * m1) / h
        a[inside] = ((12 * s - 6) * z0 + (6 * s - 4) * m0 + (-12 * s + 6) * z1 + (6 * s - 2) * m1) / (h * h)
    return z, v, a
