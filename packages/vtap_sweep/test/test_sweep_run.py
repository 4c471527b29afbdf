"""A small sweep on a LocalCluster: every point once, resume skips the finished ones, a killed worker's point is
retried and still recorded once (tiny beds; minutes on 2 cores)."""
import os
import signal
import threading
import time
from pathlib import Path


from vtap_sweep import execution, results_table, sweep_file

REPO = Path(__file__).resolve().parents[3]


def _sweep(tmp_path, seeds=2):
    return sweep_file.from_mapping({
        "name": "tiny_sweep", "base": str(REPO / "scenarios" / "tiny.yaml"), "seeds": {"count": seeds},
        "parameters": [{"path": "tap.extension_tolerance_percent", "values": [1.0, 5.0]}]})


def test_a_small_sweep_runs_every_point_once_and_resumes(tmp_path):
    sweep = _sweep(tmp_path)
    first = execution.run_sweep(sweep, tmp_path, workers=2)
    assert not first.failed and first.skipped == 0 and len(first.rows) == 4
    assert len({r["point_id"] for r in first.rows}) == 4
    assert all(r["report"] is not None and r["report"]["hausner_ratio"] >= 1.0 for r in first.rows)
    # the same seed gives the same bed whatever the tolerance (the pour does not depend on it)
    by_seed = {}
    for r in first.rows:
        by_seed.setdefault(r["seed"], set()).add(round(r["pour"]["bulk_density_kgpm3"], 9))
    assert all(len(v) == 1 for v in by_seed.values())
    again = execution.run_sweep(sweep, tmp_path, workers=2)
    assert again.skipped == 4 and again.rows == first.rows
    paths = results_table.write(again.rows, tmp_path)
    import pyarrow.parquet as pq

    table = pq.read_table(paths["parquet"])
    assert table.num_rows == 4 and "tap.extension_tolerance_percent" in table.column_names
    assert "report.hausner_ratio" in table.column_names


def test_a_killed_worker_gets_its_point_retried_once(tmp_path):
    from distributed import Client, LocalCluster

    sweep = _sweep(tmp_path, seeds=2)
    cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                           dashboard_address=execution.LOCAL_HTTP)
    watcher = Client(cluster)
    killed = []

    def kill_a_busy_worker():
        # as soon as a worker is running a point, SIGKILL its process (no clean-up, as an OOM kill would)
        deadline = time.time() + 120
        while time.time() < deadline:
            busy = [w for w, tasks in watcher.processing().items() if tasks]
            if busy:
                time.sleep(1.0)  # inside the point's pour
                pid = watcher.run(os.getpid, workers=[busy[0]])[busy[0]]
                os.kill(pid, signal.SIGKILL)
                killed.append(pid)
                return
            time.sleep(0.1)

    thread = threading.Thread(target=kill_a_busy_worker, daemon=True)
    thread.start()
    try:
        outcome = execution.run_sweep(sweep, tmp_path, scheduler=cluster.scheduler_address)
    finally:
        thread.join(timeout=5)
        watcher.close()
        cluster.close()
    assert killed, "no busy worker was seen to kill"
    assert not outcome.failed and len(outcome.rows) == 4
    assert len({r["point_id"] for r in outcome.rows}) == 4
    assert len(list((tmp_path / "points").glob("*/result.json"))) == 4
