"""The sweep file: a base scenario, the parameters to vary, the seeds, what to collect.

    name: blend_ternary
    base: ../blend_70_20_10_narrow.yaml        # relative to this file
    combine: product                           # product (every combination) | zip (the i-th values together)
    seeds: [1, 2, 3]                           # or {count: 3, first: 1}
    parameters:
      - path: tap.profile                      # a dotted path into the scenario
        values: [usp_method2, usp_method1]
      - path: container.diameter_m
        grid: {start: 0.014, stop: 0.030, num: 5}           # inclusive, evenly spaced
      - path: fill.count
        random: {low: 300, high: 900, n: 4, integer: true}  # drawn once, with the sweep's own seed
      - path: psd.mass_fractions               # a blend: points on the simplex, summing to 1
        simplex: {components: 3, step: 0.1, min: 0.05}
    collect: [bulk_density_kgpm3, tapped_density_kgpm3, hausner_ratio]
    set:                                       # fixed changes for every point (a smaller fill, a shorter run)
      fill.mass_kg: 0.02
    full:                                      # `vtap sweep --full`: these top-level fields replace the ones above
      base: ../blend_70_20_10_narrow_full.yaml
      seeds: {count: 10}

The base is a tap-test scenario or an hourglass scenario (one with a top-level `hourglass:` section; vary its
orifice with one-ratio lists, `path: hourglass.orifice_sweep, values: [[3], [4], [5]]`).

Errors name the field (`parameters[2].grid.num`) and the allowed range, as the scenario loader's do.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Dict, List, Optional, Union

import yaml

from vtap_scenario import FieldError

COMBINE = ("product", "zip")
KINDS = ("values", "grid", "random", "simplex")


@dataclass(frozen=True)
class Parameter:
    path: str                 # dotted path into the scenario mapping
    values: tuple             # the values it takes, in order (random and simplex expanded at load)
    kind: str


@dataclass
class SweepFile:
    name: str
    base_path: Path
    parameters: List[Parameter]
    seeds: List[int]
    combine: str = "product"
    collect: List[str] = field(default_factory=list)
    sweep_seed: int = 0
    source: Optional[Path] = None
    full: bool = False        # the `full:` variant
    fixed: Dict[str, Any] = field(default_factory=dict)   # `set:`, applied to every point
    description: str = ""


_MISSING = "(missing)"


def _require(data: Dict[str, Any], key: str, where: str, allowed: str) -> Any:
    if key not in data:
        raise FieldError(f"{where}{key}", _MISSING, allowed, "required")
    return data[key]


def _number(value: Any, where: str, integer: bool = False) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(float(value)):
        raise FieldError(where, value, "a finite number")
    if integer and float(value) != int(value):
        raise FieldError(where, value, "an integer")
    return float(value)


def _count(value: Any, where: str, low: int = 1, high: int = 100_000) -> int:
    n = _number(value, where, integer=True)
    if not low <= n <= high:
        raise FieldError(where, value, f"an integer {low}..{high}")
    return int(n)


def simplex_points(components: int, step: float, minimum: float = 0.0) -> List[tuple]:
    """Every composition with `components` parts that are multiples of `step`, each >= minimum, summing to 1
    (rounded to 1e-12 so that 0.7 is 0.7)."""
    units = round(1.0 / step)
    low = math.ceil(minimum / step - 1e-9)
    out: List[tuple] = []

    def rec(prefix: List[int], left: int, parts: int) -> None:
        if parts == 1:
            if left >= low:
                out.append(tuple(round(k * step, 12) for k in prefix + [left]))
            return
        for k in range(low, left - low * (parts - 1) + 1):
            rec(prefix + [k], left - k, parts - 1)

    rec([], units, components)
    return out


def _grid(spec: Any, where: str) -> tuple:
    if not isinstance(spec, dict):
        raise FieldError(where, spec, "a mapping with start, stop, num (and integer)")
    start = _number(_require(spec, "start", where + ".", "a number"), f"{where}.start")
    stop = _number(_require(spec, "stop", where + ".", "a number"), f"{where}.stop")
    num = _count(_require(spec, "num", where + ".", "an integer 1..10000"), f"{where}.num", 1, 10_000)
    values = tuple(start + (stop - start) * k / (num - 1) if num > 1 else start for k in range(num))
    return tuple(int(round(v)) for v in values) if spec.get("integer", False) else values


def _random(spec: Any, where: str, sweep_seed: int, index: int) -> tuple:
    import numpy as np

    if not isinstance(spec, dict):
        raise FieldError(where, spec, "a mapping with low, high, n (and integer)")
    low = _number(_require(spec, "low", where + ".", "a number"), f"{where}.low")
    high = _number(_require(spec, "high", where + ".", "a number"), f"{where}.high")
    if not high > low:
        raise FieldError(f"{where}.high", high, f"a number above low = {low:g}")
    n = _count(_require(spec, "n", where + ".", "an integer 1..10000"), f"{where}.n", 1, 10_000)
    draws = np.random.default_rng([sweep_seed, index]).uniform(low, high, size=n)
    return (tuple(int(round(v)) for v in draws) if spec.get("integer", False) else tuple(float(v) for v in draws))


def _simplex(spec: Any, where: str) -> tuple:
    if not isinstance(spec, dict):
        raise FieldError(where, spec, "a mapping with components, step (and min)")
    components = _count(_require(spec, "components", where + ".", "an integer 2..10"), f"{where}.components", 2, 10)
    step = _number(_require(spec, "step", where + ".", "a number"), f"{where}.step")
    if not (0.0 < step <= 0.5) or abs(1.0 / step - round(1.0 / step)) > 1e-9:
        raise FieldError(f"{where}.step", step, "0 < step <= 0.5 with 1/step a whole number (0.1, 0.05, 0.25 ...)")
    minimum = _number(spec.get("min", 0.0), f"{where}.min")
    if not 0.0 <= minimum * components <= 1.0:
        raise FieldError(f"{where}.min", minimum, f"0..{1.0 / components:g} (every part >= min, parts sum to 1)")
    values = tuple(list(p) for p in simplex_points(components, step, minimum))
    if not values:
        raise FieldError(f"{where}.min", minimum, f"a minimum that leaves a composition at step {step:g}")
    return values


def _parameter(data: Any, index: int, sweep_seed: int) -> Parameter:
    where = f"parameters[{index}]"
    if not isinstance(data, dict):
        raise FieldError(where, data, f"a mapping with path and one of {', '.join(KINDS)}")
    path = _require(data, "path", where + ".", "a dotted path into the scenario (e.g. container.diameter_m)")
    if not isinstance(path, str) or not path or any(not part for part in path.split(".")):
        raise FieldError(f"{where}.path", path, "a dotted path into the scenario (e.g. container.diameter_m)")
    kinds = [k for k in KINDS if k in data]
    if len(kinds) != 1:
        raise FieldError(where, sorted(data), f"path and exactly one of {', '.join(KINDS)}")
    kind = kinds[0]
    unknown = set(data) - {"path", kind}
    if unknown:
        raise FieldError(f"{where}.{sorted(unknown)[0]}", data[sorted(unknown)[0]], f"only path and {kind} here",
                         "unknown field")
    spec = data[kind]
    if kind == "values":
        if not isinstance(spec, list) or not spec:
            raise FieldError(f"{where}.values", spec, "a non-empty list")
        values = tuple(spec)
    elif kind == "grid":
        values = _grid(spec, f"{where}.grid")
    elif kind == "random":
        values = _random(spec, f"{where}.random", sweep_seed, index)
    else:
        values = _simplex(spec, f"{where}.simplex")
    return Parameter(path=path, values=values, kind=kind)


def _seeds(data: Any) -> List[int]:
    if data is None:
        return [1]
    if isinstance(data, list):
        if not data:
            raise FieldError("seeds", data, "a non-empty list of integers, or {count, first}")
        seeds = [_count(s, f"seeds[{i}]", 0, 2**31 - 1) for i, s in enumerate(data)]
        if len(set(seeds)) != len(seeds):
            raise FieldError("seeds", seeds, "distinct seeds (each run needs its own)")
        return seeds
    if isinstance(data, dict):
        count = _count(_require(data, "count", "seeds.", "an integer 1..100000"), "seeds.count", 1, 100_000)
        first = _count(data.get("first", 1), "seeds.first", 0, 2**31 - 1)
        return list(range(first, first + count))
    raise FieldError("seeds", data, "a list of integers or {count, first}")


ALLOWED_KEYS = ("name", "description", "base", "set", "combine", "seeds", "parameters", "collect", "sweep_seed",
                "full")
FULL_KEYS = ("base", "set", "combine", "seeds", "parameters", "collect", "sweep_seed")


def _with_full(data: Dict[str, Any]) -> Dict[str, Any]:
    """The sweep's `full:` fields over its scaled ones (the --full variant), or a clear error if it has none."""
    full = data.get("full")
    if full is None:
        raise FieldError("full", _MISSING, "a mapping of " + ", ".join(FULL_KEYS),
                         "this sweep has no full-size variant (--full needs one)")
    if not isinstance(full, dict) or not full:
        raise FieldError("full", full, "a mapping of " + ", ".join(FULL_KEYS))
    for key in full:
        if key not in FULL_KEYS:
            raise FieldError(f"full.{key}", full[key], ", ".join(FULL_KEYS), "unknown field")
    return {**{k: v for k, v in data.items() if k != "full"}, **full}


