"""The ROS overhead benchmark's figure: every run's step rate in run order, and the node / bare ratio per batch."""
from __future__ import annotations

import pathlib
import textwrap
from typing import Any, Dict, List

TARGET_RATIO = 0.9  # issue 7: the node reaches >= 90 % of the bare engine's step rate


def _plt() -> Any:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def rates_png(runs: List[Dict[str, Any]], summary: Dict[str, Any], title: str, path: pathlib.Path) -> pathlib.Path:
    """runs: {"side": "bare"|"node", "batch_steps", "steps_per_s", "round"} in run order; summary: summarise()'s."""
    plt = _plt()
    fig, (ax, ax2) = plt.subplots(1, 2, figsize=(12, 5), width_ratios=(3, 2))
    for i, run in enumerate(runs):
        node = run["side"] == "node"
        ax.bar(i, run["steps_per_s"], color="tab:orange" if node else "tab:blue")
        ax.text(i, run["steps_per_s"], "node\n" + str(run["batch_steps"]) if node else "bare", ha="center",
                va="bottom", fontsize=7)
    ax.set_xticks(range(len(runs)), [str(i + 1) for i in range(len(runs))])
    ax.set_xlabel("run (in the order run)")
    ax.set_ylabel("engine steps per wall second")
    ax.set_title("step rate of every run (blue: bare engine, orange: node)", fontsize=9)
    batches = sorted(summary["node"], key=int)
    kinds = [("ratio", "median node / median bare", "tab:orange"),
             ("paired_ratio_median", "median of per-round node / bare", "tab:red"),
             ("engine_time_share_median", "node's engine time share", "tab:green")]
    width = 0.8 / len(kinds)
    for k, (key, label, color) in enumerate(kinds):
        xs = [j + (k - 1) * width for j in range(len(batches))]
        ys = [summary["node"][b][key] if summary["node"][b][key] is not None else 0.0 for b in batches]
        ax2.bar(xs, ys, width, color=color, label=label)
        for x, y in zip(xs, ys, strict=True):
            ax2.text(x, y, f"{y:.0%}", ha="center", va="bottom", fontsize=7)
        if key == "paired_ratio_median":
            for x, b in zip(xs, batches, strict=True):
                pts = summary["node"][b]["paired_ratios"]
                ax2.plot([x] * len(pts), pts, "k.", ms=4)
    ax2.axhline(TARGET_RATIO, color="tab:red", ls="--", lw=1, label=f"target {TARGET_RATIO:.0%}")
    ax2.axhline(1.0, color="0.5", ls=":")
    ax2.set_xticks(range(len(batches)), batches)
    ax2.set_xlabel("node parameter batch_steps (dots: the rounds)")
    ax2.set_ylabel("node rate relative to the bare engine")
    ax2.set_ylim(0.0, 1.35)
    ax2.legend(fontsize=7, loc="lower right")
    fig.suptitle(textwrap.fill(title, 140), fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
