"""Run a sweep's points on Dask distributed: a LocalCluster here by default (one single-threaded worker process per
core), or an existing cluster (`scheduler="tcp://host:port"`).

Resumable and fault tolerant by construction: a point is done when its result.json exists (point_run writes it last,
atomically), so finished points are not submitted again, a retried point that had already written its file returns
it instead of running twice, and a worker killed mid-point gets the point retried on another worker (Dask resubmits
the tasks of a lost worker, up to its `allowed-failures`). A point that raised is not retried within the call: the
runs are deterministic, so it would fail again the same way; it is reported, and the next call tries it again. Each
point runs headless (no ROS), so no two runs ever share a ROS domain.
"""
from __future__ import annotations

import json
import os
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Dict, List, Optional

from vtap_scenario import FieldError, ScenarioError
from vtap_sweep.point_run import result_path, run_point
from vtap_sweep.points import Point, base_key, expand
from vtap_sweep.sweep_file import SweepFile

RETRIES = 0  # a raised error is deterministic (same inputs, same run): retrying within the call only costs time
# The scheduler's HTTP server (health, metrics) always starts; a free loopback port keeps two sweeps (or a sweep and a
# test) from fighting over the default 8787, and the machine's other interfaces out of it.
LOCAL_HTTP = "127.0.0.1:0"
TICK_S = 2.0  # progress is reported at least this often while points run (the ETA keeps moving)


@dataclass(frozen=True)
class SweepProgress:
    done: int       # finished, including those finished before this call
    running: int    # submitted and not finished, at most one per worker
    queued: int     # submitted, waiting for a worker
    failed: int
    total: int
    elapsed_s: float
    eta_s: Optional[float]   # from this call's throughput; None until a point has finished


Progress = Callable[[SweepProgress], None]


@dataclass
class SweepOutcome:
    rows: List[Dict] = field(default_factory=list)          # one per finished point, in point order
    skipped: int = 0                                        # finished before this call
    failed: Dict[str, str] = field(default_factory=dict)    # point id -> error text


@dataclass(frozen=True)
class PlannedSweep:
    """A sweep ready to run: its base scenario's text and its points, every one checked."""

    base_yaml: str
    points: List[Point]


def pending(points: List[Point], out_dir: Path) -> List[Point]:
    return [p for p in points if not result_path(out_dir, p.point_id).exists()]


def plan(sweep: SweepFile) -> PlannedSweep:
    """Read and validate the base once (a missing or invalid base is named as the sweep's `base` field), expand
    the points with ids that know the base, and check every point's scenario."""
    from vtap_scenario.variants import load_any

    try:
        text = sweep.base_path.read_text()
        base = load_any(text)
    except OSError as exc:
        raise FieldError("base", str(sweep.base_path), "a readable scenario file", exc.strerror or str(exc)) from None
    except ScenarioError as exc:
        raise FieldError("base", str(sweep.base_path), "a valid scenario", str(exc)) from None
    points = expand(sweep, base_key(base))
    check_points(sweep, base, points)
    return PlannedSweep(base_yaml=text, points=points)


def check_points(sweep: SweepFile, base: Any, points: List[Point]) -> None:
    """Build every point's scenario before anything runs, so that a bad value fails at once, naming the sweep
    parameter and the scenario field, instead of on a worker minutes later."""
    from vtap_scenario.variants import with_changes

    index = {p.path: f"parameters[{i}]" for i, p in enumerate(sweep.parameters)}
    index.update({path: "set" for path in sweep.fixed})
    for point in points:
        try:
            with_changes(base, base.name, {**point.all_changes, "seed": point.seed})
            continue
        except (KeyError, ScenarioError) as exc:
            combined = exc
        for path, value in point.all_changes.items():  # name the parameter that is wrong on its own, if one is
            try:
                with_changes(base, base.name, {path: value})
            except KeyError as exc:
                where = f"{index[path]}.path" if index[path] != "set" else "set"
                raise FieldError(where, path, "a field of the base scenario", str(exc.args[0])) from None
            except ScenarioError as exc:  # the scenario's own message, placed in the sweep file
                where = f"set.{exc.field}" if index[path] == "set" else f"{index[path]} ({exc.field})"
                raise FieldError(where, exc.value, exc.allowed, exc.reason) from None
        raise FieldError("parameters", point.all_changes, "values that make a valid scenario together",
                         str(combined)) from None


def run_sweep(sweep: SweepFile, out_dir: Path, scheduler: Optional[str] = None, workers: Optional[int] = None,
              progress: Optional[Progress] = None, threads_per_point: int = 1,
              planned: Optional[PlannedSweep] = None) -> SweepOutcome:
    """Run the points not done yet; `planned` is plan(sweep) when the caller has it already."""
    from distributed import Client, LocalCluster, wait
    from distributed import TimeoutError as DaskTimeoutError

    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    planned = planned or plan(sweep)
    base_yaml, points = planned.base_yaml, planned.points
    todo = pending(points, out_dir)
    outcome = SweepOutcome(skipped=len(points) - len(todo))
    t0 = time.monotonic()
    if progress:
        progress(SweepProgress(outcome.skipped, 0, len(todo), 0, len(points), 0.0, None))
    if todo:
        cluster = None
        if scheduler:
            client = Client(scheduler)
        else:
            cluster = LocalCluster(n_workers=workers or os.cpu_count() or 1, threads_per_worker=1, processes=True,
                                   dashboard_address=LOCAL_HTTP)
            client = Client(cluster)
        try:
            futures = {client.submit(run_point, base_yaml, p.changes, p.seed, p.point_id, str(out_dir),
                                     threads_per_point, p.fixed, key=f"vtap-sweep-{sweep.name}-{p.point_id}",
                                     retries=RETRIES,
                                     pure=False): p for p in todo}
            remaining = set(futures)
            done = 0
            while remaining:
                try:
                    wait(list(remaining), timeout=TICK_S, return_when="FIRST_COMPLETED")
                except DaskTimeoutError:
                    pass  # nothing finished: report the time that passed
                finished = {f for f in remaining if f.done()}
                remaining -= finished
                for future in finished:
                    point = futures[future]
                    if future.status == "error":
                        exc = future.exception()
                        outcome.failed[point.point_id] = f"{type(exc).__name__}: {exc}"
                    else:
                        done += 1
                if progress:
                    n_workers = max(1, len(client.scheduler_info().get("workers", {})))
                    running = min(n_workers, len(remaining))
                    elapsed = time.monotonic() - t0
                    finished_here = done + len(outcome.failed)
                    eta = elapsed / finished_here * len(remaining) if finished_here else None
                    progress(SweepProgress(outcome.skipped + done, running, len(remaining) - running,
                                           len(outcome.failed), len(points), elapsed, eta))
        finally:
            client.close()
            if cluster is not None:
                cluster.close()
    for p in points:
        path = result_path(out_dir, p.point_id)
        if path.exists():
            outcome.rows.append(json.loads(path.read_text()))
    return outcome
