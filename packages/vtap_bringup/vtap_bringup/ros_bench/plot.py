"""The ROS overhead benchmark's figure: every run's step rate in run order, and the node / bare ratio per batch."""
from __future__ import annotations

import pathlib
from typing import Any, Dict, List

TARGET_RATIO = 0.9  # issue 7: the node reaches >= 90 % of the bare engine's step rate


def _plt() -> Any:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def rates_png(runs: List[Dict[str, Any]], ratios: Dict[int, float], title: str, path: pathlib.Path) -> pathlib.Path:
    """runs: {"side": "bare"|"node", "batch_steps", "steps_per_s"} in run order; ratios: batch_steps -> ratio."""
    plt = _plt()
    fig, (ax, ax2) = plt.subplots(1, 2, figsize=(11, 4.5), width_ratios=(3, 2))
    for i, run in enumerate(runs):
        node = run["side"] == "node"
        ax.bar(i, run["steps_per_s"], color="tab:orange" if node else "tab:blue")
        ax.text(i, run["steps_per_s"], "node\n" + str(run["batch_steps"]) if node else "bare", ha="center",
                va="bottom", fontsize=7)
    ax.set_xticks(range(len(runs)), [str(i + 1) for i in range(len(runs))])
    ax.set_xlabel("run (in the order run)")
    ax.set_ylabel("engine steps per wall second")
    ax.set_title("step rate of every run (blue: bare engine, orange: node)", fontsize=9)
    batches = sorted(ratios)
    ax2.bar([str(b) for b in batches], [ratios[b] for b in batches], color="tab:orange")
    ax2.axhline(TARGET_RATIO, color="tab:red", ls="--", label=f"target {TARGET_RATIO:.0%}")
    ax2.axhline(1.0, color="0.5", ls=":")
    for k, b in enumerate(batches):
        ax2.text(k, ratios[b], f"{ratios[b]:.1%}", ha="center", va="bottom", fontsize=8)
    ax2.set_xlabel("node parameter batch_steps")
    ax2.set_ylabel("median node rate / median bare rate")
    ax2.set_ylim(0.0, max(1.1, max(ratios.values(), default=1.0) + 0.1))
    ax2.legend(fontsize=8)
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
