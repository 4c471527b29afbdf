"""A series of runs: every orifice of the scenario's sweep (or its one orifice) times every seed, each written to
<out>/<point>/seed_<seed>/, then the table of all runs (runs.csv) and the clogging probability per orifice with its
Wilson interval (clogging.csv).

    points = run_series(scenario, seeds=5, out_dir=Path("out"), threads=0, progress=..., jobs=2, resume=True)

jobs > 1 runs that many side by side in worker processes, sharing the threads (two one-thread runs make better use
of two cores than one two-thread run of a few hundred grains); their progress comes as status lines on stderr.
resume keeps the runs a stopped series finished: a run directory is renamed into place only when all its files are
written, and is reused when its scenario.yaml is the run's own.
"""
from __future__ import annotations

import csv
import shutil
import sys
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable, Dict, List, Optional, Sequence, TextIO, Tuple

import yaml

from vtap_hourglass.analysis import summary
from vtap_hourglass.outputs import RUN_FILES, write_run, write_yaml
from vtap_hourglass.runner import run_hourglass
from vtap_hourglass.statistics import wilson_interval
from vtap_scenario.hourglass import HourglassScenario
from vtap_sim import side_by_side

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
               progress: Optional[RunProgress] = None, jobs: int = 1, resume: bool = False,
               status: bool = True, on_run_done: Optional[Callable[[Path], None]] = None) -> List[Dict[str, Any]]:
    """Run every (orifice, seed); returns the run summaries (analysis.summary) in run order. threads: the cores of
    one run (0 = all), shared by `jobs` runs side by side; progress is called for runs in this process, status
    (stderr lines: runs reused, runs done, the workers' progress) is printed unless status is False; on_run_done is
    called with each run's directory once it is written (not for the runs resumed), so that a stopped series leaves
    no finished run without it."""
    if isinstance(seeds, bool) or not isinstance(seeds, int) or seeds < 1:
        raise ValueError(f"seeds = {seeds!r}; allowed: an integer >= 1")
    if isinstance(jobs, bool) or not isinstance(jobs, int) or jobs < 1:
        raise ValueError(f"jobs = {jobs!r}; allowed: an integer >= 1")
    stream = sys.stderr if status else None
    out_dir = Path(out_dir)
    plan = series_plan(scenario, seeds, out_dir)
    entries: Dict[int, Dict[str, Any]] = {}
    todo = []
    for index, (s, run_dir) in enumerate(plan, start=1):
        finished = finished_run(s, run_dir) if resume else None
        if finished is not None:
            entries[index] = finished
        else:
            todo.append((index, s, run_dir))
    if resume and entries and stream:
        print(f"hourglass: {len(entries)}/{len(plan)} runs of {scenario.name} already in {out_dir}", file=stream,
              flush=True)
    if jobs > 1 and len(todo) > 1:
        workers = min(jobs, len(todo))
        per_run = side_by_side.threads_per_run(threads, workers)
        if stream:
            print(f"hourglass: {len(todo)} runs, {workers} side by side ({per_run} thread(s) each)", file=stream,
                  flush=True)
        calls = [(s, run_dir, per_run, f"{s.name} seed {s.seed}", len(plan), i, status) for i, s, run_dir in todo]
        for k, (call, entry) in enumerate(side_by_side.as_completed(_run_in_worker, calls, workers), start=1):
            entries[todo[call][0]] = entry
            if on_run_done is not None:
                on_run_done(todo[call][2])
            if stream:
                print(f"hourglass: {k}/{len(todo)} runs done ({entry['scenario']} seed {entry['seed']}, "
                      f"{entry['wall_time_s']:.0f} s)", file=stream, flush=True)
    else:
        for index, s, run_dir in todo:
            cb = None
            if progress is not None:
                def cb(phase: str, done: float, planned: float, _name: str = s.name or "", _i: int = index) -> None:
                    progress(_name, _i, len(plan), phase, done, planned)
            entries[index] = run_one(s, run_dir, threads, cb)
            if on_run_done is not None:
                on_run_done(run_dir)
    summaries = [entries[i] for i in sorted(entries)]
    write_series_tables(summaries, out_dir)
    return summaries


def series_plan(scenario: HourglassScenario, seeds: int, out_dir: Path) -> List[Tuple[HourglassScenario, Path]]:
    """(the run's scenario, its directory) of every orifice x seed, in run order."""
    return [(s, Path(out_dir) / (point.name or "run") / f"seed_{s.seed}")
            for point in scenario.sweep_points() for s in (point.with_seed(point.seed + k) for k in range(seeds))]


def run_one(scenario: HourglassScenario, run_dir: Path, threads: int, progress=None) -> Dict[str, Any]:
    """Simulate one run and write its files: into <run_dir>.partial, renamed to run_dir once complete."""
    run = run_hourglass(scenario, threads=threads, progress=progress)
    partial = run_dir.with_name(run_dir.name + ".partial")
    shutil.rmtree(partial, ignore_errors=True)
    write_run(run, partial)
    shutil.rmtree(run_dir, ignore_errors=True)
    partial.rename(run_dir)
    entry = summary(run)
    entry["files"] = {key: str(run_dir / name) for key, name in RUN_FILES.items()}
    return entry


def finished_run(scenario: HourglassScenario, run_dir: Path) -> Optional[Dict[str, Any]]:
    """The summary of a run already written for this very scenario (None if absent or of another scenario)."""
    files = {key: run_dir / name for key, name in RUN_FILES.items()}
    if not all(p.is_file() for p in files.values()):
        return None
    if files["scenario"].read_text(encoding="utf-8") != scenario.to_yaml():
        return None
    entry = yaml.safe_load(files["summary"].read_text(encoding="utf-8"))
    entry["files"] = {key: str(p) for key, p in files.items()}
    return entry


class StatusLines:
    """Progress of runs as plain status lines (a worker process has no bar of its own): a line per phase started
    and per further tenth of it, at most one every `every_s` seconds within a phase."""

    def __init__(self, stream: Optional[TextIO] = None, prefix: str = "hourglass", every_s: float = 30.0):
        self.stream, self.prefix, self.every_s = stream, prefix, every_s
        self._last: Dict[Tuple[str, int, str], Tuple[float, int]] = {}

    def __call__(self, point: str, index: int, runs: int, phase: str, done: float, planned: float) -> None:
        key = (point, index, phase)
        tenth = int(10 * done / planned) if planned > 0 else 0
        now = time.monotonic()
        last = self._last.get(key)
        if last is not None and (tenth <= last[1] or now - last[0] < self.every_s) and tenth < 10:
            return
        self._last[key] = (now, tenth)
        print(f"{self.prefix}: run {index}/{runs} {point}: {phase} {done:.2f}/{planned:.2f} s simulated",
              file=self.stream or sys.stderr, flush=True)


def _run_in_worker(scenario: HourglassScenario, run_dir: Path, threads: int, label: str, runs: int,
                   index: int, status: bool) -> Dict[str, Any]:
    lines = StatusLines()

    def cb(phase: str, done: float, planned: float) -> None:
        lines(label, index, runs, phase, done, planned)

    return run_one(scenario, run_dir, threads, cb if status else None)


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
        if path.parent.name.endswith(".partial"):  # a run stopped while writing its files
            continue
        s = yaml.safe_load(path.read_text(encoding="utf-8"))
        s["files"] = {"summary": str(path)}
        found.append(s)
    found.sort(key=lambda s: (float(s["orifice_to_grain_ratio"]), int(s["seed"])))
    return found
