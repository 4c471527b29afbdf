"""The `psd` section: a particle-size distribution, in exactly the kinds and field names of vtap_engine.psd.from_dict.

The structure and the obvious ranges are checked here (so a scenario fails at load, naming the field, without the
engine); the engine validates the numbers again when it builds the distribution. The few statistics the fill
feasibility check needs (smallest and largest diameter, number-mean <d> and <d^3>) are computed here by quadrature,
because the scenario package must not import the engine.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Dict, List, Mapping, Sequence, Tuple

import numpy as np

from vtap_scenario.errors import ScenarioError, did_you_mean
from vtap_scenario.schema_fields import Number

POSITIVE_M = Number(unit="m", gt=0.0, le=1.0)  # a grain diameter: > 0, at most 1 m
FRACTION_WEIGHT = Number(ge=0.0)
RELATIVE_STD = Number(gt=0.0, le=0.3)          # the engine's limit for a broadened multimodal mode

# kind -> (required fields, optional fields), as vtap_engine.psd declares them.
KINDS: Dict[str, Tuple[Tuple[str, ...], Tuple[str, ...]]] = {
    "normal": (("mean_m", "std_m", "min_m", "max_m"), ()),
    "uniform": (("min_m", "max_m"), ()),
    "lognormal": (("median_m", "geometric_std", "min_m", "max_m"), ()),
    "multimodal": (("diameters_m", "mass_fractions"), ("relative_std",)),
    "sieve": (("edges_m", "mass_fractions"), ()),
}

KIND_DOCS = {
    "normal": "normal N(mean_m, std_m) of diameters truncated to [min_m, max_m]",
    "uniform": "diameters uniform on [min_m, max_m)",
    "lognormal": "ln d normal, median median_m, geometric standard deviation geometric_std (> 1), in [min_m, max_m]",
    "multimodal": "modes of diameter diameters_m with MASS fractions mass_fractions (normalised); relative_std: "
                  "null (exact sizes), one number or one per mode in (0, 0.3] (a normal mode of std s*d truncated "
                  "to d*[1-3s, 1+3s])",
    "sieve": "sieve classes [edges_m[k], edges_m[k+1]) with MASS fractions; number density uniform in d within a class",
}

FIELD_DOCS = {
    "mean_m": ("m", "> 0, in [min_m, max_m]"), "std_m": ("m", "> 0"), "min_m": ("m", "in (0, 1] m"),
    "max_m": ("m", "> min_m, <= 1 m"), "median_m": ("m", "in (0, 1] m"), "geometric_std": ("", "> 1"),
    "diameters_m": ("m", "a non-empty list of diameters in (0, 1] m"),
    "mass_fractions": ("", "one number >= 0 per mode/class, sum > 0 (normalised)"),
    "relative_std": ("", "null, a number or one per mode, each in (0, 0.3]"),
    "edges_m": ("m", "at least 2 strictly ascending diameters in (0, 1] m"),
}

_GRID = 4001  # quadrature points per class; the statistics feed a feasibility check, not the physics


@dataclass(frozen=True)
class Psd:
    """A validated PSD. `fields` holds the kind's fields in the engine's order (lists as tuples)."""

    kind: str
    fields: Tuple[Tuple[str, Any], ...]

    def get(self, name: str) -> Any:
        return dict(self.fields).get(name)

    def to_dict(self) -> Dict[str, Any]:
        """The mapping vtap_engine.psd.from_dict takes."""
        out: Dict[str, Any] = {"kind": self.kind}
        for name, value in self.fields:
            out[name] = list(value) if isinstance(value, tuple) else value
        return out

    # ---- statistics (number-weighted), for feasibility checks and derived defaults ----------------------------
    @property
    def min_diameter_m(self) -> float:
        return min(lo for lo, _, _ in self._classes())

    @property
    def max_diameter_m(self) -> float:
        return max(hi for _, hi, _ in self._classes())

    @property
    def mean_diameter_m(self) -> float:
        return self._moment(1)

    @property
    def mean_cube_diameter_m3(self) -> float:
        """<d^3> (m^3): a grain's mean solid volume is pi/6 <d^3>."""
        return self._moment(3)

    def _classes(self) -> List[Tuple[float, float, Any]]:
        return [c[:3] for c in self._class_list()]

    def _class_list(self) -> List[Tuple[float, float, Any, float]]:
        """(lo, hi, shape, mass weight) per class: shape None = number density uniform in d, ("normal", mu, sigma)
        or ("lognormal", median, gsd) shape it; lo == hi is an exact size."""
        g = self.get
        if self.kind == "normal":
            return [(g("min_m"), g("max_m"), ("normal", g("mean_m"), g("std_m")), 1.0)]
        if self.kind == "uniform":
            return [(g("min_m"), g("max_m"), None, 1.0)]
        if self.kind == "lognormal":
            return [(g("min_m"), g("max_m"), ("lognormal", g("median_m"), g("geometric_std")), 1.0)]
        if self.kind == "multimodal":
            rs = g("relative_std")
            out = []
            for k, (d, w) in enumerate(zip(g("diameters_m"), g("mass_fractions"), strict=True)):
                s = None if rs is None else (rs[k] if isinstance(rs, tuple) else rs)
                if s is None:
                    out.append((d, d, None, w))
                else:
                    out.append((d * (1 - 3 * s), d * (1 + 3 * s), ("normal", d, s * d), w))
            return out
        edges, w = g("edges_m"), g("mass_fractions")
        return [(edges[k], edges[k + 1], None, w[k]) for k in range(len(w))]

    def _moment(self, k: int) -> float:
        # Number fraction of a class given by mass: n_c proportional to w_c / <d^3>_c (as the engine does).
        classes = self._class_list()
        m1, m3, wts = [], [], []
        for lo, hi, shape, w in classes:
            mk, m3c = _class_moment(lo, hi, shape, k), _class_moment(lo, hi, shape, 3)
            m1.append(mk)
            m3.append(m3c)
            wts.append(w)
        if len(classes) == 1:
            return m1[0]
        n = np.array(wts) / np.array(m3)
        n = n / n.sum()
        return float(np.dot(n, m1))


