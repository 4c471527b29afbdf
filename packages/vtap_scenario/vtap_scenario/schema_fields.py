"""The small declarative layer the schema is written in: each dataclass field carries its kind, unit, range and doc.

Declaring fields once lets the same declaration parse YAML (with errors naming the dotted path, the value and the
range), write it back in normal form, and generate docs/scenario-schema.md, so the three cannot drift apart.
"""
from __future__ import annotations

import dataclasses
import math
import numbers
import re
from dataclasses import dataclass
from typing import Any, Callable, Mapping, Optional, Sequence

from vtap_scenario.errors import ScenarioError, did_you_mean

REQUIRED = dataclasses.MISSING  # a field without a default must be given


def _fmt(x: float) -> str:
    if float(x).is_integer() and abs(x) < 1e7:
        return str(int(x))
    if isinstance(x, int) and x > 0 and x & (x - 1) == 0:
        return f"2^{x.bit_length() - 1}"  # 2^63, not 9.22337e+18
    return f"{x:g}"


@dataclass(frozen=True)
class Number:
    """A finite real (or integer) with an optional open/closed range and a unit ("" = dimensionless)."""

    unit: str = ""
    gt: Optional[float] = None
    ge: Optional[float] = None
    lt: Optional[float] = None
    le: Optional[float] = None
    integer: bool = False

    def allowed(self) -> str:
        unit = f" {self.unit}" if self.unit else ""
        what = "an integer" if self.integer else "a number"
        lo = (f"({_fmt(self.gt)}" if self.gt is not None else f"[{_fmt(self.ge)}" if self.ge is not None else None)
        hi = (f"{_fmt(self.lt)})" if self.lt is not None else f"{_fmt(self.le)}]" if self.le is not None else None)
        if lo and hi:
            return f"{what} in {lo}, {hi}{unit}"
        if lo:
            return (f"> {_fmt(self.gt)}" if self.gt is not None else f">= {_fmt(self.ge)}") + unit + \
                (" (integer)" if self.integer else "")
        if hi:
            return (f"< {_fmt(self.lt)}" if self.lt is not None else f"<= {_fmt(self.le)}") + unit
        return what + unit

    def parse(self, value: Any, path: str) -> Any:
        # bool is an int in Python; `yes`/`true` in a number field is a mistake, not 1.
        if isinstance(value, bool) or not isinstance(value, numbers.Real):  # numpy scalars are Real too
            raise ScenarioError(path, value, self.allowed())
        if isinstance(value, numbers.Integral):
            value = int(value)
        elif self.integer:
            value = float(value)
            if not value.is_integer():
                raise ScenarioError(path, value, self.allowed())
            value = int(value)
        if not self.integer:
            value = float(value)
        if isinstance(value, float) and not math.isfinite(value):
            raise ScenarioError(path, value, self.allowed())
        if ((self.gt is not None and not value > self.gt) or (self.ge is not None and not value >= self.ge)
                or (self.lt is not None and not value < self.lt) or (self.le is not None and not value <= self.le)):
            raise ScenarioError(path, value, self.allowed())
        return value


@dataclass(frozen=True)
class Choice:
    options: Sequence[str]

    def allowed(self) -> str:
        return "one of " + ", ".join(self.options)

    def parse(self, value: Any, path: str) -> str:
        if not isinstance(value, str) or value not in self.options:
            hint = did_you_mean(value, self.options) if isinstance(value, str) else None
            raise ScenarioError(path, value, self.allowed(), f"did you mean {hint!r}" if hint else "")
        return value


@dataclass(frozen=True)
class Text:
    """A string; with `pattern`, a name (used as an identifier in files, topics and references)."""

    pattern: Optional[str] = None
    max_length: int = 4000

    def allowed(self) -> str:
        if self.pattern:
            return f"a name matching {self.pattern} (at most {self.max_length} characters)"
        return f"text of at most {self.max_length} characters"

    def parse(self, value: Any, path: str) -> str:
        if not isinstance(value, str) or len(value) > self.max_length or (
                self.pattern and not re.fullmatch(self.pattern, value)):
            raise ScenarioError(path, value, self.allowed())
        return value


@dataclass(frozen=True)
class AscendingCounts:
    """A non-empty (or, with allow_empty, possibly empty), strictly ascending list of positive integers (cumulative
    tap counts)."""

    unit: str = ""
    max_value: int = 10**7
    allow_empty: bool = False

    def allowed(self) -> str:
        size = "possibly empty" if self.allow_empty else "non-empty"
        return f"a {size}, strictly ascending list of integers in [1, {self.max_value}]"

    def parse(self, value: Any, path: str) -> tuple:
        if not isinstance(value, (str, bytes, Mapping)) and hasattr(value, "__len__") and hasattr(value, "__iter__"):
            value = list(value)  # array.array from a ROS message, numpy arrays
        if not isinstance(value, list) or not (value or self.allow_empty):
            raise ScenarioError(path, value, self.allowed())
        item = Number(ge=1, le=self.max_value, integer=True)
        out = []
        for i, v in enumerate(value):
            n = item.parse(v, f"{path}[{i}]")
            if out and n <= out[-1]:
                raise ScenarioError(f"{path}[{i}]", v, f"> {out[-1]} (the list must be strictly ascending)")
            out.append(n)
        return tuple(out)


