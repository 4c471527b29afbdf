"""Particle-size distributions (PSD): what grain diameters a fill is made of.

Every distribution is a *number* distribution of diameters in metres. Distributions given by mass (the modes of a
multimodal mix, the classes of a sieve table) are converted to number fractions, n_k proportional to w_k / <d^3>_k,
because a class's mass is its grain count times its mean grain volume. So the paper's 35:5:1 mix at 70:20:10 by mass
is about 98 % fines by count.

Sampling is done in C++ with the engine's portable xoshiro256** generator: a seed gives the same diameters on every
machine.

    >>> from vtap_engine import psd
    >>> mix = psd.Multimodal(diameters_m=[3.5e-3, 0.5e-3, 0.1e-3], mass_fractions=[70, 20, 10])
    >>> d = mix.sample_diameters_m(mass_kg=0.01, density_kgpm3=1800.0, seed=1)
"""

from __future__ import annotations

from typing import Any, Mapping, Sequence

import numpy as np

from . import _core

__all__ = ["Distribution", "NormalTruncated", "Uniform", "Lognormal", "Multimodal", "SieveTable", "from_dict"]


def _float_list(name: str, values: Sequence[float]) -> list[float]:
    try:
        out = [float(v) for v in values]
    except TypeError as exc:
        raise ValueError(f"{name} = {values!r}; allowed: a sequence of numbers") from exc
    return out


class Distribution:
    """Common interface of all PSD kinds (do not instantiate directly)."""

    kind: str = ""
    _fields: tuple[str, ...] = ()
    _optional: tuple[str, ...] = ()

    def __init__(self) -> None:
        self._core: Any = None

    # ---- derived quantities --------------------------------------------------------------------------------
    @property
    def mean_diameter_m(self) -> float:
        """Number-weighted mean diameter <d> (m)."""
        return float(self._core.mean_diameter_m)

    @property
    def mass_mean_diameter_m(self) -> float:
        """Mass-weighted mean diameter D[4,3] = <d^4> / <d^3> (m)."""
        return float(self._core.mass_mean_diameter_m)

    @property
    def min_diameter_m(self) -> float:
        return float(self._core.min_diameter_m)

    @property
    def max_diameter_m(self) -> float:
        return float(self._core.max_diameter_m)

    @property
    def num_classes(self) -> int:
        """Modes (multimodal), sieve classes, or 1 for a continuous distribution."""
        return int(self._core.num_classes)

    @property
    def number_fractions(self) -> np.ndarray:
        """Number fraction of each class (sums to 1)."""
        return np.asarray(self._core.number_fractions)

    @property
    def mass_fractions(self) -> np.ndarray:
        """Mass fraction of each class (sums to 1)."""
        return np.asarray(self._core.mass_fractions)

    def moment(self, k: int) -> float:
        """Number-weighted raw moment <d^k> (m^k), k in 1..6."""
        return float(self._core.moment(int(k)))

    def mean_grain_mass_kg(self, density_kgpm3: float) -> float:
        """Mean mass of one grain, density * pi/6 * <d^3> (kg)."""
        return float(density_kgpm3) * np.pi / 6.0 * self.moment(3)

    # ---- sampling ------------------------------------------------------------------------------------------
    def sample_diameters_m(
        self,
        count: int | None = None,
        mass_kg: float | None = None,
        density_kgpm3: float | None = None,
        seed: int = 0,
        return_classes: bool = False,
        per_class: bool = False,
    ) -> np.ndarray | tuple[np.ndarray, np.ndarray]:
        """Draw diameters (m), either `count` grains or grains totalling `mass_kg` at `density_kgpm3`.

        By mass, grains are drawn in order and drawing stops at the first grain that would make the total exceed
        mass_kg by more than half of that grain (it is not kept), so the total is within about half a grain of the
        target. With return_classes=True also returns the class (mode / sieve class) index of each grain (int32),
        e.g. as the species of a multimodal mix.

        Grains are drawn from the mixture one by one, so a small sample holds the classes' fractions only up to its
        sampling noise (30 g of a 7 / 2.5 / 1 mm 70:20:10 mix has ~50 coarse grains: +-0.1 on the coarse fraction).
        per_class=True draws each class on its own instead: by mass, class k gets mass_kg * mass_fractions[k]
        (each within half of one of its grains); by count, count * number_fractions[k] rounded so that the counts
        add up to count (largest remainders). The grains are then shuffled (seeded), so the order in which they are
        placed mixes the classes as a draw from the mixture does.
        """
        if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0 or seed >= 2**64:
            raise ValueError(f"seed = {seed!r}; allowed: an integer in [0, 2**64)")
        if (count is None) == (mass_kg is None):
            raise ValueError(
                f"count = {count!r}, mass_kg = {mass_kg!r}; allowed: exactly one of count or mass_kg")
        if count is not None:
            if isinstance(count, bool) or not isinstance(count, (int, np.integer)) or count < 0:
                raise ValueError(f"count = {count!r}; allowed: an integer >= 0")
            if density_kgpm3 is not None:
                raise ValueError(f"density_kgpm3 = {density_kgpm3!r}; allowed: only together with mass_kg")
        elif density_kgpm3 is None:
            raise ValueError("density_kgpm3 = None; allowed: a density > 0 (kg/m^3) when sampling by mass_kg")
        if per_class and self.num_classes > 1:
            return self._sample_per_class(count, mass_kg, density_kgpm3, int(seed), return_classes)
        if count is not None:
            diameters, classes = self._core.sample_count(int(count), int(seed))
        else:
            diameters, classes = self._core.sample_mass(float(mass_kg), float(density_kgpm3), int(seed))
        return (diameters, classes) if return_classes else diameters

    def class_distribution(self, k: int) -> "Distribution":
        """Class k alone (a mode, a sieve class) as a distribution of its own; a one-class kind is its class 0."""
        if k != 0:
            raise ValueError(f"class = {k!r}; allowed: 0 ({self.kind} has one class)")
        return self

    def _sample_per_class(self, count: int | None, mass_kg: float | None, density_kgpm3: float | None, seed: int,
                          return_classes: bool) -> np.ndarray | tuple[np.ndarray, np.ndarray]:
        """sample_diameters_m(per_class=True), its arguments already checked there."""
        classes = range(self.num_classes)
        if count is not None:
            exact = int(count) * self.number_fractions
            counts = np.floor(exact).astype(np.int64)
            counts[np.argsort(counts - exact, kind="stable")[: int(count) - int(counts.sum())]] += 1
        # each class its own stream of random numbers (golden-ratio mixing of the seed), the shuffle another
        parts = []
        for k in classes:
            class_seed = (seed * 0x9E3779B97F4A7C15 + k + 1) % 2**64
            sub = self.class_distribution(k)
            if count is not None:
                d = sub.sample_diameters_m(count=int(counts[k]), seed=class_seed)
            elif self.mass_fractions[k] > 0.0:
                d = sub.sample_diameters_m(mass_kg=float(mass_kg) * float(self.mass_fractions[k]),
                                           density_kgpm3=density_kgpm3, seed=class_seed)
            else:
                d = np.empty(0)
            parts.append(np.asarray(d, dtype=np.float64))
        diameters = np.concatenate(parts)
        labels = np.concatenate([np.full(part.size, k, dtype=np.int32) for k, part in zip(classes, parts, strict=True)])
        order = np.random.default_rng(seed).permutation(diameters.size)
        return (diameters[order], labels[order]) if return_classes else diameters[order]

    # ---- serialisation -------------------------------------------------------------------------------------
    def to_dict(self) -> dict[str, Any]:
        """{"kind": ..., fields...}; psd.from_dict(d.to_dict()) rebuilds the same distribution."""
        out: dict[str, Any] = {"kind": self.kind}
        for name in self._fields + self._optional:
            value = getattr(self, name)
            if value is not None:
                out[name] = list(value) if isinstance(value, (list, tuple)) else value
        return out

    def __repr__(self) -> str:
        args = ", ".join(f"{k}={v!r}" for k, v in self.to_dict().items() if k != "kind")
        return f"{type(self).__name__}({args})"

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Distribution) and self.to_dict() == other.to_dict()


