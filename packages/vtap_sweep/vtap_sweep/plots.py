"""The plots a sweep's shape calls for, written to <out>/plots/:

- a blend parameter (mass fractions of three components): tapped density over the ternary diagram, and the Hausner
  ratio per blend, one panel / series per value of the other parameters (broad vs narrow fractions);
- hourglass points: clogging probability vs D0/d with 95 % Wilson intervals;
- a numeric parameter (a drop height, a diameter): tapped density vs it, mean and standard deviation over seeds.

The paper's blends, 70:20:10 (its optimum) and 58:28:14 (Farris's theory), are marked where they lie on a diagram.
"""
from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any, Dict, List, Optional, Sequence

from vtap_sweep.aggregate import Setting

MARKED_BLENDS = {"70:20:10 (paper)": (0.7, 0.2, 0.1), "58:28:14 (Farris)": (0.58, 0.28, 0.14)}
SQRT3_2 = math.sqrt(3.0) / 2.0
ALL = "all points"
MAX_SERIES = 8   # lines in one density-vs-parameter plot; more would be unreadable


def _plt() -> Any:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def is_blend(value: Any) -> bool:
    return (isinstance(value, (list, tuple)) and len(value) == 3 and all(isinstance(v, (int, float)) for v in value)
            and abs(sum(value) - 1.0) < 1e-6)


def is_number(value: Any) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def blend_label(value: Sequence[float]) -> str:
    return ":".join(f"{100 * v:.0f}" for v in value)


def ternary_xy(fractions: Sequence[float]) -> tuple[float, float]:
    """Coarse at (0, 0), medium at (1, 0), fine at the apex."""
    _, b, c = fractions
    return b + 0.5 * c, SQRT3_2 * c


def _other_label(changes: Dict[str, Any], skip: str) -> str:
    parts = [f"{path.split('.')[-1]} = {json.dumps(v) if isinstance(v, (list, dict)) else v}"
             for path, v in changes.items() if path != skip]
    return ", ".join(parts) or ALL


def _split_by_others(groups: Sequence[Setting], path: str) -> Dict[str, List[Setting]]:
    out: Dict[str, List[Setting]] = {}
    for g in groups:
        out.setdefault(_other_label(g.changes, path), []).append(g)
    return out


def _triangle(ax: Any, labels: Sequence[str], corners: bool = True) -> None:
    ax.plot([0, 1, 0.5, 0], [0, 0, SQRT3_2, 0], color="k", lw=1)
    for k in range(1, 10):
        f = k / 10
        for a, b in (((f, 0, 1 - f), (f, 1 - f, 0)), ((0, f, 1 - f), (1 - f, f, 0)), ((0, 1 - f, f), (1 - f, 0, f))):
            (x0, y0), (x1, y1) = ternary_xy(a), ternary_xy(b)
            ax.plot([x0, x1], [y0, y1], color="0.85", lw=0.5, zorder=0)
    for k in range(1, 10):  # scale: the fine fraction along the left edge, the medium along the bottom
        ax.text(*ternary_xy((1 - k / 10, 0, k / 10)), f"{10 * k}%", fontsize=6, color="0.5", ha="right",
                va="center", clip_on=True)
        ax.text(*ternary_xy((1 - k / 10, k / 10, 0)), f"{10 * k}%", fontsize=6, color="0.5", ha="center",
                va="top", clip_on=True)
    if corners:
        ax.text(-0.03, -0.04, labels[0], ha="right", va="top")
        ax.text(1.03, -0.04, labels[1], ha="left", va="top")
        ax.text(0.5, SQRT3_2 + 0.03, labels[2], ha="center", va="bottom")
    ax.set_xlabel(f"mass %: {labels[1]} along the bottom, {labels[2]} up the left edge", fontsize=8)
    ax.set_aspect("equal")
    ax.set_xticks([])
    ax.set_yticks([])
    for spine in ax.spines.values():
        spine.set_visible(False)


def _zoom(ax: Any, xy: Sequence[tuple[float, float]], margin: float = 0.1) -> bool:
    """Show the part of the triangle the points occupy (a blend study covers a corner of it), the grid lines at
    10 % steps kept as the scale; the whole triangle when the points spread over most of it."""
    xs, ys = [p[0] for p in xy], [p[1] for p in xy]
    if max(xs) - min(xs) > 0.6 or max(ys) - min(ys) > 0.5:
        return False
    low_x, low_y = min(xs) - margin, min(ys) - margin
    ax.set_xlim(-0.05 if low_x < 0.15 else low_x, max(xs) + margin)   # near an edge: show the edge
    ax.set_ylim(-0.05 if low_y < 0.15 else low_y, max(ys) + margin)
    return True


