"""Headless runs of scenarios for the checks, cached on disk: the same scenario and engine give the same run.

A run is vtap_bringup.headless_run.run_headless (the node set's steps without ROS). Its figures are stored as JSON
in the cache directory under <scenario name>-<key>.json, key = sha256 of the scenario's normal form and the engine
version, so a second `vtap validate` (or the docs) reuses it and any change of scenario or engine runs it again.
Several checks share runs (the USP curves serve the compaction, intensity and flowability checks).

A check that needs several runs at once (an ensemble of seeds) asks run_many: with jobs > 1 the missing runs go to
that many worker processes side by side, sharing the cores of one run (threads) between them. Small beds use two
cores better as two one-thread runs than as one two-thread run, and a run's figures do not depend on the thread
count or the process that made them.
"""
from __future__ import annotations

import functools
import hashlib
import json
import pathlib
import sys
import time
from typing import Any, Dict, List, Mapping, Optional, Sequence, TextIO

import vtap_scenario
from vtap_scenario import Scenario
from vtap_sim import side_by_side

REPO_SCENARIOS = "scenarios"


def engine_version() -> str:
    """The engine's version and source digest (version+digest): the version alone stays the same while the code
    changes, and a cached run of other code is not a result of this one."""
    import vtap_engine

    return vtap_engine.build_id()


# The Python code that makes a run's figures (insertion, sampling, settle rule, tap program, measurements), by
# package: None = every module; ROS nodes and command-line code left out, they do not change a figure.
RUN_CODE = {"vtap_engine": None, "vtap_scenario": None, "vtap_tapper": None,
            "vtap_sim": ("experiment.py", "world_builder.py", "plate_commands.py"),
            "vtap_bringup": ("headless_run.py",), "vtap_validate": ("run_cache.py", "radial.py", "structure.py")}


@functools.lru_cache(maxsize=None)  # the sources do not change while a process runs
def run_code_version() -> str:
    """Digest of the Python sources of RUN_CODE as installed. Recorded with each run, not part of its key: a record
    made by other Python code is still reused (the key covers the scenario and the engine), and is marked as such."""
    import importlib

    digest = hashlib.sha256()
    for package, modules in RUN_CODE.items():
        root = pathlib.Path(importlib.import_module(package).__file__).parent
        files = sorted(root.glob("*.py")) if modules is None else [root / m for m in modules]
        for f in files:
            digest.update(f"{package}/{f.name}\n".encode())
            digest.update(f.read_bytes())
    return digest.hexdigest()[:12]


def run_key(scenario: Scenario) -> str:
    text = scenario.to_yaml() + "\nengine " + engine_version()
    return hashlib.sha256(text.encode("utf-8")).hexdigest()[:16]


def variant(scenario: Scenario, name: str, changes: Mapping[str, Any]) -> Scenario:
    """The scenario with dotted-path changes under a new name, validated (vtap_scenario.variants.with_changes)."""
    from vtap_scenario.variants import with_changes

    return with_changes(scenario, name, changes)


CORE_WALL_GAP_D = 2.0  # the core: this many mean diameters away from the wall (the scenarios' default exclusion)


