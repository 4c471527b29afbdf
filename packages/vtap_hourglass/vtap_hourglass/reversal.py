"""Turning the glass over as a rotation of gravity in the glass's frame: g(phi) = |g| (sin phi, 0, -cos phi), phi
from 0 to pi about the y axis, with a smooth start and stop (phi = pi (1 - cos(pi s)) / 2, s = elapsed / duration).

Only the direction of gravity turns: the centrifugal and Euler forces of a real turning glass (omega^2 r and
d omega/dt r, a few % of g at a 1 s turn of a 10 cm glass, about g for a 0.1 s flip) are not modelled.
"""
from __future__ import annotations

import math
from typing import Tuple


def turn_angle_rad(elapsed_s: float, rotation_time_s: float) -> float:
    """Angle of the glass (0 upright, pi turned over) at elapsed_s after the turn started."""
    s = min(max(elapsed_s / rotation_time_s, 0.0), 1.0)
    return math.pi * (1.0 - math.cos(math.pi * s)) / 2.0


def gravity_at(angle_rad: float, gravity_mps2: float) -> Tuple[float, float, float]:
    """Gravity in the glass's frame when it is turned by angle_rad."""
    return (gravity_mps2 * math.sin(angle_rad), 0.0, -gravity_mps2 * math.cos(angle_rad))
