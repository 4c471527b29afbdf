"""A run stopped at any point goes on from its last kept point (vtap_validate.kept_run) when it is asked for again:
in the middle of a pour in batches, right after the pour, or in the middle of the tap program. The record is the
uninterrupted run's, bit for bit (in another process' cache object, with another thread count), and the kept run
is removed once the record is stored."""
import io
import json
import pathlib

import pytest

import vtap_scenario
from vtap_validate import kept_run
from vtap_validate.run_cache import RunCache, variant

REPO = pathlib.Path(__file__).resolve().parent.parent
IGNORED = ("wall_time_s", "resumed")


class Stopped(Exception):
    """Stands in for the end of a session: the process is stopped right after a point was kept."""


def _figures(record):
    return {k: v for k, v in record.items() if k not in IGNORED}


def tiny(seed, **changes):
    return variant(vtap_scenario.load_file(REPO / "scenarios" / "tiny.yaml"), "tiny_resume", {"seed": seed, **changes})


def stop_after(monkeypatch, wanted):
    """Stop the run right after the first kept point for which wanted(phase, taps under way) holds."""
    keep = kept_run.KeptRun._keep

    def keep_then_stop(self, exp, phase, poured, figures, taps):
        keep(self, exp, phase, poured, figures, taps)
        if wanted(phase, taps):
            raise Stopped()

    monkeypatch.setattr(kept_run.KeptRun, "_keep", keep_then_stop)


def stopped_then_resumed(tmp_path, monkeypatch, scenario, wanted):
    """(the uninterrupted run's record, the record of a run stopped where wanted says then resumed, its log)."""
    reference = RunCache(tmp_path / "reference", threads=1, stream=io.StringIO()).run(scenario)
    assert not any((tmp_path / "reference" / "kept").glob("*"))  # removed once the record is stored

    cache = RunCache(tmp_path / "cache", threads=1, stream=io.StringIO(), keep_every_s=0.0)  # keep at every batch
    stop_after(monkeypatch, wanted)
    with pytest.raises(Stopped):
        cache.run(scenario)
    monkeypatch.undo()
    kept = cache.kept_dir_for(scenario)
    meta = json.loads((kept / kept_run.RUN_FILE).read_text(encoding="utf-8"))
    assert [p.name for p in kept.glob("step-*")] == [meta["world_file"]]  # only the last point's world
    assert not cache.path_for(scenario).exists()

    log = io.StringIO()
    resumed = RunCache(tmp_path / "cache", threads=2, stream=log).run(scenario)  # another process, more threads
    assert _figures(resumed) == _figures(reference)  # the same bits as the uninterrupted run
    assert not kept.exists()  # the record holds what the run was kept for
    assert json.loads(cache.path_for(scenario).read_text(encoding="utf-8"))["resumed"] == resumed["resumed"]
    return reference, resumed, log.getvalue()


def test_a_run_stopped_during_its_taps_goes_on_from_the_last_kept_point(tmp_path, monkeypatch):
    scenario = tiny(8)
    _, resumed, log = stopped_then_resumed(
        tmp_path, monkeypatch, scenario,
        lambda phase, taps: taps is not None and taps.program_readings)  # past the program's first reading
    assert "going on with the run kept in" in log and "(tapping, after tap " in log and "pouring ..." not in log
    assert [r["phase"] for r in resumed["resumed"]] == ["tapping"]
    assert resumed["wall_time_s"] > 0


def test_a_run_stopped_during_a_pour_in_batches_goes_on_pouring(tmp_path, monkeypatch):
    scenario = tiny(9, **{"fill.stages": {"count": 3, "max_interval_s": 0.1}})
    reference, resumed, log = stopped_then_resumed(
        tmp_path, monkeypatch, scenario, lambda phase, taps: phase == kept_run.POURING)
    assert "(pouring, " in log and "pouring ..." not in log
    assert [r["phase"] for r in resumed["resumed"]] == ["pouring"]
    assert "after the last of 3 batches" in reference["pour"]["message"]


