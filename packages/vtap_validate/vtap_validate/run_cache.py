"""Headless runs of scenarios for the checks, cached on disk: the same scenario and engine give the same run.

A run is vtap_bringup.headless_run.run_headless (the node set's steps without ROS). Its figures are stored as JSON
in the cache directory under <scenario name>-<key>.json, key = sha256 of the scenario's normal form and the engine
version, so a second `vtap validate` (or the docs) reuses it and any change of scenario or engine runs it again.
Several checks share runs (the USP curves serve the compaction, intensity and flowability checks).
"""
from __future__ import annotations

import hashlib
import json
import pathlib
import sys
import time
from typing import Any, Dict, Mapping, Optional, Sequence, TextIO

from vtap_scenario import Scenario

REPO_SCENARIOS = "scenarios"


def engine_version() -> str:
    """The engine's version and source digest (version+digest): the version alone stays the same while the code
    changes, and a cached run of other code is not a result of this one."""
    import vtap_engine

    return vtap_engine.build_id()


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
    engine version, wall time, the largest overlap of the settled bed and the interior's bond order at the end,
    end_structure: vtap_validate.structure.interior_order). A run the engine stops (BlowUpError, a
    RuntimeError) gives a record with "error" (cached too: the same scenario fails the same way)."""

    def __init__(self, directory: pathlib.Path, stream: Optional[TextIO] = None, threads: int = 1,
                 reuse: bool = True) -> None:
        self.directory = pathlib.Path(directory)
        self.stream = stream if stream is not None else sys.stderr
        self.threads = int(threads)
        self.reuse = reuse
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
            print(f"vtap validate: {scenario.name}: reusing {self.path_for(scenario)}", file=self.stream, flush=True)
            return record
        import vtap_engine

        started = time.monotonic()
        try:
            record = self._run(scenario)
        except (vtap_engine.BlowUpError, RuntimeError) as exc:  # the engine refused to go on: a finding, kept
            record = {"scenario": scenario.name, "error": f"{type(exc).__name__}: {exc}",
                      "engine_version": engine_version(), "wall_time_s": time.monotonic() - started,
                      "scenario_yaml": scenario.to_yaml()}
            print(f"vtap validate: {scenario.name}: FAILED: {record['error']}", file=self.stream, flush=True)
        path = self.path_for(scenario)
        self.directory.mkdir(parents=True, exist_ok=True)
        path.write_text(json.dumps(record, indent=1) + "\n", encoding="utf-8")
        self._memory[path.name] = record
        return record

    def _run(self, scenario: Scenario) -> Dict[str, Any]:
        from vtap_bringup.headless_run import pour, run_taps, summarise
        from vtap_bringup.progress import TapProgress
        from vtap_sim.experiment import Experiment

        from vtap_validate.structure import interior_order

        started = time.monotonic()
        exp = Experiment(scenario, threads=self.threads)
        print(f"vtap validate: {scenario.name}: pouring ...", file=self.stream, flush=True)
        poured = pour(exp)
        overlap_poured = float(exp.diagnostics().get("max_overlap_ratio", float("nan")))
        core_poured = core_packing_fraction(exp)
        print(f"vtap validate: {scenario.name}: {poured.message}; {poured.state.particle_count} grains, "
              f"apparent packing {poured.state.apparent_packing_fraction:.4f} "
              f"({time.monotonic() - started:.0f} s)", file=self.stream, flush=True)
        taps = None
        if not scenario.pour_only:
            with TapProgress(int(scenario.tap.schedule[-1]), stream=self.stream) as progress:
                taps = run_taps(exp, progress=progress.update)
        result = summarise(scenario, poured, taps)
        record = result.to_dict()
        record["engine_version"] = engine_version()
        record["wall_time_s"] = time.monotonic() - started
        record["pour"]["core_packing_fraction"] = core_poured
        record["max_overlap_ratio_poured"] = overlap_poured
        record["max_overlap_ratio_end"] = float(exp.diagnostics().get("max_overlap_ratio", float("nan")))
        record["end_structure"] = interior_order(exp)
        record["scenario_yaml"] = scenario.to_yaml()
        print(f"vtap validate: {scenario.name}: done in {record['wall_time_s']:.0f} s ({result.program_message})",
              file=self.stream, flush=True)
        return record
