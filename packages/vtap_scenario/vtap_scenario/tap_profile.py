"""What one tap of the machine is: the presets and the validated parameters of the cam cycle.

This is schema, not motion: the scenario validates its `tap` section with it, and vtap_tapper.tap_profiles turns a
TapProfile into container motion knots. One cycle (period 1/f), starting and ending at rest on the anvil:

    lift (lift_fraction of the period, shape cosine | cycloidal | linear) up to peak_height_m, ending at rest
    release: free fall z = peak - g t^2 / 2 for sqrt(2 h / g), h = amplitude_m (the drop height of the standards)
    impact: the anvil stops the container from sqrt(2 g h) to 0 at constant deceleration in impact_duration_s,
            over stop_distance_m = sqrt(2 g h) * impact_duration_s / 2; that is why peak = h + stop distance, so the
            free fall is exactly the drop height and the container never goes below its rest level
    dwell at rest until the cycle ends (the bed settles; a reading is taken at the end of the dwell)
"""
from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Any, Dict, Optional

from vtap_scenario.errors import ScenarioError
from vtap_scenario.schema_fields import Choice, Number

STANDARD_GRAVITY_MPS2 = 9.81
LIFT_SHAPES = ("cosine", "cycloidal", "linear")
AMPLITUDE = Number(unit="m", gt=0.0, le=0.05)            # up to 50 mm: beyond any tapped-density standard
FREQUENCY = Number(unit="Hz", ge=0.1, le=20.0)           # 6 to 1200 taps/min
LIFT_FRACTION = Number(ge=0.1, le=0.95)
IMPACT_DURATION = Number(unit="s", ge=1e-5, le=5e-3)     # from one engine step at dt ~ 1e-5 s to a soft 5 ms stop
GRAVITY = Number(unit="m/s^2", gt=0.0, le=100.0)
DEFAULT_IMPACT_DURATION_S = 1e-3
DEFAULT_LIFT_SHAPE = "cosine"
DEFAULT_LIFT_FRACTION = 0.75
MIN_DWELL_S = 5e-3  # the bed needs many contact times (~1e-4 s) at rest after the impact before it is read
CUSTOM = "custom"


@dataclass(frozen=True)
class TapProfile:
    """A validated cam cycle. amplitude_m is the drop height (free-fall distance), frequency_hz the tap rate."""

    name: str
    amplitude_m: float
    frequency_hz: float
    lift_shape: str = DEFAULT_LIFT_SHAPE
    lift_fraction: float = DEFAULT_LIFT_FRACTION
    impact_duration_s: float = DEFAULT_IMPACT_DURATION_S
    gravity_mps2: float = STANDARD_GRAVITY_MPS2
    description: str = ""

    @property
    def period_s(self) -> float:
        return 1.0 / self.frequency_hz

    @property
    def taps_per_min(self) -> float:
        return 60.0 * self.frequency_hz

    @property
    def lift_time_s(self) -> float:
        return self.lift_fraction * self.period_s

    @property
    def free_fall_time_s(self) -> float:
        return math.sqrt(2.0 * self.amplitude_m / self.gravity_mps2)

    @property
    def impact_speed_mps(self) -> float:
        """Speed at which the container meets the anvil, sqrt(2 g h)."""
        return math.sqrt(2.0 * self.gravity_mps2 * self.amplitude_m)

    @property
    def stop_distance_m(self) -> float:
        return 0.5 * self.impact_speed_mps * self.impact_duration_s

    @property
    def peak_height_m(self) -> float:
        """Top of the lift above the rest level: drop height + the anvil's stop distance."""
        return self.amplitude_m + self.stop_distance_m

    @property
    def impact_time_in_cycle_s(self) -> float:
        return self.lift_time_s + self.free_fall_time_s

    @property
    def rest_time_in_cycle_s(self) -> float:
        """When the container is at rest on the anvil again (end of the impact)."""
        return self.impact_time_in_cycle_s + self.impact_duration_s

    @property
    def dwell_s(self) -> float:
        return self.period_s - self.rest_time_in_cycle_s


def _preset(name: str, amplitude_m: float, frequency_hz: float, lift_fraction: float, description: str) -> TapProfile:
    return TapProfile(name=name, amplitude_m=amplitude_m, frequency_hz=frequency_hz, lift_fraction=lift_fraction,
                      description=description)