def core_packing_fraction(exp) -> float:
    """Exact packing of the bed's core now: CORE_WALL_GAP_D mean diameters off the wall, the scenario's floor and
    surface gaps (whatever the scenario's own wall exclusion), so a whole-section measurement can be set beside it."""
    from vtap_engine import measure

    w, m = exp.world, exp.scenario.measurement
    if not w.n_particles:
        return float("nan")
    base = exp.container_z_m
    level = measure.free_surface_level_m(w.positions, w.radii, exp.radius_m, base_z_m=base)
    try:
        return measure.bulk_packing_fraction(w.positions, w.radii, exp.radius_m,
                                             wall_gap_m=CORE_WALL_GAP_D * exp.scenario.psd.mean_diameter_m,
                                             bottom_gap_m=m.bottom_exclusion_m, top_gap_m=m.surface_exclusion_m,
                                             free_surface_z_m=level, base_z_m=base)
    except ValueError:  # a bed shallower than its floor + surface gaps
        return float("nan")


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
    RuntimeError) gives a record with "error" (cached too: the same scenario fails the same way)."""

    def __init__(self, directory: pathlib.Path, stream: Optional[TextIO] = None, threads: int = 1,
                 reuse: bool = True, jobs: int = 1) -> None:
        if int(jobs) < 1:
            raise ValueError(f"jobs = {jobs!r}: allowed >= 1 (runs side by side in run_many)")
        self.directory = pathlib.Path(directory)
        self.stream = stream if stream is not None else sys.stderr
        self.threads = int(threads)
        self.reuse = reuse
        self.jobs = int(jobs)
        self._memory: Dict[str, Dict[str, Any]] = {}

    def path_for(self, scenario: Scenario) -> pathlib.Path:
        return self.directory / f"{scenario.name}-{run_key(scenario)}.json"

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
        return self._store(scenario, _run_guarded(scenario, self.threads, self.stream))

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
            calls = [(s, self.worker_threads) for s in missing]
            # each stored as it finishes: a suite stopped later keeps the finished ones
            for k, (index, result) in enumerate(side_by_side.as_completed(_run_in_worker, calls, workers), start=1):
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


class PourStatus:
    """A status line at most every every_s seconds of wall time while a bed settles (a tri-modal pour runs for
    most of an hour): the sim time against the settle limit, the kinetic energy and the grain speed (the fastest's, or
    settle.speed_quantile's) against their thresholds."""

    def __init__(self, scenario: Scenario, stream: TextIO, every_s: float = 60.0) -> None:
        self.scenario, self.stream, self.every_s = scenario, stream, every_s
        self._last = time.monotonic()

    def __call__(self, elapsed_s: float, kinetic_energy_per_grain_j: float, speed_mps: float) -> None:
        from vtap_sim.world_builder import settle_speed_name

        now = time.monotonic()
        if now - self._last < self.every_s:
            return
        self._last = now
        settle = self.scenario.fill.settle
        print(f"vtap validate: {self.scenario.name}: pouring: {elapsed_s:.3f} of at most {settle.max_time_s:g} s "
              f"simulated, kinetic energy per grain {kinetic_energy_per_grain_j:.3g} J (settled below "
              f"{settle.kinetic_energy_per_grain_j:.3g} J), {settle_speed_name(settle.speed_quantile)} "
              f"{speed_mps:.3g} m/s (settled below {settle.max_speed_mps:.3g} m/s)", file=self.stream, flush=True)


class _LineStream:
    """A worker's status stream: sys.stderr without a terminal (plain status lines; two tqdm bars from two
    processes would overwrite each other)."""

    def write(self, text: str) -> int:
        return sys.stderr.write(text)

    def flush(self) -> None:
        sys.stderr.flush()

    def isatty(self) -> bool:
        return False


def _run_in_worker(scenario: Scenario, threads: int) -> Dict[str, Any]:
    return _run_guarded(scenario, threads, _LineStream())


def _run_guarded(scenario: Scenario, threads: int, stream: TextIO) -> Dict[str, Any]:
    """The run's record; a run the engine stops gives a record with "error"."""
    import vtap_engine

    started = time.monotonic()
    try:
        return _run(scenario, threads, stream)
    except (vtap_engine.BlowUpError, RuntimeError) as exc:  # the engine refused to go on: a finding, kept
        record = {"scenario": scenario.name, "error": f"{type(exc).__name__}: {exc}",
                  "engine_version": engine_version(), "run_code": run_code_version(),
                  "wall_time_s": time.monotonic() - started,
                  "scenario_yaml": scenario.to_yaml()}
        print(f"vtap validate: {scenario.name}: FAILED: {record['error']}", file=stream, flush=True)
        return record


def _run(scenario: Scenario, threads: int, stream: TextIO) -> Dict[str, Any]:
    from vtap_bringup.headless_run import pour, run_taps, summarise
    from vtap_bringup.progress import TapProgress
    from vtap_sim.experiment import Experiment

    from vtap_validate.radial import radial_packing
    from vtap_validate.structure import interior_order

    started = time.monotonic()
    exp = Experiment(scenario, threads=threads)
    print(f"vtap validate: {scenario.name}: pouring ...", file=stream, flush=True)
    poured = pour(exp, progress=PourStatus(scenario, stream))
    overlap_poured = float(exp.diagnostics().get("max_overlap_ratio", float("nan")))
    core_poured = core_packing_fraction(exp)
    print(f"vtap validate: {scenario.name}: {poured.message}; {poured.state.particle_count} grains, "
          f"apparent packing {poured.state.apparent_packing_fraction:.4f} "
          f"({time.monotonic() - started:.0f} s)", file=stream, flush=True)
    taps = None
    if not scenario.pour_only:
        # the scenario's name on every line: runs side by side (run_many) share one stream
        with TapProgress(int(scenario.tap.schedule[-1]), stream=stream,
                         prefix=f"vtap validate: {scenario.name}") as progress:
            taps = run_taps(exp, progress=progress.update)
    result = summarise(scenario, poured, taps)
    record = result.to_dict()
    record["engine_version"] = engine_version()
    record["run_code"] = run_code_version()
    record["wall_time_s"] = time.monotonic() - started
    record["pour"]["core_packing_fraction"] = core_poured
    record["max_overlap_ratio_poured"] = overlap_poured
    record["max_overlap_ratio_end"] = float(exp.diagnostics().get("max_overlap_ratio", float("nan")))
    record["end_structure"] = interior_order(exp)
    record["end_radial_packing"] = radial_packing(exp)
    record["scenario_yaml"] = scenario.to_yaml()
    print(f"vtap validate: {scenario.name}: done in {record['wall_time_s']:.0f} s ({result.program_message})",
          file=stream, flush=True)
    return record
