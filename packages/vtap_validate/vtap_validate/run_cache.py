"""Headless runs of scenarios for the checks, cached on disk: the same scenario and engine give the same run.

A run is vtap_validate.run_record's (the node set's steps without ROS, vtap_bringup.headless_run). Its figures are
stored as JSON in the cache directory under <scenario name>-<key>.json, key = sha256 of the scenario's normal form and
the engine version, so a second `vtap validate` (or the docs) reuses it and any change of scenario or engine runs it
again. The Python code that made it is recorded beside the key (vtap_validate.provenance.run_code_version).
Several checks share runs (the USP curves serve the compaction, intensity and flowability checks).

A run is kept in kept/ while it goes, until its record is stored (vtap_validate.kept_run: every ten minutes of wall
time and at the end of the pour), so a run stopped at any point (a full-size case takes hours) goes on from its last
kept point when it is asked for again, bit for bit, instead of starting again.

A check that needs several runs at once (an ensemble of seeds) asks run_many: with jobs > 1 the missing runs go to
that many worker processes side by side, sharing the cores of one run (threads) between them. Small beds use two
cores better as two one-thread runs than as one two-thread run, and a run's figures do not depend on the thread
count or the process that made them.
"""
from __future__ import annotations

import hashlib
import json
import pathlib
import shutil
import sys
from typing import Any, Callable, Dict, List, Mapping, Optional, Sequence, TextIO

import vtap_scenario
from vtap_scenario import Scenario
from vtap_sim import side_by_side
from vtap_validate.kept_run import KEEP_EVERY_S
from vtap_validate.provenance import engine_version, run_code_version
from vtap_validate.run_record import run_guarded, run_in_worker

REPO_SCENARIOS = "scenarios"


def run_key(scenario: Scenario) -> str:
    text = scenario.to_yaml() + "\nengine " + engine_version()
    return hashlib.sha256(text.encode("utf-8")).hexdigest()[:16]


def variant(scenario: Scenario, name: str, changes: Mapping[str, Any]) -> Scenario:
    """The scenario with dotted-path changes under a new name, validated (vtap_scenario.variants.with_changes)."""
    from vtap_scenario.variants import with_changes

    return with_changes(scenario, name, changes)


def run_error(record: Dict[str, Any]) -> str:
    """Why the run failed ('' when it did not): the engine stopped it (blow-up, overlap guard)."""
    return str(record.get("error", ""))


def require_ok(record: Dict[str, Any]) -> Dict[str, Any]:
    """The record, or RuntimeError naming the scenario and the engine's reason (the check then reports ERROR)."""
    if run_error(record):
        raise RuntimeError(f"the run of {record['scenario']} failed: {run_error(record)}")
    return record