def spec(kind: Any, doc: str, default: Any = REQUIRED, nullable: bool = False, default_doc: str = "") -> Any:
    """A dataclass field described by `kind` (Number, Choice, Text, ...). nullable: `null` is a meaningful value
    (an alternative not chosen, or a default derived from other fields; `default_doc` then says which)."""
    metadata = {"kind": kind, "doc": doc, "nullable": nullable, "default_doc": default_doc}
    if default is REQUIRED:
        return dataclasses.field(metadata=metadata)
    return dataclasses.field(default=default, metadata=metadata)


def section(cls: type, doc: str, required: bool = False) -> Any:
    """A nested section. Omitted in YAML: all its defaults (or, when it has required fields, an error naming them)."""
    metadata = {"section": cls, "doc": doc}
    if required:
        return dataclasses.field(metadata=metadata)
    return dataclasses.field(default_factory=cls, metadata=metadata)


def custom(parse: Callable[[Any, str], Any], doc: str, allowed: str, default: Any = REQUIRED,
           default_doc: str = "") -> Any:
    """A field with its own parser (materials mapping, PSD)."""
    metadata = {"parse": parse, "doc": doc, "allowed": allowed, "default_doc": default_doc}
    if default is REQUIRED:
        return dataclasses.field(metadata=metadata)
    return dataclasses.field(default=default, metadata=metadata)


def require_mapping(data: Any, path: str, keys: Sequence[str]) -> Mapping[str, Any]:
    if data is None:
        return {}
    if not isinstance(data, Mapping):
        raise ScenarioError(path or "<scenario>", data, "a mapping with keys " + ", ".join(keys))
    return data


def reject_unknown_keys(data: Mapping[str, Any], path: str, keys: Sequence[str]) -> None:
    for key in data:
        if key not in keys:
            where = f"{path}.{key}" if path else str(key)
            hint = did_you_mean(str(key), keys)
            raise ScenarioError(where, data[key], "fields: " + ", ".join(keys),
                                f"unknown field, did you mean {hint!r}" if hint else "unknown field")


def parse_dataclass(cls: type, data: Any, path: str) -> Any:
    """Build the frozen dataclass `cls` from a YAML mapping, checking every key and value against its spec."""
    fields = [f for f in dataclasses.fields(cls) if f.init]
    keys = [f.name for f in fields]
    data = require_mapping(data, path, keys)
    reject_unknown_keys(data, path, keys)
    values = {}
    for f in fields:
        where = f"{path}.{f.name}" if path else f.name
        md = f.metadata
        if "section" in md:
            values[f.name] = parse_dataclass(md["section"], data.get(f.name), where)
            continue
        if f.name not in data:
            if f.default is dataclasses.MISSING and f.default_factory is dataclasses.MISSING:  # type: ignore[misc]
                allowed = md["allowed"] if "parse" in md else md["kind"].allowed()
                raise ScenarioError(where, None, allowed, "missing (required)")
            continue  # the dataclass default applies
        raw = data[f.name]
        if "parse" in md:
            values[f.name] = md["parse"](raw, where)
        elif raw is None:
            if not md["nullable"]:
                raise ScenarioError(where, raw, md["kind"].allowed())
            values[f.name] = None
        else:
            values[f.name] = md["kind"].parse(raw, where)
    obj = cls(**values)
    finish = getattr(obj, "finish", None)
    if finish is not None:
        obj = finish(path)  # cross-field rules of the section (one of two alternatives, ...) and derived defaults
    return obj


def exactly_one(obj: Any, path: str, a: str, b: str) -> None:
    """Two alternative fields (mass_kg / count): exactly one must be set."""
    va, vb = getattr(obj, a), getattr(obj, b)
    if (va is None) == (vb is None):
        field = f"{path}.{b}" if path else b
        raise ScenarioError(field, vb, f"exactly one of {a} or {b} (the other null)",
                            f"{a} = {va!r} and {b} = {vb!r}")


def to_plain(obj: Any) -> Any:
    """Dataclasses, tuples and mappings to plain dicts/lists (for YAML), in declaration order."""
    if dataclasses.is_dataclass(obj) and not isinstance(obj, type):
        to_dict = getattr(obj, "to_dict", None)
        if to_dict is not None:
            return to_dict()
        return {f.name: to_plain(getattr(obj, f.name)) for f in dataclasses.fields(obj) if f.init}
    if isinstance(obj, Mapping):
        return {k: to_plain(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [to_plain(v) for v in obj]
    return obj
