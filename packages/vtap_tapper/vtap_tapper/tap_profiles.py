"""The tap machine's kinematics: a TapProfile (preset or custom cam cycle) as container-motion knots in sim time.

The engine moves the container along z by cubic Hermite interpolation of (t_s, z_m, vz_mps) knots (see hermite.py),
so the cycle is written as knots the interpolation reproduces exactly where it matters:

    lift       cosine / cycloidal: LIFT_SEGMENTS knots on the exact curve (Hermite error ~1e-5 of the height);
               linear: constant speed with parabolic blends at both ends (piecewise quadratic, so exact)
    free fall  one segment from (release, peak, 0) to (impact, stop distance, -sqrt(2 g h)): z = peak - g t^2 / 2
               is quadratic, so the segment is the exact parabola, acceleration -g throughout
    impact     one segment from -sqrt(2 g h) to rest at z = 0 at constant deceleration (quadratic again, exact);
               the stop distance is why the lift peaks at h + stop distance: the free fall is exactly h and the
               container never goes below its rest level
    dwell      at rest; the next tap's lift starts at the next cycle boundary

Tap i (1-based) of a program started at t0_s occupies [t0_s + (i-1)/f, t0_s + i/f); every knot time is computed
from that formula alone, so a program commanded in chunks (a horizon ahead) gives bit-identical knots to one
commanded at once: the physics cannot depend on when the messages went out.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Iterator, Tuple

import numpy as np

from vtap_scenario.errors import FieldError
from vtap_scenario.tap_profile import (LIFT_SHAPES, MIN_DWELL_S, PRESETS, PROFILE_NAMES, STANDARD_GRAVITY_MPS2,
                                       TapProfile, check_cycle_fits, resolve_profile)

__all__ = ["LIFT_SHAPES", "MIN_DWELL_S", "PRESETS", "PROFILE_NAMES", "STANDARD_GRAVITY_MPS2", "TapProfile",
           "check_cycle_fits", "resolve_profile", "LIFT_SEGMENTS", "LINEAR_BLEND_FRACTION", "TapKnots",
           "cycle_knots", "knots_for_taps", "tap_start_time_s"]

LIFT_SEGMENTS = 16          # Hermite segments of a curved lift: max position error ~1e-5 x the lift height
LINEAR_BLEND_FRACTION = 0.1  # linear lift: accelerate / decelerate over this part of the lift at each end


def _lift(p: TapProfile) -> Tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Knots of the lift after its start (t in (0, lift_time], z up to peak_height_m, ending at rest)."""
    t_lift, height = p.lift_time_s, p.peak_height_m
    if p.lift_shape == "linear":
        b = LINEAR_BLEND_FRACTION
        v_cruise = height / (t_lift * (1.0 - b))  # the blends cover half the distance a cruise of their time would
        ramp_m = 0.5 * v_cruise * b * t_lift
        return (np.array([b * t_lift, (1.0 - b) * t_lift, t_lift]), np.array([ramp_m, height - ramp_m, height]),
                np.array([v_cruise, v_cruise, 0.0]))
    s = np.linspace(0.0, 1.0, LIFT_SEGMENTS + 1)[1:]
    if p.lift_shape == "cosine":   # harmonic: smooth speed, acceleration steps at both ends
        z = 0.5 * height * (1.0 - np.cos(np.pi * s))
        v = 0.5 * height * np.pi / t_lift * np.sin(np.pi * s)
    else:                          # cycloidal: speed and acceleration both zero at the ends
        z = height * (s - np.sin(2.0 * np.pi * s) / (2.0 * np.pi))
        v = height / t_lift * (1.0 - np.cos(2.0 * np.pi * s))
    v[-1] = 0.0  # exactly at rest at the release (sin(pi) is 1e-16, not 0)
    z[-1] = height
    return s * t_lift, z, v


def cycle_knots(profile: TapProfile) -> Tuple[np.ndarray, np.ndarray, np.ndarray]:
    """One cycle's knots relative to its start, excluding the start knot (0, 0, 0) and the end of the dwell: lift
    knots, release, impact, rest. Times are in (0, rest_time_in_cycle_s], z above the rest level."""
    p = profile
    t, z, v = _lift(p)
    t_release = p.lift_time_s
    t_impact = t_release + p.free_fall_time_s
    t_rest = t_impact + p.impact_duration_s
    t = np.concatenate([t, [t_impact, t_rest]])
    z = np.concatenate([z, [p.stop_distance_m, 0.0]])
    v = np.concatenate([v, [-p.impact_speed_mps, 0.0]])
    return t, z, v