class RunCache:
    """run(scenario) -> the run's record (a dict: vtap_bringup.headless_run.HeadlessResult.to_dict() plus the
    engine version, wall time, the largest overlap of the settled bed, and at the end the interior's bond order
    (end_structure: vtap_validate.structure.interior_order) and the radial packing profile (end_radial_packing:
    vtap_validate.radial.radial_packing)). A run the engine stops (BlowUpError, a
    RuntimeError) gives a record with "error" (cached too: the same scenario fails the same way). keep_every_s:
    wall time between a run's kept points."""

    def __init__(self, directory: pathlib.Path, stream: Optional[TextIO] = None, threads: int = 1,
                 reuse: bool = True, jobs: int = 1, keep_every_s: float = KEEP_EVERY_S) -> None:
        if int(jobs) < 1:
            raise ValueError(f"jobs = {jobs!r}: allowed >= 1 (runs side by side in run_many)")
        self.directory = pathlib.Path(directory)
        self.stream = stream if stream is not None else sys.stderr
        self.threads = int(threads)
        self.reuse = reuse
        self.jobs = int(jobs)
        self.keep_every_s = float(keep_every_s)
        self._memory: Dict[str, Dict[str, Any]] = {}

    def path_for(self, scenario: Scenario) -> pathlib.Path:
        return self.directory / f"{scenario.name}-{run_key(scenario)}.json"

    def kept_dir_for(self, scenario: Scenario) -> pathlib.Path:
        """Where a run is kept while it goes, until its record is stored (vtap_validate.kept_run): a run stopped
        at any point goes on from there."""
        return self.directory / "kept" / f"{scenario.name}-{run_key(scenario)}"

    def cached(self, scenario: Scenario, require: Sequence[str] = ()) -> Optional[Dict[str, Any]]:
        """The stored record, unless there is none or it lacks a key of `require` (a record older than the figure)."""
        path = self.path_for(scenario)
        record = self._memory.get(path.name)
        if record is None and self.reuse and path.is_file():
            record = json.loads(path.read_text(encoding="utf-8"))
            self._memory[path.name] = record
        if record is None or not run_error(record) and any(key not in record for key in require):
            return None
        return record

    def run(self, scenario: Scenario, require: Sequence[str] = ()) -> Dict[str, Any]:
        """The record of the scenario's run, from the cache when it holds one with every key of `require`."""
        record = self.cached(scenario, require)
        if record is not None:
            made_by = record.get("run_code", "not recorded")
            other = "" if made_by == run_code_version() else f" (made by other Python code: run code {made_by})"
            print(f"vtap validate: {scenario.name}: reusing {self.path_for(scenario)}{other}", file=self.stream,
                  flush=True)
            return record
        return self._store(scenario, run_guarded(scenario, self.threads, self.stream, self.kept_dir_for(scenario),
                                                 self.keep_every_s))

    @property
    def worker_threads(self) -> int:
        """Engine threads of each of the runs side by side: the cores of one run (threads; 0 = all) shared by jobs."""
        return side_by_side.threads_per_run(self.threads, self.jobs)

    def run_many(self, scenarios: Sequence[Scenario], require: Sequence[str] = ()) -> List[Dict[str, Any]]:
        """The records of several scenarios (in their order); the ones the cache lacks run `jobs` at a time in
        worker processes of worker_threads threads each (their status lines go to this cache's stream)."""
        missing = list({self.path_for(s).name: s for s in scenarios if self.cached(s, require) is None}.values())
        done: Dict[str, Dict[str, Any]] = {}
        if self.jobs > 1 and len(missing) > 1:
            workers = min(self.jobs, len(missing))
            print(f"vtap validate: {len(missing)} runs, {workers} side by side ({self.worker_threads} thread(s) "
                  f"each)", file=self.stream, flush=True)
            calls = [(s, self.worker_threads, self.kept_dir_for(s), self.keep_every_s) for s in missing]
            # each stored as it finishes: a suite stopped later keeps the finished ones
            for k, (index, result) in enumerate(side_by_side.as_completed(run_in_worker, calls, workers), start=1):
                s = missing[index]
                record = done[self.path_for(s).name] = self._store(s, result)
                print(f"vtap validate: {k}/{len(missing)} runs of the batch done ({s.name}, "
                      f"{record.get('wall_time_s', float('nan')):.0f} s)", file=self.stream, flush=True)
        return [done.get(self.path_for(s).name) or self.run(s, require) for s in scenarios]

    def _store(self, scenario: Scenario, record: Dict[str, Any]) -> Dict[str, Any]:
        path = self.path_for(scenario)
        self.directory.mkdir(parents=True, exist_ok=True)
        partial = path.with_suffix(".json.partial")  # written whole, then renamed: a reader never sees half a record
        partial.write_text(json.dumps(record, indent=1) + "\n", encoding="utf-8")
        partial.replace(path)
        self._memory[path.name] = record
        shutil.rmtree(self.kept_dir_for(scenario), ignore_errors=True)  # the record holds what the run was kept for
        return record