PRESETS: Dict[str, TapProfile] = {
    p.name: p for p in (
        _preset("paper_3mm_4hz", 3.0e-3, 4.0, 0.75,
                "the eccentric-plate tap machine of the Swiss Defence Procurement Agency's energetic-materials lab "
                "(Ferrez et al.): 3 mm drop at 4 Hz (240 taps/min)"),
        _preset("usp616_method2_low_drop", 3.0e-3, 250.0 / 60.0, 0.75,
                "USP <616> / Ph. Eur. 2.9.34 method 2: fixed drop of 3 +/- 0.2 mm at a nominal 250 taps/min"),
        _preset("usp616_method1_high_drop", 14.0e-3, 300.0 / 60.0, 0.6,
                "USP <616> / Ph. Eur. 2.9.34 method 1: fixed drop of 14 +/- 2 mm at a nominal 300 taps/min; the "
                "longer fall leaves less of the cycle for the lift"),
    )
}
PROFILE_NAMES = tuple(PRESETS) + (CUSTOM,)


def resolve_profile(profile: str = "paper_3mm_4hz", *, amplitude_m: Optional[float] = None,
                    frequency_hz: Optional[float] = None, lift_shape: Optional[str] = None,
                    lift_fraction: Optional[float] = None, impact_duration_s: Optional[float] = None,
                    gravity_mps2: float = STANDARD_GRAVITY_MPS2, field_prefix: str = "") -> TapProfile:
    """A preset (values given here override its own) or `custom` (amplitude_m and frequency_hz required), validated.

    Raises ScenarioError naming `field_prefix + field` for NaN/negative/out-of-range values, an unknown preset, or a
    cycle in which the lift, the free fall, the impact and a minimum dwell do not fit.
    """
    f = field_prefix
    name = Choice(PROFILE_NAMES).parse(profile, f + "profile")
    overrides: Dict[str, Any] = {}
    for key, value, kind in (("amplitude_m", amplitude_m, AMPLITUDE), ("frequency_hz", frequency_hz, FREQUENCY),
                             ("lift_fraction", lift_fraction, LIFT_FRACTION),
                             ("impact_duration_s", impact_duration_s, IMPACT_DURATION)):
        if value is not None:
            overrides[key] = kind.parse(value, f + key)
    if lift_shape is not None:
        overrides["lift_shape"] = Choice(LIFT_SHAPES).parse(lift_shape, f + "lift_shape")
    g = GRAVITY.parse(gravity_mps2, f + "gravity_mps2")
    if name == CUSTOM:
        for key in ("amplitude_m", "frequency_hz"):
            if key not in overrides:
                kind = AMPLITUDE if key == "amplitude_m" else FREQUENCY
                raise ScenarioError(f + key, None, kind.allowed(), "required for the custom profile")
        base = TapProfile(name=CUSTOM, amplitude_m=overrides["amplitude_m"], frequency_hz=overrides["frequency_hz"],
                          description="custom profile")
    else:
        base = PRESETS[name]
    result = replace(base, gravity_mps2=g, **overrides)
    check_cycle_fits(result, field_prefix)
    return result


def check_cycle_fits(p: TapProfile, field_prefix: str = "") -> None:
    """The free fall, the impact and MIN_DWELL_S must fit in the part of the cycle the lift leaves."""
    needed_s = p.free_fall_time_s + p.impact_duration_s + MIN_DWELL_S
    available_s = (1.0 - p.lift_fraction) * p.period_s
    if needed_s > available_s:
        max_f = (1.0 - p.lift_fraction) / needed_s
        raise ScenarioError(
            field_prefix + "frequency_hz", p.frequency_hz, f"<= {max_f:.4g} Hz for this drop",
            f"the drop does not fit in the cycle: free fall {p.free_fall_time_s * 1e3:.1f} ms + impact "
            f"{p.impact_duration_s * 1e3:.1f} ms + dwell >= {MIN_DWELL_S * 1e3:.0f} ms must fit in the "
            f"{(1.0 - p.lift_fraction) * 100:.0f} % of the cycle not used by the lift (lift_fraction "
            f"{p.lift_fraction:g}, amplitude_m {p.amplitude_m:g})")
