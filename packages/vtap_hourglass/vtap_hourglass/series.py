"""A series of runs: every orifice of the scenario's sweep (or its one orifice) times every seed, each written to
<out>/<point>/seed_<seed>/, then the table of all runs (runs.csv) and the clogging probability per orifice with its
Wilson interval (clogging.csv).

    points = run_series(scenario, seeds=5, out_dir=Path("out"), threads=0, progress=...)
"""
from __future__ import annotations

import csv
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable, Dict, List, Optional, Sequence

import yaml

from vtap_hourglass.analysis import summary
from vtap_hourglass.outputs import write_run, write_yaml
from vtap_hourglass.runner import run_hourglass
from vtap_hourglass.statistics import wilson_interval
from vtap_scenario.hourglass import HourglassScenario

RunProgress = Callable[[str, int, int, str, float, float], None]  # (point, run index, runs, phase, done, planned)


@dataclass(frozen=True)
class ClogStat:
    """Clogged runs out of runs at one orifice, with the 95 % Wilson interval of the probability."""

    orifice_to_grain_ratio: float
    runs: int
    clogged: int
    low: float
    high: float

    @property
    def probability(self) -> float:
        return self.clogged / self.runs


def run_series(scenario: HourglassScenario, seeds: int = 1, out_dir: Path = Path("."), threads: int = 0,
               progress: Optional[RunProgress] = None) -> List[Dict[str, Any]]:
    """Run every (orifice, seed); returns the run summaries (analysis.summary) in run order."""
    if isinstance(seeds, bool) or not isinstance(seeds, int) or seeds < 1:
        raise ValueError(f"seeds = {seeds!r}; allowed: an integer >= 1")
    out_dir = Path(out_dir)
    points = scenario.sweep_points()
    total = len(points) * seeds
    summaries: List[Dict[str, Any]] = []
    index = 0
    for point in points:
        for k in range(seeds):
            s = point.with_seed(point.seed + k)
            index += 1
            cb = None
            if progress is not None:
                def cb(phase: str, done: float, planned: float, _name: str = point.name or "", _i: int = index) -> None:
                    progress(_name, _i, total, phase, done, planned)
            run = run_hourglass(s, threads=threads, progress=cb)
            paths = write_run(run, out_dir / (point.name or "run") / f"seed_{s.seed}")
            entry = summary(run)
            entry["files"] = {k2: str(v) for k2, v in paths.items()}
            summaries.append(entry)
    write_series_tables(summaries, out_dir)
    return summaries


def ended_clogged(s: Dict[str, Any]) -> bool:
    """HourglassRun.clogged from a run summary: a lasting clog, or a detected clog not resumed at the end."""
    events = s["clog_events"]
    return bool(s["clogged"]) or (bool(events) and events[-1]["resumed_s"] is None)


def clog_stats(summaries: Sequence[Dict[str, Any]]) -> List[ClogStat]:
    """Per orifice (ascending D0/d), the runs that ended clogged."""
    by: Dict[float, List[bool]] = {}
    for s in summaries:
        by.setdefault(round(float(s["orifice_to_grain_ratio"]), 9), []).append(ended_clogged(s))
    out = []
    for ratio in sorted(by):
        flags = by[ratio]
        lo, hi = wilson_interval(sum(flags), len(flags))
        out.append(ClogStat(orifice_to_grain_ratio=ratio, runs=len(flags), clogged=sum(flags), low=lo, high=hi))
    return out


def steady_rate_of(s: Dict[str, Any]) -> Optional[Dict[str, Any]]:
    """The steady fit of a run's first discharge phase (or None)."""
    for ph in s["phases"]:
        if ph["name"] == "discharge":
            return ph["steady"]
    return None


def write_series_tables(summaries: Sequence[Dict[str, Any]], out_dir: Path) -> Dict[str, Path]:
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    runs_csv, clog_csv = out_dir / "runs.csv", out_dir / "clogging.csv"
    with runs_csv.open("w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["scenario", "seed", "orifice_diameter_m", "orifice_to_grain_ratio", "grains", "bulk_density_kgpm3",
                    "steady_rate_kgps", "steady_r_squared", "steady_max_relative_deviation", "steady_complete",
                    "clogged", "clog_events", "end_reason", "end_s", "wall_time_s"])
        for s in summaries:
            fit = steady_rate_of(s) or {}
            w.writerow([s["scenario"], s["seed"], s["orifice_diameter_m"], s["orifice_to_grain_ratio"], s["grains"],
                        s["bulk_density_kgpm3"], fit.get("rate_kgps", ""), fit.get("r_squared", ""),
                        fit.get("max_relative_deviation", ""), fit.get("complete", ""), ended_clogged(s),
                        len(s["clog_events"]), s["end_reason"], s["end_s"], s["wall_time_s"]])
    with clog_csv.open("w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["orifice_to_grain_ratio", "runs", "clogged", "probability", "wilson95_low", "wilson95_high"])
        for c in clog_stats(summaries):
            w.writerow([c.orifice_to_grain_ratio, c.runs, c.clogged, c.probability, c.low, c.high])
    write_yaml(out_dir / "runs.yaml", list(summaries))
    return {"runs": runs_csv, "clogging": clog_csv}


def load_summaries(out_dir: Path) -> List[Dict[str, Any]]:
    """The run summaries a series wrote (runs.yaml), to re-run the checks without simulating."""
    return list(yaml.safe_load((Path(out_dir) / "runs.yaml").read_text(encoding="utf-8")) or [])


def collect_run_summaries(out_dir: Path) -> List[Dict[str, Any]]:
    """Every run's summary.yaml under out_dir (<point>/seed_<seed>/), ordered by D0/d then seed: a series put
    together from runs made separately (in parallel processes, or resumed), analysed without simulating again."""
    found = []
    for path in sorted(Path(out_dir).glob("*/seed_*/summary.yaml")):
        s = yaml.safe_load(path.read_text(encoding="utf-8"))
        s["files"] = {"summary": str(path)}
        found.append(s)
    found.sort(key=lambda s: (float(s["orifice_to_grain_ratio"]), int(s["seed"])))
    return found
