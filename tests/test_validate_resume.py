"""A run stopped during its taps resumes from its kept poured bed (vtap_validate.poured_bed): the record is the
uninterrupted run's, bit for bit, and the bed is removed once the record is stored."""
import io
import json
import pathlib

import pytest

import vtap_scenario
from vtap_validate import poured_bed
from vtap_validate.run_cache import RunCache, variant

REPO = pathlib.Path(__file__).resolve().parent.parent
IGNORED = ("wall_time_s", "resumed_after_pour")


class Stopped(Exception):
    """Stands in for the end of a session: the process is stopped during the taps."""


def _figures(record):
    return {k: v for k, v in record.items() if k not in IGNORED}


def test_a_run_stopped_during_its_taps_taps_its_kept_bed_when_asked_again(tmp_path, monkeypatch):
    import vtap_bringup.headless_run as headless

    scenario = variant(vtap_scenario.load_file(REPO / "scenarios" / "tiny.yaml"), "tiny_resume", {"seed": 8})
    reference = RunCache(tmp_path / "reference", threads=1).run(scenario)  # uninterrupted
    assert not (tmp_path / "reference" / "poured").exists() or not any((tmp_path / "reference" / "poured").iterdir())

    cache = RunCache(tmp_path / "cache", threads=1, stream=io.StringIO())
    run_taps = headless.run_taps

    def stop(*args, **kwargs):
        raise Stopped()

    monkeypatch.setattr(headless, "run_taps", stop)
    with pytest.raises(Stopped):
        cache.run(scenario)
    kept = cache.poured_dir_for(scenario)
    assert (kept / poured_bed.WORLD_FILE).is_file() and (kept / poured_bed.POUR_FILE).is_file()
    assert not cache.path_for(scenario).exists()

    monkeypatch.setattr(headless, "run_taps", run_taps)
    log = io.StringIO()
    resumed = RunCache(tmp_path / "cache", threads=2, stream=log).run(scenario)  # another process, more threads
    assert "tapping the poured bed kept in" in log.getvalue() and "pouring ..." not in log.getvalue()
    assert resumed["resumed_after_pour"] is True
    assert _figures(resumed) == _figures(reference)  # the same bits as the uninterrupted run
    assert not kept.exists()  # the record holds what the bed was kept for
    assert json.loads(cache.path_for(scenario).read_text(encoding="utf-8"))["resumed_after_pour"] is True


def test_a_kept_bed_of_another_scenario_or_code_is_poured_again(tmp_path, monkeypatch):
    import vtap_bringup.headless_run as headless

    scenario = variant(vtap_scenario.load_file(REPO / "scenarios" / "tiny.yaml"), "tiny_resume", {"seed": 9})
    cache = RunCache(tmp_path, threads=1, stream=io.StringIO())
    monkeypatch.setattr(headless, "run_taps", lambda *a, **k: (_ for _ in ()).throw(Stopped()))
    with pytest.raises(Stopped):
        cache.run(scenario)
    monkeypatch.undo()
    kept = cache.poured_dir_for(scenario)
    meta = json.loads((kept / poured_bed.POUR_FILE).read_text(encoding="utf-8"))
    (kept / poured_bed.POUR_FILE).write_text(json.dumps(dict(meta, run_code="0123456789ab")), encoding="utf-8")
    assert poured_bed.load(kept, scenario, 1) == (None, "the kept bed has another run_code")
    other = variant(scenario, "tiny_resume", {"seed": 10})
    assert poured_bed.load(kept, other, 1)[1] == "the kept bed has another scenario"
    log = io.StringIO()
    record = RunCache(tmp_path, threads=1, stream=log).run(scenario)
    assert "pouring again (the kept bed has another run_code" in log.getvalue()
    assert "resumed_after_pour" not in record and not kept.exists()
