"""Per-setting figures over seeds: the points that differ only in their seed grouped together.

Tap tests: mean, standard deviation and count of the report's densities, Hausner ratio and packing fractions.
Hourglass runs: clogged runs out of runs with the 95 % Wilson interval of the clogging probability, and the mean
steady flow rate of the runs that had one.
"""
from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Dict, List, Optional, Sequence

TAP_FIGURES = ("tapped_density_kgpm3", "bulk_density_kgpm3", "hausner_ratio", "compressibility_index_percent",
               "tapped_packing_fraction", "bulk_packing_fraction")


@dataclass
class Setting:
    """One combination of the varied parameters, with the rows of its seeds."""

    changes: Dict[str, Any]
    rows: List[Dict[str, Any]] = field(default_factory=list)

    @property
    def kind(self) -> str:
        return self.rows[0].get("kind", "tap_test")

    @property
    def seeds(self) -> List[int]:
        return [r["seed"] for r in self.rows]

    def values(self, figure: str) -> List[float]:
        """A report figure over the seeds that reported it (a pour-only or failed tap program has none)."""
        out = []
        for r in self.rows:
            v = (r.get("report") or {}).get(figure)
            if isinstance(v, (int, float)) and math.isfinite(v):
                out.append(float(v))
        return out

    def mean_std(self, figure: str) -> tuple[Optional[float], Optional[float], int]:
        v = self.values(figure)
        if not v:
            return None, None, 0
        m = sum(v) / len(v)
        s = math.sqrt(sum((x - m) ** 2 for x in v) / (len(v) - 1)) if len(v) > 1 else 0.0
        return m, s, len(v)

    def clogging(self) -> tuple[int, int, float, float]:
        """(clogged, runs, Wilson low, Wilson high) of an hourglass setting."""
        from vtap_hourglass.statistics import wilson_interval

        flags = [bool(r["hourglass"]["clogged"]) for r in self.rows]
        low, high = wilson_interval(sum(flags), len(flags))
        return sum(flags), len(flags), low, high

    def orifice_to_grain_ratio(self) -> float:
        return float(self.rows[0]["hourglass"]["orifice_to_grain_ratio"])

    def mean_steady_rate_kgps(self) -> Optional[float]:
        rates = [r["hourglass"]["steady_rate_kgps"] for r in self.rows
                 if r["hourglass"].get("steady_rate_kgps") is not None]
        return sum(rates) / len(rates) if rates else None


def settings(rows: Sequence[Dict[str, Any]]) -> List[Setting]:
    """The rows grouped by their changes (everything but the seed), in first-seen order."""
    by: Dict[str, Setting] = {}
    for r in rows:
        key = json.dumps(r["changes"], sort_keys=True, default=str)
        by.setdefault(key, Setting(changes=r["changes"])).rows.append(r)
    return list(by.values())


def _cell(value: Any) -> Any:
    return json.dumps(value) if isinstance(value, (list, dict)) else value


def summary_rows(groups: Sequence[Setting]) -> List[Dict[str, Any]]:
    out = []
    for g in groups:
        row: Dict[str, Any] = {path: _cell(v) for path, v in g.changes.items()}
        row["seeds"] = len(g.rows)
        if g.kind == "hourglass":
            clogged, runs, low, high = g.clogging()
            row.update({"orifice_to_grain_ratio": g.orifice_to_grain_ratio(), "clogged": clogged, "runs": runs,
                        "clogging_probability": clogged / runs, "wilson95_low": low, "wilson95_high": high,
                        "mean_steady_rate_kgps": g.mean_steady_rate_kgps()})
        else:
            for figure in TAP_FIGURES:
                m, s, n = g.mean_std(figure)
                row[f"{figure}_mean"], row[f"{figure}_std"] = m, s
            row["reported"] = g.mean_std("tapped_density_kgpm3")[2]
        out.append(row)
    return out


def write_summary(groups: Sequence[Setting], out_dir: Path) -> Path:
    import csv

    rows = summary_rows(groups)
    columns: List[str] = []
    for r in rows:
        columns += [c for c in r if c not in columns]
    path = Path(out_dir) / "summary.csv"
    with path.open("w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=columns)
        w.writeheader()
        for r in rows:
            w.writerow({c: ("" if r.get(c) is None else r.get(c)) for c in columns})
    return path