def ternary_density(groups: Sequence[Setting], path: str, out: Path, labels: Sequence[str]) -> Optional[Path]:
    plt = _plt()
    panels = _split_by_others(groups, path)
    fig, axes = plt.subplots(1, len(panels), figsize=(5.2 * len(panels), 4.8), squeeze=False)
    means = [g.mean_std("tapped_density_kgpm3")[0] for g in groups]
    shown = [m for m in means if m is not None]
    if not shown:
        plt.close(fig)
        return None
    vmin, vmax = min(shown) / 1000, max(shown) / 1000
    for ax, (title, members) in zip(axes[0], panels.items(), strict=True):
        zoomed = _zoom(ax, [ternary_xy(g.changes[path]) for g in members] +
                       [ternary_xy(b) for b in MARKED_BLENDS.values()])
        _triangle(ax, labels, corners=not zoomed)
        xs, ys, cs = [], [], []
        for g in members:
            m = g.mean_std("tapped_density_kgpm3")[0]
            x, y = ternary_xy(g.changes[path])
            if m is None:
                ax.plot(x, y, "x", color="0.5")  # no report (the run failed or poured only)
                continue
            xs.append(x)
            ys.append(y)
            cs.append(m / 1000)
        sc = ax.scatter(xs, ys, c=cs, s=140, cmap="viridis", vmin=vmin, vmax=max(vmax, vmin + 1e-9),
                        edgecolors="k", linewidths=0.5, zorder=3)
        best = max(members, key=lambda g: g.mean_std("tapped_density_kgpm3")[0] or -1.0)
        if best.mean_std("tapped_density_kgpm3")[0] is not None:
            bx, by = ternary_xy(best.changes[path])
            ax.scatter([bx], [by], s=320, facecolors="none", edgecolors="red", linewidths=1.5, zorder=4)
        marked = {blend_label(b): name for name, b in MARKED_BLENDS.items()}
        for g in members:
            x, y = ternary_xy(g.changes[path])
            label = blend_label(g.changes[path])
            ax.annotate(marked.get(label, label), (x, y), xytext=(0, 9), textcoords="offset points", fontsize=7,
                        ha="center", color="red" if label in marked else "k")
        for name, blend in MARKED_BLENDS.items():  # where the paper's blends lie, swept or not
            x, y = ternary_xy(blend)
            ax.plot(x, y, "+", color="red", ms=10, zorder=5)
            if not any(blend_label(g.changes[path]) == blend_label(blend) for g in members):
                ax.annotate(name, (x, y), xytext=(0, -14), textcoords="offset points", fontsize=7, ha="center",
                            color="red")
        ax.set_title(title, fontsize=10, pad=18)
        fig.colorbar(sc, ax=ax, shrink=0.7, label="tapped density, g/mL (mean over seeds)")
    fig.suptitle("Tapped density over the blend (red ring: highest)")
    fig.tight_layout()
    path_out = out / "ternary_tapped_density.png"
    fig.savefig(path_out, dpi=110)
    plt.close(fig)
    return path_out


def hausner_vs_blend(groups: Sequence[Setting], path: str, out: Path) -> Optional[Path]:
    plt = _plt()
    blends = sorted({tuple(g.changes[path]) for g in groups}, key=lambda b: (-b[0], -b[1]))
    if not any(g.values("hausner_ratio") for g in groups):
        return None
    fig, ax = plt.subplots(figsize=(max(6.0, 0.7 * len(blends) + 2), 4.2))
    series = _split_by_others(groups, path)
    width = 0.6 / max(1, len(series))
    for k, (label, members) in enumerate(series.items()):
        offset = (k - (len(series) - 1) / 2) * width
        for g in members:
            x = blends.index(tuple(g.changes[path])) + offset
            vals = g.values("hausner_ratio")
            ax.plot([x] * len(vals), vals, "o", ms=4, alpha=0.5, color=f"C{k}")
            m, s, n = g.mean_std("hausner_ratio")
            if m is not None:
                ax.errorbar([x], [m], yerr=[s], fmt="s", color=f"C{k}", capsize=3,
                            label=label if g is members[0] else None)
    ax.set_xticks(range(len(blends)), [blend_label(b) for b in blends], rotation=45, ha="right")
    ax.set_xlabel("blend, mass % coarse:medium:fine")
    ax.set_ylabel("Hausner ratio (tapped / bulk density)")
    ax.axhspan(1.0, 1.11, color="green", alpha=0.06, label="USP <1174> excellent flow (<= 1.11)")
    return _save(fig, ax, "Hausner ratio per blend (dots: seeds; squares: mean +/- sd)", out / "hausner_vs_blend.png")


