"""The two classical compaction laws of a tapped granular bed, fitted to a tap curve rho(n) with scipy's curve_fit.

inverse-logarithmic (Knight, Fandrich, Lau, Jaeger & Nagel, Phys. Rev. E 51, 3957, 1995):
    rho(n) = rho_f - delta_rho / (1 + B ln(1 + n / tau))            rho(0) = rho_f - delta_rho
stretched exponential (Philippe & Bideau, Europhys. Lett. 60, 677, 2002):
    rho(n) = rho_inf - (rho_inf - rho_0) exp(-(n / tau)^beta)

n is the tap count [1]; rho is whatever the curve is in (apparent density [kg/m^3] or packing fraction [1]);
the density-like parameters carry that unit, B and beta are dimensionless, tau is in taps. Uncertainties are the
1-sigma standard errors sqrt(diag(pcov)) with the covariance scaled by the residual variance (absolute_sigma=False).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Callable, Dict, List, Sequence

import numpy as np


def inverse_log(n, rho_f, delta_rho, b, tau):
    return rho_f - delta_rho / (1.0 + b * np.log1p(np.asarray(n, dtype=np.float64) / tau))


def stretched_exp(n, rho_inf, rho_0, tau, beta):
    x = np.asarray(n, dtype=np.float64) / tau
    return rho_inf - (rho_inf - rho_0) * np.exp(-np.power(np.maximum(x, 0.0), beta))


@dataclass(frozen=True)
class Law:
    name: str
    title: str
    formula: str
    function: Callable
    parameters: Sequence[str]
    units: Sequence[str]   # "rho" = the curve's unit


LAWS: Dict[str, Law] = {
    "inverse_log": Law("inverse_log", "inverse-logarithmic (Knight et al. 1995)",
                       "rho(n) = rho_f - delta_rho / (1 + B ln(1 + n/tau))", inverse_log,
                       ("rho_f", "delta_rho", "B", "tau"), ("rho", "rho", "1", "taps")),
    "stretched_exp": Law("stretched_exp", "stretched exponential (Philippe & Bideau 2002)",
                         "rho(n) = rho_inf - (rho_inf - rho_0) exp(-(n/tau)^beta)", stretched_exp,
                         ("rho_inf", "rho_0", "tau", "beta"), ("rho", "rho", "taps", "1")),
}


@dataclass
class FitResult:
    law: str
    ok: bool
    message: str = ""
    values: Dict[str, float] = field(default_factory=dict)
    errors: Dict[str, float] = field(default_factory=dict)   # 1-sigma standard errors
    rmse: float = math.nan                                     # in the curve's unit

    def predict(self, n) -> np.ndarray:
        law = LAWS[self.law]
        return law.function(n, *(self.values[p] for p in law.parameters))

    def to_dict(self) -> dict:
        return {"law": self.law, "ok": self.ok, "message": self.message, "values": self.values,
                "errors": self.errors, "rmse": self.rmse}

    def describe(self, unit: str) -> List[str]:
        """One line per parameter, value +/- error with its unit."""
        law = LAWS[self.law]
        if not self.ok:
            return [f"{law.title}: no fit ({self.message})"]
        lines = [f"{law.title}: {law.formula}  (rmse {self.rmse:.4g} {unit})"]
        loose = [p for p in law.parameters if not self.errors[p] < abs(self.values[p])]
        if loose:
            lines.append(f"  poorly constrained ({', '.join(loose)}: error >= value); more taps pin it down")
        for p, u in zip(law.parameters, law.units, strict=True):
            u = unit if u == "rho" else u
            lines.append(f"  {p:10s} = {self.values[p]:.6g} +/- {self.errors[p]:.2g} {u}")
        return lines


def _guesses(law: str, n: np.ndarray, rho: np.ndarray):
    lo, hi = float(rho.min()), float(rho.max())
    span = max(hi - lo, 1e-9 * max(abs(hi), 1.0))
    n_half = float(n[np.argmax(rho >= lo + 0.5 * (rho[-1] - rho[0]))]) if rho[-1] > rho[0] else 1.0
    n_max = float(max(n.max(), 1.0))
    if law == "inverse_log":
        p0 = [hi + 0.2 * span, (hi + 0.2 * span) - float(rho[0]), 1.0, max(n_half, 1.0)]
        bounds = ([lo - 10 * span, 0.0, 1e-6, 1e-6], [hi + 100 * span, 200 * span, 1e4, 1e3 * n_max])
    else:
        p0 = [hi + 0.05 * span, float(rho[0]), max(n_half, 1.0), 0.6]
        bounds = ([lo - 10 * span, lo - 10 * span, 1e-6, 0.05], [hi + 100 * span, hi + 10 * span, 1e4 * n_max, 5.0])
    p0 = [min(max(v, b0 + 1e-12), b1 - 1e-12) for v, b0, b1 in zip(p0, bounds[0], bounds[1], strict=True)]
    return p0, bounds


def fit_law(law: str, taps: Sequence[float], rho: Sequence[float]) -> FitResult:
    """Least-squares fit of one law; ok=False (with the reason) instead of an exception when it cannot fit."""
    import warnings

    from scipy.optimize import OptimizeWarning, curve_fit

    if law not in LAWS:
        raise ValueError(f"law {law!r}: allowed {', '.join(LAWS)}")
    spec = LAWS[law]
    n = np.asarray(taps, dtype=np.float64)
    y = np.asarray(rho, dtype=np.float64)
    if n.shape != y.shape:
        raise ValueError(f"tap curve: {n.size} tap counts but {y.size} densities")
    good = np.isfinite(n) & np.isfinite(y)
    n, y = n[good], y[good]
    k = len(spec.parameters)
    if n.size < k + 1:
        return FitResult(law, False, f"{n.size} points; at least {k + 1} needed for {k} parameters")
    if float(np.ptp(y)) == 0.0:
        return FitResult(law, False, "the curve is flat (no compaction to fit)")
    p0, bounds = _guesses(law, n, y)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", OptimizeWarning)
            popt, pcov = curve_fit(spec.function, n, y, p0=p0, bounds=bounds, maxfev=20000)
    except (RuntimeError, ValueError) as exc:
        return FitResult(law, False, str(exc))
    resid = y - spec.function(n, *popt)
    errs = np.sqrt(np.clip(np.diag(pcov), 0.0, None)) if np.all(np.isfinite(pcov)) else np.full(k, np.inf)
    return FitResult(law, True, "", dict(zip(spec.parameters, map(float, popt), strict=True)),
                     dict(zip(spec.parameters, map(float, errs), strict=True)), float(np.sqrt(np.mean(resid ** 2))))


def fit_all(taps: Sequence[float], rho: Sequence[float]) -> Dict[str, FitResult]:
    return {name: fit_law(name, taps, rho) for name in LAWS}
