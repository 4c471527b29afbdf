"""A RunTaps goal, validated: the machine profile and the tap program it asks for (no ROS types needed).

Zero means "not given" in the goal's numeric fields (ROS messages have no null): amplitude_m / frequency_hz = 0
keep the preset's, extension_tolerance_percent = 0 the default 2 %, max_taps = 0 no cap beyond DEFAULT_MAX_TAPS.
The exception is rest_before_reading_s, where 0 is a real choice (no rest): its default is the field's default
value in RunTaps.action, the scenario's DEFAULT_REST_BEFORE_READING_S.
Every error is a FieldError naming the goal field (amplitude_m = nan: allowed ...).
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Optional, Sequence

from vtap_scenario import FieldError, resolve_profile
from vtap_scenario.sections import DEFAULT_REST_BEFORE_READING_S, REST_BEFORE_READING
from vtap_tapper.tap_profiles import PROFILE_NAMES, TapProfile
from vtap_tapper.tap_program import TapProgram

DEFAULT_TOLERANCE_PERCENT = 2.0
DEFAULT_MAX_TAPS = 10000


@dataclass(frozen=True)
class ValidGoal:
    profile: TapProfile
    program: TapProgram
    rest_before_reading_s: float = DEFAULT_REST_BEFORE_READING_S


def _optional_positive(name: str, value: float) -> Optional[float]:
    value = float(value)
    if math.isnan(value) or math.isinf(value):
        raise FieldError(name, value, "a finite number (0 keeps the preset's value)")
    if value < 0:
        raise FieldError(name, value, "> 0 (0 keeps the preset's value)")
    return None if value == 0 else value


def validate_goal(profile: str, tap_count: int, tap_schedule: Sequence[int], amplitude_m: float,
                  frequency_hz: float, extension_taps: int, extension_tolerance_percent: float, max_taps: int,
                  default_profile: str = "paper_3mm_4hz", gravity_mps2: float = 9.81, lift_shape: str = "",
                  lift_fraction: float = 0.0, impact_duration_s: float = 0.0,
                  rest_before_reading_s: float = DEFAULT_REST_BEFORE_READING_S) -> ValidGoal:
    name = profile or default_profile
    if name not in PROFILE_NAMES:
        raise FieldError("profile", profile, "one of " + ", ".join(PROFILE_NAMES))
    amplitude = _optional_positive("amplitude_m", amplitude_m)
    frequency = _optional_positive("frequency_hz", frequency_hz)
    fraction = _optional_positive("lift_fraction", lift_fraction)
    impact = _optional_positive("impact_duration_s", impact_duration_s)
    p = resolve_profile(name, amplitude_m=amplitude, frequency_hz=frequency, lift_shape=lift_shape or None,
                        lift_fraction=fraction, impact_duration_s=impact, gravity_mps2=gravity_mps2)
    rest = REST_BEFORE_READING.parse(rest_before_reading_s, "rest_before_reading_s")
    schedule = tuple(int(n) for n in tap_schedule)
    if not schedule:
        if int(tap_count) < 1:
            raise FieldError("tap_count", int(tap_count), ">= 1 when tap_schedule is empty")
        schedule = (int(tap_count),)
    tol = float(extension_tolerance_percent)
    if math.isnan(tol) or tol < 0:
        raise FieldError("extension_tolerance_percent", tol, "> 0 % (0 = the default 2 %)")
    cap = int(max_taps) if int(max_taps) > 0 else max(DEFAULT_MAX_TAPS, schedule[-1])
    try:
        program = TapProgram(schedule=schedule, extension_taps=int(extension_taps),
                             extension_tolerance_percent=tol if tol > 0 else DEFAULT_TOLERANCE_PERCENT, max_taps=cap)
    except FieldError as exc:  # TapProgram says schedule; the goal field is tap_schedule
        if exc.field.startswith("schedule"):
            raise exc.with_prefix("tap_") from None
        raise
    return ValidGoal(profile=p, program=program, rest_before_reading_s=rest)