def rekey(directory: pathlib.Path) -> List[tuple[str, str]]:
    """Move every record of this engine to the key the current schema gives its scenario; returns (old, new) names.

    A record is keyed by its scenario's normal form (all fields, defaults filled): a new schema field changes every
    normal form, and so every key, though a default that keeps the old behaviour leaves the runs valid. Only for
    that case: each record's stored scenario_yaml is read with the current schema, and the record moves to that
    normal form's key (its scenario_yaml rewritten). Records of another engine build, or whose scenario no longer
    loads, stay where they are."""
    moved = []
    cache = RunCache(directory)
    for path in sorted(pathlib.Path(directory).glob("*.json")):
        record = json.loads(path.read_text(encoding="utf-8"))
        if record.get("engine_version") != engine_version() or "scenario_yaml" not in record:
            continue
        try:
            scenario = vtap_scenario.load_text(record["scenario_yaml"])
        except vtap_scenario.ScenarioError:
            continue
        target = cache.path_for(scenario)
        if target == path:
            continue
        record["scenario_yaml"] = scenario.to_yaml()
        cache._store(scenario, record)
        path.unlink()
        moved.append((path.name, target.name))
    return moved


FIGURES_ONLY = ("wall_time_s", "run_code", "engine_version", "resumed", "engine_carried")  # not results of a run


def same_figures(old: Dict[str, Any], new: Dict[str, Any]) -> bool:
    """Whether a newer record of the same scenario holds every figure of an older one, bit for bit (what made them
    and when aside; a figure the older code did not record is not compared). Compared as JSON: a NaN is a NaN."""
    def text(record: Dict[str, Any], keys: Sequence[str]) -> str:
        return json.dumps({k: record.get(k) for k in keys}, sort_keys=True)

    keys = [k for k in old if k not in FIGURES_ONLY]
    return all(k in new for k in keys) and text(old, keys) == text(new, keys)


def carry_to_this_engine(directory: pathlib.Path, from_engine: str, unaffected: Callable[[Scenario], bool],
                         because: str, verify: int = 3, stream: Optional[TextIO] = None) -> Dict[str, List[str]]:
    """After an engine change that provably leaves some runs' steps unchanged: move the records of engine build
    from_engine whose scenario unaffected() accepts to this build's keys, once `verify` of them (the quickest
    that did not fail) have been run again with this build and gave every figure bit for bit. Each carried
    record says so (engine_carried: the build it was made by, `because`, the records run again). A record whose
    scenario is affected, or no longer loads, stays where it is (its scenario runs again when asked for).
    RuntimeError, carrying nothing, if a record run again differs. Returns {"carried", "verified", "left"}: names.
    """
    import tempfile

    stream = stream if stream is not None else sys.stderr
    cache = RunCache(directory, stream=stream)
    eligible, left = [], []
    for path in sorted(pathlib.Path(directory).glob("*.json")):
        record = json.loads(path.read_text(encoding="utf-8"))
        if record.get("engine_version") != from_engine:
            continue
        try:
            scenario = vtap_scenario.load_text(record["scenario_yaml"])
        except (KeyError, vtap_scenario.ScenarioError):
            left.append(path.name)
            continue
        if unaffected(scenario):
            eligible.append((path, record, scenario))
        else:
            left.append(path.name)
    quickest = sorted((e for e in eligible if not run_error(e[1])), key=lambda e: e[1].get("wall_time_s", 0.0))
    verified = []
    with tempfile.TemporaryDirectory(prefix="vtap-carry-") as scratch:
        again = RunCache(pathlib.Path(scratch), stream=stream, reuse=False)
        for path, record, scenario in quickest[:verify]:
            print(f"vtap validate: carrying to this engine: running {scenario.name} again to compare "
                  f"({record.get('wall_time_s', 0.0):.0f} s before)", file=stream, flush=True)
            if not same_figures(record, again.run(scenario)):
                raise RuntimeError(f"{path.name}: run again with this engine, its figures differ: nothing carried")
            verified.append(path.name)
    carried = []
    for path, record, scenario in eligible:
        record = dict(record, engine_version=engine_version(), scenario_yaml=scenario.to_yaml(),
                      engine_carried={"from_engine": from_engine, "because": because, "verified_by": verified})
        cache._store(scenario, record)
        if cache.path_for(scenario) != path:
            path.unlink()
        carried.append(path.name)
    return {"carried": carried, "verified": verified, "left": left}
