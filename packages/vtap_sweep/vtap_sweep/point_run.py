"""One sweep point, run in whatever process Dask puts it: the base scenario with the point's changes and seed, run
headless (no ROS, so no domain to share) as its kind says:

- a tap-test scenario: vtap_bringup.headless_run (pour, tap program, the tester's report);
- an hourglass scenario (a top-level `hourglass:` section): vtap_hourglass.runner (fill, open, discharge), its
  records, flow-rate table and plot written next to the result. One point is one orifice: a point whose scenario
  still has an orifice_sweep of several ratios is refused (vary `hourglass.orifice_sweep` with one-ratio lists).

Its figures go to <out>/points/<point id>/result.json. The file is written last and atomically, so its presence
means "done" and a rerun (or a retry after a killed worker) never records a point twice.
"""
from __future__ import annotations

import json
import os
import time
from pathlib import Path
from typing import Any, Dict, Optional

RESULT = "result.json"
TAP_TEST, HOURGLASS = "tap_test", "hourglass"


def result_path(out_dir: Path, point_id: str) -> Path:
    return Path(out_dir) / "points" / point_id / RESULT


def _tap_test(scenario: Any, threads: int) -> Dict[str, Any]:
    from vtap_bringup.headless_run import run_headless

    return run_headless(scenario, threads=threads).to_dict()


def _hourglass(scenario: Any, threads: int, point_dir: Path) -> Dict[str, Any]:
    from vtap_hourglass.analysis import summary
    from vtap_hourglass.outputs import write_run
    from vtap_hourglass.runner import run_hourglass
    from vtap_hourglass.series import ended_clogged, steady_rate_of
    from vtap_scenario import ScenarioError

    sweep = scenario.hourglass.orifice_sweep
    if sweep is not None and len(sweep) > 1:
        raise ScenarioError("hourglass.orifice_sweep", list(sweep), "null or one ratio per sweep point (vary it "
                            "in the sweep file: values: [[3], [4], [5]])")
    (point,) = scenario.sweep_points()
    run = run_hourglass(point, threads=threads)
    write_run(run, point_dir)
    s = summary(run)
    fit = steady_rate_of(s) or {}
    return {"scenario": scenario.name, "hourglass": {
        "orifice_to_grain_ratio": s["orifice_to_grain_ratio"], "orifice_diameter_m": s["orifice_diameter_m"],
        "grains": s["grains"], "bulk_density_kgpm3": s["bulk_density_kgpm3"], "settled": s["settled"],
        "clogged": ended_clogged(s), "clog_events": len(s["clog_events"]), "end_reason": s["end_reason"],
        "end_s": s["end_s"], "counted_mass_kg": s["counted_mass_kg"],
        "steady_rate_kgps": fit.get("rate_kgps"), "steady_r_squared": fit.get("r_squared")}}


def run_point(base_yaml: str, changes: Dict[str, Any], seed: int, point_id: str, out_dir: str,
              threads: int = 1, fixed: Optional[Dict[str, Any]] = None) -> Dict[str, Any]:
    """Run one point (the varied `changes` over the sweep's `fixed` ones) unless its result exists; the row."""
    from vtap_scenario import HourglassScenario
    from vtap_scenario.variants import load_any, with_changes

    target = result_path(Path(out_dir), point_id)
    if target.exists():  # done by an earlier attempt (a retry after the worker died after writing)
        return json.loads(target.read_text())
    base = load_any(base_yaml)
    scenario = with_changes(base, f"{base.name}_{point_id}", {**(fixed or {}), **changes, "seed": seed})
    target.parent.mkdir(parents=True, exist_ok=True)
    t0 = time.time()
    if isinstance(scenario, HourglassScenario):
        kind, result = HOURGLASS, _hourglass(scenario, threads, target.parent)
    else:
        kind, result = TAP_TEST, _tap_test(scenario, threads)
    row = {"point_id": point_id, "seed": seed, "changes": changes, "fixed": fixed or {}, "kind": kind,
           "wall_s": time.time() - t0,
           "pid": os.getpid(), **result}
    (target.parent / "scenario.yaml").write_text(scenario.to_yaml())
    tmp = target.with_suffix(".tmp")
    tmp.write_text(json.dumps(row, default=float))
    os.replace(tmp, target)
    return row