def _class_moment(lo: float, hi: float, shape: Any, k: int) -> float:
    if hi <= lo:
        return lo**k
    d = np.linspace(lo, hi, _GRID)
    if shape is None:
        pdf = np.ones_like(d)
    elif shape[0] == "normal":
        pdf = np.exp(-0.5 * ((d - shape[1]) / shape[2]) ** 2)
    else:
        pdf = np.exp(-0.5 * (np.log(d / shape[1]) / math.log(shape[2])) ** 2) / d
    wq = np.full(_GRID, 1.0)  # trapezoid weights
    wq[0] = wq[-1] = 0.5
    return float(np.sum(wq * pdf * d**k) / np.sum(wq * pdf))


def _num(value: Any, path: str, kind: Number) -> float:
    return kind.parse(value, path)


def _num_list(value: Any, path: str, kind: Number, min_len: int = 1) -> Tuple[float, ...]:
    if not isinstance(value, (list, tuple)) or len(value) < min_len:
        raise ScenarioError(path, value, f"a list of at least {min_len} numbers, each {kind.allowed()}")
    return tuple(kind.parse(v, f"{path}[{i}]") for i, v in enumerate(value))


def parse_psd(data: Any, path: str = "psd") -> Psd:
    """Validate the structure of a PSD mapping (kind + fields) and return a Psd."""
    if not isinstance(data, Mapping):
        raise ScenarioError(path, data, "a mapping with 'kind' (" + ", ".join(KINDS) + ") and the kind's fields")
    kind = data.get("kind")
    if kind not in KINDS:
        hint = did_you_mean(kind, KINDS) if isinstance(kind, str) else None
        raise ScenarioError(f"{path}.kind", kind, "one of " + ", ".join(KINDS),
                            f"did you mean {hint!r}" if hint else ("missing (required)" if kind is None else ""))
    required, optional = KINDS[kind]
    allowed_keys = ("kind",) + required + optional
    for key in data:
        if key not in allowed_keys:
            hint = did_you_mean(str(key), allowed_keys)
            raise ScenarioError(f"{path}.{key}", data[key], f"fields of kind {kind!r}: " + ", ".join(allowed_keys),
                                f"unknown field, did you mean {hint!r}" if hint else "unknown field")
    for key in required:
        if key not in data:
            raise ScenarioError(f"{path}.{key}", None, FIELD_DOCS[key][1], f"missing (required for kind {kind!r})")
    p = {key: f"{path}.{key}" for key in allowed_keys}
    values: Dict[str, Any] = {}
    if kind in ("normal", "uniform", "lognormal"):
        values["min_m"] = _num(data["min_m"], p["min_m"], POSITIVE_M)
        values["max_m"] = _num(data["max_m"], p["max_m"], POSITIVE_M)
        if not values["max_m"] > values["min_m"]:
            raise ScenarioError(p["max_m"], values["max_m"], f"> min_m = {values['min_m']:g} m")
    if kind == "normal":
        values["mean_m"] = _num(data["mean_m"], p["mean_m"], POSITIVE_M)
        values["std_m"] = _num(data["std_m"], p["std_m"], Number(unit="m", gt=0.0, le=1.0))
        if not values["min_m"] <= values["mean_m"] <= values["max_m"]:
            raise ScenarioError(p["mean_m"], values["mean_m"],
                                f"in [min_m, max_m] = [{values['min_m']:g}, {values['max_m']:g}] m")
    elif kind == "lognormal":
        values["median_m"] = _num(data["median_m"], p["median_m"], POSITIVE_M)
        values["geometric_std"] = _num(data["geometric_std"], p["geometric_std"], Number(gt=1.0, le=100.0))
    elif kind == "multimodal":
        d = _num_list(data["diameters_m"], p["diameters_m"], POSITIVE_M)
        w = _mass_fractions(data["mass_fractions"], p["mass_fractions"], len(d), "diameters_m")
        values["diameters_m"], values["mass_fractions"] = d, w
        rs = data.get("relative_std")
        if rs is None:
            values["relative_std"] = None
        elif isinstance(rs, (list, tuple)):
            rs_t = _num_list(rs, p["relative_std"], RELATIVE_STD)
            if len(rs_t) != len(d):
                raise ScenarioError(p["relative_std"], rs, f"null, one number, or {len(d)} numbers (one per mode)")
            values["relative_std"] = rs_t
        else:
            values["relative_std"] = _num(rs, p["relative_std"], RELATIVE_STD)
    elif kind == "sieve":
        edges = _num_list(data["edges_m"], p["edges_m"], POSITIVE_M, min_len=2)
        for i in range(1, len(edges)):
            if not edges[i] > edges[i - 1]:
                raise ScenarioError(f"{p['edges_m']}[{i}]", edges[i],
                                    f"> {edges[i - 1]:g} m (edges strictly ascending)")
        values["edges_m"] = edges
        values["mass_fractions"] = _mass_fractions(data["mass_fractions"], p["mass_fractions"], len(edges) - 1,
                                                   "classes (len(edges_m) - 1)")
    order = required + optional
    return Psd(kind=kind, fields=tuple((k, values[k]) for k in order if k in values))


def _mass_fractions(value: Any, path: str, n: int, per: str) -> Tuple[float, ...]:
    w = _num_list(value, path, FRACTION_WEIGHT)
    if len(w) != n:
        raise ScenarioError(path, value, f"{n} numbers (one per {per})")
    if not sum(w) > 0:
        raise ScenarioError(path, value, "numbers >= 0 with a sum > 0")
    return w


def describe_kinds() -> Sequence[Tuple[str, str, Tuple[str, ...], Tuple[str, ...]]]:
    """(kind, description, required fields, optional fields) for the docs."""
    return [(k, KIND_DOCS[k], req, opt) for k, (req, opt) in KINDS.items()]