def test_a_run_stopped_right_after_its_pour_taps_the_kept_bed(tmp_path, monkeypatch):
    _, resumed, log = stopped_then_resumed(
        tmp_path, monkeypatch, tiny(10), lambda phase, taps: phase == kept_run.TAPPING and taps is None)
    assert "(the poured bed; " in log
    assert resumed["resumed"][0]["phase"] == "tapping"


def test_a_kept_run_of_another_scenario_or_code_starts_again(tmp_path, monkeypatch):
    scenario = tiny(11)
    cache = RunCache(tmp_path, threads=1, stream=io.StringIO())
    stop_after(monkeypatch, lambda phase, taps: phase == kept_run.TAPPING)
    with pytest.raises(Stopped):
        cache.run(scenario)
    monkeypatch.undo()
    kept = cache.kept_dir_for(scenario)
    meta = json.loads((kept / kept_run.RUN_FILE).read_text(encoding="utf-8"))
    (kept / kept_run.RUN_FILE).write_text(json.dumps(dict(meta, run_code="0123456789ab")), encoding="utf-8")
    assert kept_run.KeptRun(kept, scenario).load(1) == (None, "the kept run has another run_code")
    assert kept_run.KeptRun(kept, tiny(12)).load(1) == (None, "the kept run has another scenario")
    assert kept_run.KeptRun(tmp_path / "nothing", scenario).load(1) == (None, "")
    log = io.StringIO()
    record = RunCache(tmp_path, threads=1, stream=log).run(scenario)
    assert "starting again (the kept run has another run_code" in log.getvalue() and "pouring ..." in log.getvalue()
    assert "resumed" not in record and not kept.exists()