class NormalTruncated(Distribution):
    """Normal distribution of diameters N(mean_m, std_m) restricted to [min_m, max_m]."""

    kind = "normal"
    _fields = ("mean_m", "std_m", "min_m", "max_m")

    def __init__(self, *, mean_m: float, std_m: float, min_m: float, max_m: float) -> None:
        super().__init__()
        self.mean_m, self.std_m, self.min_m, self.max_m = float(mean_m), float(std_m), float(min_m), float(max_m)
        self._core = _core.ParticleSizeDistribution.normal_truncated(self.mean_m, self.std_m, self.min_m, self.max_m)


class Uniform(Distribution):
    """Diameters uniform on [min_m, max_m)."""

    kind = "uniform"
    _fields = ("min_m", "max_m")

    def __init__(self, *, min_m: float, max_m: float) -> None:
        super().__init__()
        self.min_m, self.max_m = float(min_m), float(max_m)
        self._core = _core.ParticleSizeDistribution.uniform(self.min_m, self.max_m)


class Lognormal(Distribution):
    """ln d normal with median median_m and geometric standard deviation geometric_std (> 1), in [min_m, max_m]."""

    kind = "lognormal"
    _fields = ("median_m", "geometric_std", "min_m", "max_m")

    def __init__(self, *, median_m: float, geometric_std: float, min_m: float, max_m: float) -> None:
        super().__init__()
        self.median_m, self.geometric_std = float(median_m), float(geometric_std)
        self.min_m, self.max_m = float(min_m), float(max_m)
        self._core = _core.ParticleSizeDistribution.lognormal(self.median_m, self.geometric_std, self.min_m,
                                                              self.max_m)


