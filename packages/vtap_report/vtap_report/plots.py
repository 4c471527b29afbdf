"""The report's PNG figures (matplotlib, Agg backend: no display needed). SI units on every axis (heights in mm,
densities in kg/m^3, solid fractions [1]).

    tap_curve_png(data, fits, path)       rho(n) with both compaction-law fits, and the bulk packing fraction
    layer_profiles_png(data, path)        solid fraction per layer vs height, before and after tapping
    segregation_png(data, path)           per-species height distributions before/after (only with > 1 species)
"""
from __future__ import annotations

import pathlib
from typing import Dict, Optional

import numpy as np

from vtap_report.compaction_laws import LAWS, FitResult
from vtap_report.run_data import Grains, RunData

_LAW_STYLE = {"inverse_log": ("tab:red", "-"), "stretched_exp": ("tab:green", "--")}


def _pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def tap_curve_png(data: RunData, fits: Dict[str, FitResult], path: pathlib.Path) -> pathlib.Path:
    plt = _pyplot()
    fig, (ax, ax2) = plt.subplots(2, 1, figsize=(8, 8), sharex=True, height_ratios=(3, 2))
    n = data.taps.astype(np.float64)
    ax.plot(n, data.density_kgpm3, "o", color="black", ms=4, label="simulation (apparent density)")
    grid = np.linspace(0.0, max(float(n.max()), 1.0), 400)
    for name, fit in fits.items():
        color, style = _LAW_STYLE.get(name, ("tab:blue", ":"))
        if fit.ok:
            law = LAWS[name]
            params = ", ".join(f"{p} = {fit.values[p]:.5g} ± {fit.errors[p]:.2g}" + (" kg/m³" if u == "rho" else "")
                               for p, u in zip(law.parameters, law.units, strict=True))
            ax.plot(grid, fit.predict(grid), style, color=color, lw=1.6,
                    label=f"{law.title}\n{law.formula}\n{params}")
    ax.set_ylabel("apparent density ρ [kg/m³]")
    ax.set_title(f"Tap curve — {data.name}")
    ax.grid(alpha=0.3)
    ax.legend(loc="best", fontsize=6.5, framealpha=0.85)
    ax2.plot(n, data.apparent_packing_fraction, "s-", color="tab:blue", ms=3, lw=1,
             label="apparent packing fraction (mass / solid density / read volume)")
    if data.bulk_packing_fraction is not None:
        ax2.plot(n, data.bulk_packing_fraction, "o--", color="tab:purple", ms=3, lw=1,
                 label="bulk packing fraction (exact, bulk region)")
    ax2.set_xlabel("taps n [1]")
    ax2.set_ylabel("packing fraction φ [1]")
    ax2.grid(alpha=0.3)
    ax2.legend(loc="lower right", fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def _stairs(ax, edges_m: np.ndarray, phi: np.ndarray, **kw) -> None:
    z_mm = np.repeat(edges_m * 1e3, 2)[1:-1]
    ax.plot(np.repeat(phi, 2), z_mm, **kw)


def layer_profiles_png(data: RunData, path: pathlib.Path) -> Optional[pathlib.Path]:
    if not data.profiles:
        return None
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(6, 7))
    first, last = data.profiles[0], data.profiles[-1]
    for p in data.profiles[1:-1]:
        _stairs(ax, p.edges_m, p.packing_fraction, color="0.8", lw=0.7)
    _stairs(ax, first.edges_m, first.packing_fraction, color="tab:orange", lw=2,
            label=f"before tapping (tap {first.tap_index})")
    if last is not first:
        _stairs(ax, last.edges_m, last.packing_fraction, color="tab:blue", lw=2,
                label=f"after tapping (tap {last.tap_index})")
    if len(data.profiles) > 2:
        ax.plot([], [], color="0.8", lw=0.7, label="readings in between")
    ax.set_xlabel("layer packing fraction φ [1]")
    ax.set_ylabel("height above the container base z [mm]")
    ax.set_title(f"Layer density profile — {data.name}")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def species_list(*grains: Optional[Grains]) -> list:
    return sorted({int(s) for g in grains if g is not None for s in np.unique(g.species)})


def segregation_png(data: RunData, path: pathlib.Path) -> Optional[pathlib.Path]:
    species = species_list(data.grains_before, data.grains_after)
    if len(species) < 2:
        return None
    plt = _pyplot()
    fig, axes = plt.subplots(1, 2, figsize=(10, 6), sharey=True)
    top = max(float(g.z_m.max()) for g in (data.grains_before, data.grains_after) if g is not None) * 1e3
    bins = np.linspace(0.0, top * 1.05, 16)
    for ax, grains, title in ((axes[0], data.grains_before, "before tapping"),
                              (axes[1], data.grains_after, "after tapping")):
        if grains is None:
            ax.set_title(f"{title}: no particle frame")
            continue
        for i, s in enumerate(species):
            z = grains.z_m[grains.species == s] * 1e3
            hist, _ = np.histogram(z, bins=bins)
            frac = hist / max(z.size, 1)
            ax.plot(frac, 0.5 * (bins[1:] + bins[:-1]), "-o", ms=3, color=f"C{i}",
                    label=f"species {s} (n = {z.size}, mean z = {z.mean():.2f} mm)")
        ax.set_title(title)
        ax.set_xlabel("fraction of the species' grains in each height slab [1]")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    axes[0].set_ylabel("grain centre height above the base z [mm]")
    fig.suptitle(f"Segregation by species — {data.name}")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path
