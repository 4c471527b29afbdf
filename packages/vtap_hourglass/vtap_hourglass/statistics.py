"""Clogging probability over seeds: the fraction of runs that clogged, with the Wilson score interval (good at small
counts and at 0 or 1, where the normal approximation gives nonsense; Wilson 1927, J. Am. Stat. Assoc. 22, 209)."""
from __future__ import annotations

import math
from typing import Tuple

Z_95 = 1.959963984540054  # two-sided 95 %


def wilson_interval(successes: int, trials: int, z: float = Z_95) -> Tuple[float, float]:
    """(low, high) of the Wilson score interval of successes / trials."""
    if trials <= 0:
        raise ValueError(f"trials = {trials!r}; allowed: >= 1")
    if not 0 <= successes <= trials:
        raise ValueError(f"successes = {successes!r}; allowed: 0..trials ({trials})")
    p = successes / trials
    denom = 1.0 + z * z / trials
    centre = (p + z * z / (2 * trials)) / denom
    half = z * math.sqrt(p * (1 - p) / trials + z * z / (4 * trials * trials)) / denom
    low = 0.0 if successes == 0 else max(0.0, centre - half)    # exact ends (no 1e-17 from rounding)
    high = 1.0 if successes == trials else min(1.0, centre + half)
    return low, high
