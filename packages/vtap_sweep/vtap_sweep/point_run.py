"""One sweep point, run in whatever process Dask puts it: the base scenario with the point's changes and seed, a
headless tap test (vtap_bringup.headless_run: no ROS, so no domain to share), its figures written to
<out>/points/<point id>/result.json. The file is written last and atomically, so its presence means "done" and a
rerun (or a retry after a killed worker) never records a point twice.
"""
from __future__ import annotations

import json
import os
import time
from pathlib import Path
from typing import Any, Dict

RESULT = "result.json"


def result_path(out_dir: Path, point_id: str) -> Path:
    return Path(out_dir) / "points" / point_id / RESULT


def run_point(base_yaml: str, changes: Dict[str, Any], seed: int, point_id: str, out_dir: str,
              threads: int = 1) -> Dict[str, Any]:
    import vtap_scenario
    from vtap_bringup.headless_run import run_headless
    from vtap_scenario.variants import with_changes

    target = result_path(Path(out_dir), point_id)
    if target.exists():  # done by an earlier attempt (a retry after the worker died after writing)
        return json.loads(target.read_text())
    base = vtap_scenario.load_text(base_yaml)
    scenario = with_changes(base, f"{base.name}_{point_id}", {**changes, "seed": seed})
    t0 = time.time()
    result = run_headless(scenario, threads=threads)
    row = {"point_id": point_id, "seed": seed, "changes": changes, "wall_s": time.time() - t0,
           "pid": os.getpid(), **result.to_dict()}
    target.parent.mkdir(parents=True, exist_ok=True)
    (target.parent / "scenario.yaml").write_text(scenario.to_yaml())
    tmp = target.with_suffix(".tmp")
    tmp.write_text(json.dumps(row, default=float))
    os.replace(tmp, target)
    return row
