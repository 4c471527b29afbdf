"""The hourglass checks of the validation suite, as plain functions of run summaries (series.run_series or
series.load_summaries): each returns CheckResult(name, measured, expected, tolerance, source, passed, plot_path)
and writes its plot.

    results = beverloo_checks(summaries, out_dir) + [steady_flow_check(summaries, out_dir),
                                                      clogging_check(summaries, out_dir)]
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Dict, List, Optional, Sequence

import numpy as np

from vtap_hourglass.beverloo import BeverlooFit, beverloo_rate_kgps, fit_beverloo
from vtap_hourglass.series import ClogStat, clog_stats, steady_rate_of

BEVERLOO_SOURCE = ("Beverloo, Leniger & van de Velde 1961, Chem. Eng. Sci. 15, 260; ranges as in Nedderman 1992, "
                   "Statics and Kinematics of Granular Materials, ch. 10")
C_RANGE = (0.5, 0.7)
K_RANGE = (1.0, 3.0)
BEVERLOO_MIN_RATIO = 4.0   # narrower orifices flow intermittently (clog and resume), not in the Beverloo regime
STEADY_MIN_RATIO = 5.0     # the condition: steadiness is claimed for D0/d > 5
# The steady window is cut into 4 equal-time parts; each holds >= ~300 grains in the scaled runs, so a part's rate
# fluctuates by ~1/sqrt(300) ~ 6 % from the granularity of the count alone: 10 % is the tolerance on the worst part.
STEADY_TOLERANCE = 0.10
STEADY_SOURCE = ("Janssen 1895 (pressure at the orifice saturates once the bed is deeper than ~ the silo diameter), "
                 "so W does not depend on the fill height; Nedderman 1992 ch. 10")
CLOG_SPLIT_RATIO = 5.0
CLOG_SOURCE = ("Zuriguel et al. 2005, Phys. Rev. E 71, 051303 (3-D silo of spheres: the mean avalanche size "
               "diverges near D0/d = 4.9; clogging becomes rare above)")


@dataclass(frozen=True)
class CheckResult:
    name: str
    measured: float
    expected: str
    tolerance: str
    source: str
    passed: bool
    plot_path: Optional[str]


def _plt() -> Any:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def beverloo_points(summaries: Sequence[Dict[str, Any]],
                    min_ratio: float = BEVERLOO_MIN_RATIO) -> Dict[str, np.ndarray]:
    """D0, W, rho_b, d of the runs with a steady fit at D0/d >= min_ratio."""
    rows = []
    for s in summaries:
        fit = steady_rate_of(s)
        if fit is None or s["orifice_to_grain_ratio"] < min_ratio - 1e-9:
            continue
        rows.append((s["orifice_diameter_m"], fit["rate_kgps"], s["bulk_density_kgpm3"],
                     s["mean_grain_diameter_m"]))
    a = np.asarray(rows, dtype=float).reshape(-1, 4)
    return {"orifice_diameter_m": a[:, 0], "rate_kgps": a[:, 1], "bulk_density_kgpm3": a[:, 2],
            "grain_diameter_m": a[:, 3]}


def beverloo_checks(summaries: Sequence[Dict[str, Any]], out_dir: Path, gravity_mps2: float = 9.81,
                    min_ratio: float = BEVERLOO_MIN_RATIO) -> List[CheckResult]:
    """Fit C and k over the sweep; two results (C in 0.5-0.7, k in 1-3) sharing the plot beverloo.png."""
    pts = beverloo_points(summaries, min_ratio)
    plot = Path(out_dir) / "beverloo.png"
    try:
        d = float(np.mean(pts["grain_diameter_m"])) if pts["rate_kgps"].size else float("nan")
        fit: Optional[BeverlooFit] = fit_beverloo(pts["orifice_diameter_m"], pts["rate_kgps"], d,
                                                  pts["bulk_density_kgpm3"], gravity_mps2)
    except ValueError as exc:
        fit, why = None, str(exc)
    plot_path = _plot_beverloo(pts, fit, plot, gravity_mps2) if pts["rate_kgps"].size else None
    if fit is None:
        return [CheckResult("hourglass: Beverloo C", math.nan, f"{C_RANGE[0]}-{C_RANGE[1]}", "range",
                            BEVERLOO_SOURCE, False, plot_path),
                CheckResult("hourglass: Beverloo k", math.nan, f"{K_RANGE[0]}-{K_RANGE[1]}", f"range (no fit: {why})",
                            BEVERLOO_SOURCE, False, plot_path)]
    note = f"fit over {fit.points} runs, D0/d >= {min_ratio:g}, R^2 = {fit.r_squared:.4f}"
    return [CheckResult("hourglass: Beverloo C", fit.c, f"{C_RANGE[0]}-{C_RANGE[1]}",
                        f"range (fit +/- {fit.c_stderr:.2g}; {note})", BEVERLOO_SOURCE,
                        C_RANGE[0] <= fit.c <= C_RANGE[1], plot_path),
            CheckResult("hourglass: Beverloo k", fit.k, f"{K_RANGE[0]}-{K_RANGE[1]}",
                        f"range (fit +/- {fit.k_stderr:.2g}; {note})", BEVERLOO_SOURCE,
                        K_RANGE[0] <= fit.k <= K_RANGE[1], plot_path)]


def _plot_beverloo(pts: Dict[str, np.ndarray], fit: Optional[BeverlooFit], path: Path, g: float) -> str:
    plt = _plt()
    d = float(np.mean(pts["grain_diameter_m"]))
    rho = float(np.mean(pts["bulk_density_kgpm3"]))
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(10, 4))
    x = pts["orifice_diameter_m"] / d
    a1.plot(x, pts["rate_kgps"] * 1e3, "o", label="vtap (steady rate)")
    a2.plot(pts["orifice_diameter_m"] * 1e3, (pts["rate_kgps"] / pts["bulk_density_kgpm3"]) ** 0.4, "o")
    if fit is not None:
        xs = np.linspace(max(fit.k, 0.0) + 0.01, max(x.max(), 1.0) * 1.05, 200)
        a1.plot(xs, [fit.rate_kgps(r * d, d, rho, g) * 1e3 for r in xs], "k-",
                label=f"Beverloo fit C = {fit.c:.3f}, k = {fit.k:.2f}")
        ref = [1e3 * beverloo_rate_kgps(r * d, d, 0.58, 1.5, rho, g) for r in xs]
        a1.plot(xs, ref, ":", color="0.5", label="C = 0.58, k = 1.5 (typical)")
        d0 = np.linspace(0, pts["orifice_diameter_m"].max() * 1.05, 50)
        a = (fit.c * math.sqrt(g)) ** 0.4
        a2.plot(d0 * 1e3, a * (d0 - fit.k * d), "k-")
    a1.set_xlabel("D0 / d")
    a1.set_ylabel("W (g/s)")
    a1.legend(fontsize=8)
    a1.grid(alpha=0.3)
    a2.set_xlabel("D0 (mm)")
    a2.set_ylabel("(W / rho_b)^(2/5)  ((m^3/s)^(2/5))")
    a2.set_title("linearised: the intercept gives k d", fontsize=9)
    a2.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return str(path)


def steady_flow_check(summaries: Sequence[Dict[str, Any]], out_dir: Path, min_ratio: float = STEADY_MIN_RATIO,
                      tolerance: float = STEADY_TOLERANCE) -> CheckResult:
    """Worst relative deviation of a part of the steady window from the window's rate, over the runs with
    D0/d > min_ratio whose window completed (the fill height fell through the whole window)."""
    rows = []
    for s in summaries:
        fit = steady_rate_of(s)
        if fit is None or not fit["complete"] or not s["orifice_to_grain_ratio"] > min_ratio + 1e-6:
            continue
        rows.append((s, fit))
    plot = Path(out_dir) / "steady_flow.png"
    if not rows:
        return CheckResult("hourglass: steady flow while the fill height falls", math.nan, "0",
                           f"<= {tolerance:g} (no run with D0/d > {min_ratio:g} and a complete window)",
                           STEADY_SOURCE, False, None)
    plt = _plt()
    fig, ax = plt.subplots(figsize=(6.5, 4))
    worst = 0.0
    for s, fit in rows:
        parts = np.asarray(fit["part_rates_kgps"]) / fit["rate_kgps"]
        levels = np.linspace(fit["level_start_m"], fit["level_end_m"], parts.size + 1)
        mid = 0.5 * (levels[1:] + levels[:-1]) / s["cylinder_diameter_m"]
        ax.plot(mid, parts, "o-", label=f"D0/d = {s['orifice_to_grain_ratio']:.3g} (seed {s['seed']})")
        worst = max(worst, float(fit["max_relative_deviation"]))
    ax.axhspan(1 - tolerance, 1 + tolerance, color="tab:green", alpha=0.12, label=f"+/- {100 * tolerance:g} %")
    ax.set_xlabel("fill level above the orifice / cylinder diameter (mid-part)")
    ax.set_ylabel("part rate / window rate")
    ax.invert_xaxis()
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(plot, dpi=110)
    plt.close(fig)
    levels = [f"{f['level_start_m'] * 1e3:.0f}->{f['level_end_m'] * 1e3:.0f} mm" for _, f in rows]
    return CheckResult("hourglass: steady flow while the fill height falls", worst, "0",
                       f"<= {tolerance:g} (worst of 4 equal-time parts vs the window's W; {len(rows)} runs, fill "
                       f"levels {', '.join(levels)})", STEADY_SOURCE, worst <= tolerance, str(plot))


def clogging_check(summaries: Sequence[Dict[str, Any]], out_dir: Path,
                   split_ratio: float = CLOG_SPLIT_RATIO) -> CheckResult:
    """Clogging probability rises sharply below D0/d ~ 5: the pooled probability below split_ratio must exceed the
    pooled probability at or above it, with disjoint 95 % Wilson intervals. measured = p(below) - p(above)."""
    stats = clog_stats(summaries)
    plot = Path(out_dir) / "clogging.png"
    plt = _plt()
    fig, ax = plt.subplots(figsize=(6.5, 4))
    xs = [c.orifice_to_grain_ratio for c in stats]
    ps = [c.probability for c in stats]
    err = [[max(c.probability - c.low, 0.0) for c in stats],  # rounding may put p a hair outside its interval
           [max(c.high - c.probability, 0.0) for c in stats]]
    ax.errorbar(xs, ps, yerr=err, fmt="o-", capsize=4, label="clogged runs / runs (95 % Wilson)")
    for c in stats:
        ax.annotate(f"{c.clogged}/{c.runs}", (c.orifice_to_grain_ratio, c.probability), textcoords="offset points",
                    xytext=(5, 5), fontsize=8)
    ax.axvline(split_ratio, color="0.5", ls=":")
    ax.set_xlabel("D0 / d")
    ax.set_ylabel("clogging probability")
    ax.set_ylim(-0.05, 1.05)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(plot, dpi=110)
    plt.close(fig)
    split = clog_split(summaries, split_ratio)
    if split is None:
        return CheckResult("hourglass: clogging rises below D0/d ~ 5", math.nan, "> 0 with disjoint intervals",
                           f"95 % Wilson (needs runs on both sides of D0/d = {split_ratio:g})", CLOG_SOURCE, False,
                           str(plot))
    return CheckResult("hourglass: clogging rises below D0/d ~ 5", split.difference, "> 0 with disjoint intervals",
                       split.text(), CLOG_SOURCE, split.gap > 0, str(plot))


@dataclass(frozen=True)
class ClogSplit:
    """The runs pooled below a D0/d and at or above it: clogged / runs and the 95 % Wilson interval of each side
    (each a ClogStat whose orifice_to_grain_ratio is its side's narrowest)."""

    split_ratio: float
    below: ClogStat
    above: ClogStat

    @property
    def difference(self) -> float:
        """p(below) - p(at or above)."""
        return self.below.probability - self.above.probability

    @property
    def gap(self) -> float:
        """The low end of the interval below minus the high end of the one above: > 0 when they are disjoint."""
        return self.below.low - self.above.high

    def text(self) -> str:
        b, a = self.below, self.above
        return (f"95 % Wilson: below {self.split_ratio:g}: {b.clogged}/{b.runs} [{b.low:.2f}, {b.high:.2f}], at or "
                f"above: {a.clogged}/{a.runs} [{a.low:.2f}, {a.high:.2f}]")


def clog_split(summaries: Sequence[Dict[str, Any]], split_ratio: float = CLOG_SPLIT_RATIO) -> Optional[ClogSplit]:
    """The runs pooled on either side of split_ratio (None without runs on both sides)."""
    from vtap_hourglass.statistics import wilson_interval

    stats = clog_stats(summaries)
    sides = ([c for c in stats if c.orifice_to_grain_ratio < split_ratio - 1e-6],
             [c for c in stats if c.orifice_to_grain_ratio >= split_ratio - 1e-6])
    if not all(sides):
        return None
    pooled = []
    for side in sides:
        k, n = sum(c.clogged for c in side), sum(c.runs for c in side)
        pooled.append(ClogStat(side[0].orifice_to_grain_ratio, n, k, *wilson_interval(k, n)))
    return ClogSplit(split_ratio, *pooled)