def from_mapping(data: Any, source: Optional[Path] = None, full: bool = False) -> SweepFile:
    """The validated sweep; with full=True its `full:` variant."""
    if not isinstance(data, dict):
        raise FieldError("(sweep file)", data, "a YAML mapping with name, base, parameters")
    for key in data:
        if key not in ALLOWED_KEYS:
            raise FieldError(str(key), data[key], ", ".join(ALLOWED_KEYS), "unknown field")
    if data.get("full") is not None and not isinstance(data["full"], dict):
        raise FieldError("full", data["full"], "a mapping of " + ", ".join(FULL_KEYS))
    if full:
        data = _with_full(data)
    name = _require(data, "name", "", "letters, digits, '_' and '-'")
    if not isinstance(name, str) or not name or not name.replace("_", "").replace("-", "").isalnum():
        raise FieldError("name", name, "letters, digits, '_' and '-'")
    base = _require(data, "base", "", "the path of the base scenario (relative to the sweep file)")
    base_path = Path(str(base))
    if source is not None and not base_path.is_absolute():
        base_path = (source.parent / base_path).resolve()
    combine = data.get("combine", "product")
    if combine not in COMBINE:
        raise FieldError("combine", combine, " | ".join(COMBINE))
    sweep_seed = _count(data.get("sweep_seed", 0), "sweep_seed", 0, 2**31 - 1)
    params_data = _require(data, "parameters", "", "a non-empty list")
    if not isinstance(params_data, list) or not params_data:
        raise FieldError("parameters", params_data, "a non-empty list")
    parameters = [_parameter(p, i, sweep_seed) for i, p in enumerate(params_data)]
    paths = [p.path for p in parameters]
    if len(set(paths)) != len(paths):
        raise FieldError("parameters", paths, "each path once")
    if combine == "zip" and len({len(p.values) for p in parameters}) > 1:
        raise FieldError("combine", combine, "product, or parameters with equal numbers of values for zip",
                         ", ".join(f"{p.path}: {len(p.values)} values" for p in parameters))
    fixed = data.get("set") or {}
    if not isinstance(fixed, dict) or not all(isinstance(k, str) and k and all(k.split(".")) for k in fixed):
        raise FieldError("set", fixed, "a mapping of dotted paths to values (fill.count: 300)")
    overlap = sorted(set(fixed) & set(paths))
    if overlap:
        raise FieldError(f"set.{overlap[0]}", fixed[overlap[0]], "a path that no parameter varies",
                         "set and parameters both give it")
    collect = data.get("collect", [])
    if not isinstance(collect, list) or not all(isinstance(c, str) for c in collect):
        raise FieldError("collect", collect, "a list of report field names")
    return SweepFile(name=name, base_path=base_path, parameters=parameters, seeds=_seeds(data.get("seeds")),
                     combine=combine, collect=list(collect), sweep_seed=sweep_seed, source=source, full=full,
                     fixed=dict(fixed),
                     description=str(data.get("description") or ""))


def load(path: Union[str, Path], full: bool = False) -> SweepFile:
    path = Path(path).resolve()
    try:
        data = yaml.safe_load(path.read_text())
    except OSError as exc:
        raise FieldError("(sweep file)", str(path), "a readable YAML file", exc.strerror or str(exc)) from None
    except yaml.YAMLError as exc:
        raise FieldError(str(path), "(unparsable)", "valid YAML", str(exc)) from exc
    return from_mapping(data, source=path, full=full)