def clogging_vs_orifice(groups: Sequence[Setting], out: Path) -> Optional[Path]:
    plt = _plt()
    hg = [g for g in groups if g.kind == "hourglass"]
    if not hg:
        return None
    fig, ax = plt.subplots(figsize=(6.0, 4.2))
    for k, (label, members) in enumerate(_split_by_others(hg, "hourglass.orifice_sweep").items()):
        members = sorted(members, key=lambda g: g.orifice_to_grain_ratio())
        x = [g.orifice_to_grain_ratio() for g in members]
        stats = [g.clogging() for g in members]
        p = [c / n for c, n, _, _ in stats]
        err = [[pi - st[2] for pi, st in zip(p, stats, strict=True)],
               [st[3] - pi for pi, st in zip(p, stats, strict=True)]]
        ax.errorbar(x, p, yerr=err, fmt="o-", capsize=4, color=f"C{k}", label=label)
        for xi, pi, (c, n, _, _) in zip(x, p, stats, strict=True):
            ax.annotate(f"{c}/{n}", (xi, pi), xytext=(5, 5), textcoords="offset points", fontsize=8)
    ax.axvline(4.9, color="0.5", ls=":", label="D0/d = 4.9 (Zuriguel et al. 2005)")
    ax.set_xlabel("orifice / mean grain diameter D0/d")
    ax.set_ylabel("clogging probability")
    ax.set_ylim(-0.05, 1.05)
    return _save(fig, ax, "Clogging probability over seeds (95 % Wilson intervals)", out / "clogging_vs_orifice.png")


def _save(fig: Any, ax: Any, title: str, path: Path) -> Path:
    ax.legend(fontsize=8)
    ax.set_title(title)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    _plt().close(fig)
    return path


def _axis_label(path: str) -> str:
    if path.endswith("amplitude_m"):
        return "drop height (tap amplitude), mm"
    return path


def density_vs(groups: Sequence[Setting], path: str, out: Path) -> Optional[Path]:
    plt = _plt()
    if not any(g.values("tapped_density_kgpm3") for g in groups):
        return None
    scale = 1e3 if path.endswith("_m") else 1.0   # metres shown in mm
    fig, ax = plt.subplots(figsize=(6.0, 4.2))
    for k, (label, members) in enumerate(_split_by_others(groups, path).items()):
        members = sorted(members, key=lambda g: g.changes[path])
        pts = [(g.changes[path] * scale, *g.mean_std("tapped_density_kgpm3")[:2]) for g in members]
        pts = [p for p in pts if p[1] is not None]
        suffix = "" if label == ALL else f", {label}"
        ax.errorbar([p[0] for p in pts], [p[1] / 1000 for p in pts], yerr=[p[2] / 1000 for p in pts], fmt="o-",
                    capsize=3, color=f"C{k}", label=f"tapped{suffix}")
        bulk = [(g.changes[path] * scale, g.mean_std("bulk_density_kgpm3")[0]) for g in members]
        bulk = [b for b in bulk if b[1] is not None]
        ax.plot([b[0] for b in bulk], [b[1] / 1000 for b in bulk], "s--", color=f"C{k}", alpha=0.5, ms=4,
                label=f"bulk (poured){suffix}")
    name = path.split(".")[-1]
    ax.set_xlabel(_axis_label(path) if scale == 1.0 or path.endswith("amplitude_m") else f"{path} (mm)")
    ax.set_ylabel("density, g/mL (mean +/- sd over seeds)")
    return _save(fig, ax, f"Tapped density vs {'drop height' if path.endswith('amplitude_m') else name}",
                 out / f"density_vs_{name}.png")


def write_plots(groups: Sequence[Setting], out_dir: Path, blend_labels: Sequence[str] = ("coarse", "medium", "fine")
                ) -> List[Path]:
    """Every plot the sweep's parameters call for; returns the files written."""
    out = Path(out_dir) / "plots"
    out.mkdir(parents=True, exist_ok=True)
    written: List[Optional[Path]] = []
    if not groups:
        return []
    paths = list(groups[0].changes)
    tap = [g for g in groups if g.kind != "hourglass"]
    for path in paths:
        values = [g.changes[path] for g in tap]
        if values and all(is_blend(v) for v in values):
            written += [ternary_density(tap, path, out, blend_labels), hausner_vs_blend(tap, path, out)]
        elif values and all(is_number(v) for v in values) and len(set(values)) > 1 \
                and len(_split_by_others(tap, path)) <= MAX_SERIES:
            written.append(density_vs(tap, path, out))
    written.append(clogging_vs_orifice(groups, out))
    return [p for p in written if p is not None]
