"""matplotlib on the Agg backend (no display needed), one figure per call."""
from __future__ import annotations

import pathlib


def figure(width_in: float = 6.4, height_in: float = 4.2):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(width_in, height_in), dpi=110)
    return fig, ax


def tap_axes(ax, ylabel: str, title: str, legend_size: float = 7) -> None:
    """Axes of a tap curve: taps on a log scale that still shows the poured bed at n = 0."""
    ax.set_xscale("symlog", linthresh=1.0)
    ax.set_xlabel("taps n")
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.legend(fontsize=legend_size, loc="lower right")


def save(fig, path: pathlib.Path) -> pathlib.Path:
    import matplotlib.pyplot as plt

    path.parent.mkdir(parents=True, exist_ok=True)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
    return path
