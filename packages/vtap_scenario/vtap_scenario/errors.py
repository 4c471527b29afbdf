"""The errors bad input raises: they name the field (dotted path), the value and what would have been allowed.

One message shape everywhere, e.g. "fill.mass_kg = -1.0: allowed > 0 kg", so that a service response, a parameter
rejection and a test all read the same. FieldError is the generic kind (a RunTaps goal field, a tap-profile argument);
ScenarioError is raised for scenario files and sections.
"""
from __future__ import annotations

import difflib
from typing import Any, Iterable, Optional


class FieldError(ValueError):
    """Bad value of one input field. `.field` is its dotted path (`fill.mass_kg`, `tap.schedule[2]`), `.value` the
    offending value, `.allowed` a human-readable description of what is allowed; `.reason` optionally says why."""

    def __init__(self, field: str, value: Any, allowed: str, reason: str = "") -> None:
        self.field = field
        self.value = value
        self.allowed = allowed
        self.reason = reason
        shown = _short_repr(value)
        middle = f"{reason}; " if reason else ""
        super().__init__(f"{field} = {shown}: {middle}allowed {allowed}")

    def with_prefix(self, prefix: str) -> "FieldError":
        """The same error with `prefix` put in front of the field path (a section checked on its own, then placed)."""
        return type(self)(prefix + self.field, self.value, self.allowed, self.reason)


class ScenarioError(FieldError):
    """A scenario (or a section of one) that does not validate."""

    @classmethod
    def from_field_error(cls, err: FieldError, prefix: str = "") -> "ScenarioError":
        return cls(prefix + err.field, err.value, err.allowed, err.reason)


def did_you_mean(word: str, candidates: Iterable[str]) -> Optional[str]:
    """The closest candidate to a mistyped key or name, or None when nothing is reasonably close."""
    matches = difflib.get_close_matches(word, list(candidates), n=1, cutoff=0.6)
    return matches[0] if matches else None


def _short_repr(value: Any) -> str:
    # Long values (a whole mapping pasted at the wrong place) would drown the message; keep the head.
    text = repr(value)
    return text if len(text) <= 120 else text[:117] + "..."
