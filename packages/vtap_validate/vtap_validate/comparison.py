"""How a measured figure compares with what the literature expects: a tolerance band, a range, or a bound.

Every comparison carries its source and says itself in one line, e.g.

    poured packing at D/d = 10: measured 0.5712 vs expected 0.5962 +/- 0.02 (Benyahia & O'Neill 2005): FAIL

A measurement that is NaN (the run gave no figure) always fails: a missing number is not a pass.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Optional


@dataclass(frozen=True)
class Expectation:
    """expected +/- tolerance (kind "band"), [low, high] ("range"), <= high ("at_most") or >= low ("at_least")."""

    kind: str
    source: str
    expected: float = math.nan
    tolerance: float = math.nan
    low: float = -math.inf
    high: float = math.inf

    def __post_init__(self) -> None:
        if self.kind not in ("band", "range", "at_most", "at_least"):
            raise ValueError(f"kind = {self.kind!r}: allowed band, range, at_most, at_least")
        if self.kind == "band" and not (math.isfinite(self.expected) and self.tolerance >= 0):
            raise ValueError(f"band: expected {self.expected!r} must be finite and tolerance {self.tolerance!r} >= 0")
        if self.kind == "range" and not self.low <= self.high:
            raise ValueError(f"range: low {self.low!r} must be <= high {self.high!r}")

    @property
    def bounds(self) -> tuple[float, float]:
        if self.kind == "band":
            return self.expected - self.tolerance, self.expected + self.tolerance
        return self.low, self.high

    def accepts(self, measured: float) -> bool:
        if measured is None or not math.isfinite(measured):
            return False
        lo, hi = self.bounds
        return lo <= measured <= hi

    def describe(self, fmt: str = ".4f") -> str:
        if self.kind == "band":
            return f"{self.expected:{fmt}} +/- {self.tolerance:{fmt}}"
        if self.kind == "range":
            return f"in [{self.low:{fmt}}, {self.high:{fmt}}]"
        if self.kind == "at_most":
            return f"<= {self.high:{fmt}}"
        return f">= {self.low:{fmt}}"


def band(expected: float, tolerance: float, source: str) -> Expectation:
    return Expectation("band", source, expected=float(expected), tolerance=float(tolerance))


def in_range(low: float, high: float, source: str) -> Expectation:
    return Expectation("range", source, low=float(low), high=float(high))


def at_most(high: float, source: str) -> Expectation:
    return Expectation("at_most", source, high=float(high))


def at_least(low: float, source: str) -> Expectation:
    return Expectation("at_least", source, low=float(low))


@dataclass(frozen=True)
class Comparison:
    """One measured figure against one expectation."""

    quantity: str
    measured: float
    expectation: Expectation
    unit: str = ""
    fmt: str = ".4f"
    note: str = ""

    @property
    def passed(self) -> bool:
        return self.expectation.accepts(self.measured)

    @property
    def status(self) -> str:
        return "PASS" if self.passed else "FAIL"

    @property
    def measured_text(self) -> str:
        m = self.measured
        return "n/a" if m is None or not math.isfinite(m) else format(m, self.fmt)

    def line(self) -> str:
        unit = f" {self.unit}" if self.unit else ""
        text = (f"{self.quantity}: measured {self.measured_text}{unit} vs expected "
                f"{self.expectation.describe(self.fmt)}{unit} ({self.expectation.source}): {self.status}")
        return text + (f" — {self.note}" if self.note else "")

    def row(self) -> tuple[str, str, str, str, str]:
        return (self.quantity, self.measured_text, self.expectation.describe(self.fmt), self.expectation.source,
                self.status)

    def to_dict(self) -> dict:
        lo, hi = self.expectation.bounds
        return {"quantity": self.quantity, "measured": self.measured, "kind": self.expectation.kind,
                "expected": self.expectation.expected, "tolerance": self.expectation.tolerance, "low": lo,
                "high": hi, "source": self.expectation.source, "unit": self.unit, "passed": self.passed,
                "note": self.note}


def compare(quantity: str, measured: Optional[float], expectation: Expectation, unit: str = "",
            fmt: str = ".4f", note: str = "") -> Comparison:
    value = math.nan if measured is None else float(measured)
    return Comparison(quantity, value, expectation, unit, fmt, note)