def test_vtap_validate_run_makes_a_record_and_a_killed_run_goes_on_from_its_poured_bed(tmp_path):
    # the real command in its own process, killed (as at the end of a session) once its poured bed is kept
    import os
    import signal
    import subprocess
    import sys
    import time

    vtap = pathlib.Path(sys.prefix) / "bin" / "vtap"
    scenario = tiny(13)
    path = tmp_path / "tiny_resume.yaml"
    path.write_text(scenario.to_yaml(), encoding="utf-8")
    command = [str(vtap), "validate", "--run", str(path), "--cache", str(tmp_path / "cache")]
    cache = RunCache(tmp_path / "cache")
    kept = cache.kept_dir_for(scenario) / kept_run.RUN_FILE
    first = subprocess.Popen(command, cwd=REPO, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                             start_new_session=True)
    deadline = time.monotonic() + 300
    while not kept.is_file() and first.poll() is None and time.monotonic() < deadline:
        time.sleep(0.05)
    os.killpg(first.pid, signal.SIGKILL)
    first.communicate()
    assert kept.is_file() and not cache.path_for(scenario).exists()
    listed = subprocess.run([str(vtap), "validate", "--kept", "--cache", str(tmp_path / "cache")], cwd=REPO,
                            capture_output=True, text=True, timeout=60)
    assert listed.returncode == 0 and listed.stdout.startswith(f"{kept.parent.name}: the poured bed; ")
    assert "last kept 0 min ago; stopped: asked again, it goes on\n" in listed.stdout, listed.stdout

    done = subprocess.run(command, cwd=REPO, capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    assert "going on with the run kept in" in done.stderr and "(the poured bed; " in done.stderr
    assert "tiny_resume: 120 grains, poured bulk packing 0." in done.stdout and "after 4 taps" in done.stdout
    record = json.loads(cache.path_for(scenario).read_text(encoding="utf-8"))
    assert record["resumed"][0]["phase"] == "tapping" and not kept.parent.exists()
    again = subprocess.run(command, cwd=REPO, capture_output=True, text=True, timeout=120)
    assert again.returncode == 0 and "reusing" in again.stderr

    bad = subprocess.run([str(vtap), "validate", "--run", str(tmp_path / "nope.yaml")], cwd=REPO,
                         capture_output=True, text=True, timeout=60)
    assert bad.returncode == 2 and "--run" in bad.stderr and "nope.yaml" in bad.stderr
    other = tiny(16)
    other_path = tmp_path / "other.yaml"
    other_path.write_text(other.to_yaml(), encoding="utf-8")
    holder = kept_run.KeptRun(cache.kept_dir_for(other), other)
    holder.hold()  # as another process making that run
    busy = subprocess.run([str(vtap), "validate", "--run", str(other_path), "--cache", str(tmp_path / "cache")],
                          cwd=REPO, capture_output=True, text=True, timeout=120)
    holder.let_go()
    assert busy.returncode == 2 and "another process is making this run" in busy.stderr
    assert not cache.path_for(other).exists()


def test_a_run_the_engine_stops_after_a_kept_point_gives_a_record_of_the_error_over_all_its_goes(tmp_path,
                                                                                                monkeypatch):
    # kept once during the pour, stopped, then stopped by the engine's overlap guard when asked again: the record
    # says why, counts the wall time of both goes, and nothing stays kept
    scenario = tiny(14, **{"time_step.max_overlap_ratio": 0.02})
    cache = RunCache(tmp_path, threads=1, stream=io.StringIO(), keep_every_s=0.0)
    stop_after(monkeypatch, lambda phase, taps: phase == kept_run.POURING)
    with pytest.raises(Stopped):
        cache.run(scenario)
    monkeypatch.undo()
    run_file = cache.kept_dir_for(scenario) / kept_run.RUN_FILE
    meta = json.loads(run_file.read_text(encoding="utf-8"))
    run_file.write_text(json.dumps(dict(meta, wall_time_s=1000.0)), encoding="utf-8")  # as after a long first go
    log = io.StringIO()
    record = RunCache(tmp_path, threads=1, stream=log).run(scenario)
    assert record["error"].startswith("BlowUpError") and "FAILED: BlowUpError" in log.getvalue()
    assert "going on with the run kept in" in log.getvalue()
    assert 1000.0 < record["wall_time_s"] < 1100.0
    assert not cache.kept_dir_for(scenario).exists() and cache.cached(scenario)["error"] == record["error"]


def test_a_run_another_process_is_making_is_not_made_twice(tmp_path):
    # the kept run's lock (flock: a second open description conflicts as another process would) makes a second
    # go refuse, naming the run, without a record; once it is let go, the run is made
    scenario = tiny(15)
    cache = RunCache(tmp_path, threads=1, stream=io.StringIO())
    other = kept_run.KeptRun(cache.kept_dir_for(scenario), scenario)
    other.hold()
    with pytest.raises(kept_run.RunBusy, match="tiny_resume: another process is making this run"):
        cache.run(scenario)
    assert cache.cached(scenario) is None
    other.let_go()
    assert cache.run(scenario)["taps"]["tap_index"][-1] == 4


def test_the_kept_runs_are_listed_with_where_they_are_and_who_makes_them(tmp_path, monkeypatch):
    scenario = tiny(17)
    cache = RunCache(tmp_path, threads=1, stream=io.StringIO())
    assert kept_run.survey(tmp_path) == []
    stop_after(monkeypatch, lambda phase, taps: phase == kept_run.TAPPING and taps is None)
    with pytest.raises(Stopped):
        cache.run(scenario)
    monkeypatch.undo()
    kept = cache.kept_dir_for(scenario)
    line, = kept_run.survey(tmp_path)
    assert line.startswith(f"{kept.name}: the poured bed; ") and line.endswith("stopped: asked again, it goes on")
    holder = kept_run.KeptRun(kept, scenario)
    holder.hold()
    assert kept_run.survey(tmp_path)[0].endswith("being made now (its lock is held)")
    holder.let_go()
    meta = json.loads((kept / kept_run.RUN_FILE).read_text(encoding="utf-8"))
    (kept / kept_run.RUN_FILE).write_text(json.dumps(dict(meta, run_code="0123456789ab")), encoding="utf-8")
    (kept / kept_run.LOCK_FILE).unlink()
    line, = kept_run.survey(tmp_path)
    assert "kept by code older than the lock" in line
    assert line.endswith("run code 0123456789ab): this code would start it again")