class Multimodal(Distribution):
    """Modes of diameters diameters_m with MASS fractions mass_fractions (normalised, need not sum to 1).

    relative_std: None (every grain of mode k has exactly d_k), one number for all modes, or one per mode: s in
    (0, 0.3] makes mode k a normal of standard deviation s * d_k truncated to d_k * [1 - 3s, 1 + 3s] (a broad
    fraction; the paper found broad fractions pack better than nearly discrete ones).
    """

    kind = "multimodal"
    _fields = ("diameters_m", "mass_fractions")
    _optional = ("relative_std",)

    def __init__(self, *, diameters_m: Sequence[float], mass_fractions: Sequence[float],
                 relative_std: float | Sequence[float] | None = None) -> None:
        super().__init__()
        self.diameters_m = _float_list("diameters_m", diameters_m)
        self.mass_fractions_given = _float_list("mass_fractions", mass_fractions)
        if relative_std is None:
            self.relative_std: list[float] | None = None
        elif isinstance(relative_std, (int, float, np.floating, np.integer)):
            self.relative_std = [float(relative_std)] * len(self.diameters_m)
        else:
            self.relative_std = _float_list("relative_std", relative_std)
        self._core = _core.ParticleSizeDistribution.multimodal(self.diameters_m, self.mass_fractions_given,
                                                               self.relative_std or [])

    def class_distribution(self, k: int) -> "Multimodal":
        """Mode k alone (its diameter and spread)."""
        if isinstance(k, bool) or not isinstance(k, (int, np.integer)) or not 0 <= k < len(self.diameters_m):
            raise ValueError(f"class = {k!r}; allowed: a mode index in [0, {len(self.diameters_m)})")
        spread = None if self.relative_std is None else [self.relative_std[k]]
        return Multimodal(diameters_m=[self.diameters_m[k]], mass_fractions=[1.0], relative_std=spread)

    def to_dict(self) -> dict[str, Any]:
        out: dict[str, Any] = {"kind": self.kind, "diameters_m": list(self.diameters_m),
                               "mass_fractions": list(self.mass_fractions_given)}
        if self.relative_std is not None:
            out["relative_std"] = list(self.relative_std)
        return out


class SieveTable(Distribution):
    """Sieve classes [edges_m[k], edges_m[k+1]) with MASS fractions; number density uniform in d inside a class."""

    kind = "sieve"
    _fields = ("edges_m", "mass_fractions")

    def __init__(self, *, edges_m: Sequence[float], mass_fractions: Sequence[float]) -> None:
        super().__init__()
        self.edges_m = _float_list("edges_m", edges_m)
        self.mass_fractions_given = _float_list("mass_fractions", mass_fractions)
        self._core = _core.ParticleSizeDistribution.sieve(self.edges_m, self.mass_fractions_given)

    def class_distribution(self, k: int) -> "SieveTable":
        """Sieve class k alone: [edges_m[k], edges_m[k+1])."""
        if isinstance(k, bool) or not isinstance(k, (int, np.integer)) or not 0 <= k < len(self.edges_m) - 1:
            raise ValueError(f"class = {k!r}; allowed: a class index in [0, {len(self.edges_m) - 1})")
        return SieveTable(edges_m=self.edges_m[k:k + 2], mass_fractions=[1.0])

    def to_dict(self) -> dict[str, Any]:
        return {"kind": self.kind, "edges_m": list(self.edges_m), "mass_fractions": list(self.mass_fractions_given)}


_KINDS: dict[str, type[Distribution]] = {
    "normal": NormalTruncated,
    "uniform": Uniform,
    "lognormal": Lognormal,
    "multimodal": Multimodal,
    "sieve": SieveTable,
}


def from_dict(d: Mapping[str, Any]) -> Distribution:
    """Build a distribution from {"kind": "normal"|"uniform"|"lognormal"|"multimodal"|"sieve", ...fields}.

    An unknown kind, an unknown field or a missing field raises ValueError naming it.
    """
    if not isinstance(d, Mapping):
        raise ValueError(f"psd = {d!r}; allowed: a mapping with a 'kind' key")
    if "kind" not in d:
        raise ValueError(f"psd: missing field 'kind'; allowed kinds: {', '.join(_KINDS)}")
    kind = d["kind"]
    if kind not in _KINDS:
        raise ValueError(f"psd kind = {kind!r}; allowed: {', '.join(_KINDS)}")
    cls = _KINDS[kind]
    fields = {k: v for k, v in d.items() if k != "kind"}
    allowed = cls._fields + cls._optional
    for name in fields:
        if name not in allowed:
            raise ValueError(f"psd kind {kind!r}: unknown field {name!r}; allowed: {', '.join(allowed)}")
    for name in cls._fields:
        if name not in fields:
            raise ValueError(f"psd kind {kind!r}: missing field {name!r}; required: {', '.join(cls._fields)}")
    return cls(**fields)
