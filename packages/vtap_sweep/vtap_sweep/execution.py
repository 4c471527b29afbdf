"""Run a sweep's points on Dask distributed: a LocalCluster here by default (one single-threaded worker process per
core), or an existing cluster (`scheduler="tcp://host:port"`).

Resumable and fault tolerant by construction: a point is done when its result.json exists (point_run writes it last,
atomically), so finished points are not submitted again, a retried point that had already written its file returns
it instead of running twice, and a worker killed mid-point gets the point retried on another worker (Dask resubmits
the tasks of a lost worker; `retries` covers points that raised). Each point runs headless (no ROS), so no two runs
ever share a ROS domain.
"""
from __future__ import annotations

import json
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable, Dict, List, Optional

from vtap_sweep.point_run import result_path, run_point
from vtap_sweep.points import Point, expand
from vtap_sweep.sweep_file import SweepFile

RETRIES = 2

# progress(done, running, failed, total)
Progress = Callable[[int, int, int, int], None]


@dataclass
class SweepOutcome:
    rows: List[Dict] = field(default_factory=list)          # one per finished point, in point order
    skipped: int = 0                                        # finished before this call
    failed: Dict[str, str] = field(default_factory=dict)    # point id -> error text


def pending(points: List[Point], out_dir: Path) -> List[Point]:
    return [p for p in points if not result_path(out_dir, p.point_id).exists()]


def run_sweep(sweep: SweepFile, out_dir: Path, scheduler: Optional[str] = None, workers: Optional[int] = None,
              progress: Optional[Progress] = None, threads_per_point: int = 1) -> SweepOutcome:
    from distributed import Client, LocalCluster, as_completed

    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    points = expand(sweep)
    todo = pending(points, out_dir)
    outcome = SweepOutcome(skipped=len(points) - len(todo))
    base_yaml = sweep.base_path.read_text()
    if todo:
        cluster = None
        if scheduler:
            client = Client(scheduler)
        else:
            cluster = LocalCluster(n_workers=workers or os.cpu_count() or 1, threads_per_worker=1, processes=True,
                                   dashboard_address=None)
            client = Client(cluster)
        try:
            futures = {client.submit(run_point, base_yaml, p.changes, p.seed, p.point_id, str(out_dir),
                                     threads_per_point, key=f"vtap-sweep-{sweep.name}-{p.point_id}", retries=RETRIES,
                                     pure=False): p for p in todo}
            done = failed = 0
            if progress:
                progress(outcome.skipped, len(futures), 0, len(points))
            for future in as_completed(futures):
                point = futures[future]
                if future.status == "error":
                    failed += 1
                    outcome.failed[point.point_id] = f"{type(future.exception()).__name__}: {future.exception()}"
                else:
                    done += 1
                if progress:
                    progress(outcome.skipped + done, len(futures) - done - failed, failed, len(points))
        finally:
            client.close()
            if cluster is not None:
                cluster.close()
    for p in points:
        path = result_path(out_dir, p.point_id)
        if path.exists():
            outcome.rows.append(json.loads(path.read_text()))
    return outcome
