"""The same contact damping in the three codes.

vtap's Hertz-Mindlin law (engine/CONTACT_LAWS.md) damps with  gamma_n = 2 sqrt(5/6) beta sqrt(S_n m*),  S_n = 2 E* a,
a = sqrt(R* delta), and the tangential dashpot with S_t = 8 G* a in place of S_n. beta(e) is the exact value for the
clipped (tension-free) force, which is larger than the textbook beta = -ln e / sqrt(ln^2 e + pi^2).

- LIGGGHTS-PUBLIC `hertz` has the same form but computes beta from e with the textbook formula: giving it the
  restitution whose textbook beta equals vtap's beta makes the damping identical.
- LAMMPS `hertz/material ... damping tsuji` uses eta_n = alpha(e) sqrt(m* k_n) with k_n = 4/3 E* a and Tsuji's
  polynomial alpha(e); equal damping needs alpha = sqrt(5) beta (2 sqrt(5/6) sqrt(2) = sqrt(5) sqrt(4/3)). The
  tangential damping is x_gamma_t eta_n; equal tangential damping needs x_gamma_t = sqrt(S_t / S_n) = sqrt(4 G*/E*).
"""
from __future__ import annotations

import math


def vtap_beta(restitution: float) -> float:
    import vtap_engine

    return float(vtap_engine.hertz_damping_beta(restitution))


def liggghts_restitution(beta: float) -> float:
    """e with -ln e / sqrt(ln^2 e + pi^2) = beta."""
    return math.exp(-math.pi * beta / math.sqrt(1.0 - beta * beta))


def tsuji_alpha(e: float) -> float:
    return (1.2728 - 4.2783 * e + 11.087 * e**2 - 22.348 * e**3 + 27.467 * e**4 - 18.022 * e**5
            + 4.8218 * e**6)


def lammps_tsuji_restitution(beta: float) -> float:
    """e with tsuji_alpha(e) = sqrt(5) beta (alpha falls monotonically on (0, 1]; bisection)."""
    target = math.sqrt(5.0) * beta
    lo, hi = 1e-6, 1.0
    if not tsuji_alpha(hi) <= target <= tsuji_alpha(lo):
        raise ValueError(f"beta = {beta}: no restitution in (0, 1] gives Tsuji's alpha = {target}")
    for _ in range(100):
        mid = 0.5 * (lo + hi)
        if tsuji_alpha(mid) > target:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


def tangential_damping_scale(poisson_ratio: float) -> float:
    """sqrt(S_t / S_n) = sqrt(4 G*/E*) for equal materials: E* = E / (2 (1 - nu^2)), G* = G / (2 (2 - nu))."""
    nu = poisson_ratio
    e_star = 1.0 / (2.0 * (1.0 - nu * nu))
    g_star = 1.0 / (2.0 * (1.0 + nu)) / (2.0 * (2.0 - nu))
    return math.sqrt(4.0 * g_star / e_star)