def tap_start_time_s(profile: TapProfile, t0_s: float, tap_index: int) -> float:
    """Sim time at which tap `tap_index` (1-based) starts its lift, for a program whose tap 1 starts at t0_s."""
    return t0_s + (tap_index - 1) * profile.period_s


@dataclass(frozen=True)
class TapKnots:
    """Knots for taps first_tap_index .. first_tap_index + n - 1, and when each tap's events happen.

    `t, z, v = knots_for_taps(...)` unpacks the three knot arrays. The first knot is the rest position at the first
    tap's start, the last the rest position at the end of the last tap's dwell: consecutive chunks share that
    boundary knot exactly (same float), so the next chunk's knots can be appended from its second knot on.
    """

    t_s: np.ndarray
    z_m: np.ndarray
    vz_mps: np.ndarray
    tap_indices: np.ndarray = field(repr=False)   # the taps covered, 1-based
    start_t_s: np.ndarray = field(repr=False)     # each tap's lift starts
    impact_t_s: np.ndarray = field(repr=False)    # the container meets the anvil at sqrt(2 g h)
    rest_t_s: np.ndarray = field(repr=False)      # the anvil has stopped it (dwell begins)
    reading_t_s: np.ndarray = field(repr=False)   # end of dwell: the bed is read here, the next tap starts

    def __iter__(self) -> Iterator[np.ndarray]:
        return iter((self.t_s, self.z_m, self.vz_mps))

    @property
    def end_t_s(self) -> float:
        return float(self.reading_t_s[-1])


def _int_arg(name: str, value: object, lo: int) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < lo:
        raise FieldError(name, value, f"an integer >= {lo}")
    return int(value)


def _finite_arg(name: str, value: object, unit: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float, np.floating, np.integer)) or \
            not math.isfinite(float(value)):
        raise FieldError(name, value, f"a finite number ({unit})")
    return float(value)


def knots_for_taps(profile: TapProfile, first_tap_index: int, n_taps: int, t0_s: float,
                   z_rest_m: float = 0.0) -> TapKnots:
    """Knots (t_s, z_m, vz_mps) for n_taps taps starting with tap first_tap_index (1-based) of a program whose tap 1
    starts at sim time t0_s, the container resting at z_rest_m between taps."""
    if not isinstance(profile, TapProfile):
        raise FieldError("profile", profile, "a TapProfile (vtap_tapper.tap_profiles.resolve_profile)")
    first = _int_arg("first_tap_index", first_tap_index, 1)
    n = _int_arg("n_taps", n_taps, 1)
    t0 = _finite_arg("t0_s", t0_s, "s")
    z_rest = _finite_arg("z_rest_m", z_rest_m, "m")
    check_cycle_fits(profile)

    indices = np.arange(first, first + n)
    # Cycle boundaries from the program formula only (not by accumulating periods) so that chunks agree exactly.
    boundaries = t0 + (np.arange(first, first + n + 1) - 1) * profile.period_s
    starts = boundaries[:-1]
    rel_t, rel_z, rel_v = cycle_knots(profile)
    per = len(rel_t) + 1  # the boundary knot, then the cycle's own
    t = np.empty(n * per + 1)
    z = np.empty_like(t)
    v = np.empty_like(t)
    body_t = (starts[:, None] + rel_t[None, :])
    t[:-1] = np.concatenate([starts[:, None], body_t], axis=1).ravel()
    z[:-1] = np.tile(np.concatenate([[0.0], rel_z]), n) + z_rest
    v[:-1] = np.tile(np.concatenate([[0.0], rel_v]), n)
    t[-1], z[-1], v[-1] = boundaries[-1], z_rest, 0.0
    return TapKnots(t_s=t, z_m=z, vz_mps=v, tap_indices=indices, start_t_s=starts,
                    impact_t_s=starts + profile.impact_time_in_cycle_s,
                    rest_t_s=starts + profile.rest_time_in_cycle_s, reading_t_s=boundaries[1:])
