"""`vtap sweep` as a user runs it: a tiny tap-test sweep and a tiny hourglass sweep on a LocalCluster, the table,
the per-setting summary, the plots, progress on stderr, resume, --list, --full, and bad input named before any run."""
import csv
import json
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

REPO = Path(__file__).resolve().parents[3]
VTAP = Path(sys.prefix) / "bin" / "vtap"
TIMEOUT_S = 600


def _vtap(*args, cwd=None):
    return subprocess.run([str(VTAP), "sweep", *map(str, args)], capture_output=True, text=True, timeout=TIMEOUT_S,
                          cwd=cwd)


def _csv(path: Path):
    with path.open() as f:
        return list(csv.DictReader(f))


def _write(path: Path, data) -> Path:
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


def test_a_tap_test_sweep_end_to_end_and_resumed(tmp_path):
    sweep = _write(tmp_path / "drops.yaml", {
        "name": "drops", "base": str(REPO / "scenarios" / "tiny.yaml"),
        "set": {"tap.extension_taps": 0, "tap.max_taps": 4},
        "parameters": [{"path": "tap.amplitude_m", "values": [0.5e-3, 1.0e-3]}], "seeds": [1, 2],
        "full": {"seeds": {"count": 3}}})
    out = tmp_path / "out"
    first = _vtap(sweep, "-o", out, "--workers", "2")
    assert first.returncode == 0, first.stdout + first.stderr
    # progress without a terminal: plain status lines with done / running / failed and an ETA, ending at 4/4
    assert "vtap sweep: 4/4: done 4/4, running 0, queued 0, failed 0" in first.stderr
    assert "ETA" in first.stderr
    rows = _csv(out / "results.csv")
    assert len(rows) == 4 and len({r["point_id"] for r in rows}) == 4
    assert {float(r["tap.amplitude_m"]) for r in rows} == {0.5e-3, 1.0e-3}
    assert all(float(r["report.hausner_ratio"]) >= 1.0 for r in rows)
    # the same seed pours the same bed whatever the drop height: the sweep varies only what it says
    bulk = {}
    for r in rows:
        bulk.setdefault(r["seed"], set()).add(r["pour.bulk_density_kgpm3"])
    assert all(len(v) == 1 for v in bulk.values())
    summary = _csv(out / "summary.csv")
    assert len(summary) == 2 and all(s["seeds"] == "2" and s["reported"] == "2" for s in summary)
    for s in summary:
        mine = [float(r["report.tapped_density_kgpm3"]) for r in rows if r["tap.amplitude_m"] == s["tap.amplitude_m"]]
        assert float(s["tapped_density_kgpm3_mean"]) == pytest.approx(sum(mine) / 2, rel=1e-12)
    assert (out / "plots" / "density_vs_amplitude_m.png").stat().st_size > 10_000
    assert "tap.amplitude_m = 0.0005: tapped" in first.stdout
    point_dirs = sorted((out / "points").iterdir())
    assert len(point_dirs) == 4 and all((d / "scenario.yaml").exists() for d in point_dirs)

    again = _vtap(sweep, "-o", out, "--workers", "2")
    assert again.returncode == 0, again.stderr
    assert "4 already done" in again.stderr and "(4 from earlier runs)" in again.stdout
    assert _csv(out / "results.csv") == rows

    listed = _vtap(sweep, "-o", out, "--list")
    assert listed.returncode == 0 and listed.stdout.count("  done  ") == 4
    full = _vtap(sweep, "-o", out, "--list", "--full")
    assert full.returncode == 0 and "6 point(s), 4 done" in full.stdout  # seeds 1-3: seeds 1, 2 done already


def test_an_hourglass_sweep_gives_the_clogging_probability(tmp_path):
    base = tmp_path / "glass.yaml"
    base.write_text((REPO / "tests" / "test_hourglass.py").read_text().split('TINY = """', 1)[1].split('"""', 1)[0])
    sweep = _write(tmp_path / "clog.yaml", {
        "name": "clog", "base": str(base), "set": {"fill.count": 120, "hourglass.discharge.duration_s": 0.06},
        "parameters": [{"path": "hourglass.orifice_sweep", "values": [[8]]}], "seeds": [1, 2]})
    out = tmp_path / "out"
    run = _vtap(sweep, "-o", out, "--workers", "2")
    assert run.returncode == 0, run.stdout + run.stderr
    rows = _csv(out / "results.csv")
    assert len(rows) == 2 and {r["kind"] for r in rows} == {"hourglass"}
    assert all(float(r["hourglass.orifice_to_grain_ratio"]) == pytest.approx(8.0, rel=0.05) for r in rows)
    assert all(float(r["hourglass.counted_mass_kg"]) > 0 for r in rows)
    (s,) = _csv(out / "summary.csv")
    assert s["runs"] == "2" and s["clogged"] == "0" and float(s["wilson95_high"]) < 1.0
    assert (out / "plots" / "clogging_vs_orifice.png").exists()
    for d in (out / "points").iterdir():  # each point keeps the hourglass's own outputs
        assert (d / "records.csv").exists() and (d / "flow.png").exists()
    assert "clogged 0/2 = 0.00 (95 % Wilson 0.00-" in run.stdout


@pytest.mark.parametrize("change, words", [
    ({"parameters": [{"path": "tap.amplitude_m", "values": [-1.0]}]}, "parameters[0] (tap.amplitude_m) = -1.0: "),
    ({"parameters": [{"path": "tap.no_such_field", "values": [1]}]},
     "parameters[0] (tap.no_such_field) = 1: unknown field"),
    ({"parameters": [{"path": "tap.no.such", "values": [1]}]}, "parameters[0].path = 'tap.no.such'"),
    ({"set": {"fill.count": 0}}, "set.fill.count = 0: allowed"),
    ({"parameters": [{"path": "fill.count", "grid": {"start": 10, "stop": 20, "num": 0}}]},
     "parameters[0].grid.num = 0"),
])
def test_bad_sweeps_are_refused_before_anything_runs(tmp_path, change, words):
    data = {"name": "bad", "base": str(REPO / "scenarios" / "tiny.yaml"),
            "parameters": [{"path": "tap.amplitude_m", "values": [1.0e-3]}]}
    data.update(change)
    out = tmp_path / "out"
    run = _vtap(_write(tmp_path / "bad.yaml", data), "-o", out)
    assert run.returncode == 2 and words in run.stderr, run.stderr
    assert not out.exists()


@pytest.mark.parametrize("flag, value, words", [
    ("--workers", "0", "argument --workers: 0: allowed an integer >= 1"),
    ("--threads-per-point", "-1", "argument --threads-per-point: -1: allowed an integer >= 0 (0 = all cores)")])
def test_bad_counts_are_refused_naming_the_flag(tmp_path, flag, value, words):
    sweep = _write(tmp_path / "s.yaml", {"name": "s", "base": str(REPO / "scenarios" / "tiny.yaml"),
                                         "parameters": [{"path": "tap.amplitude_m", "values": [1.0e-3]}]})
    run = _vtap(sweep, "-o", tmp_path / "out", flag, value)
    assert run.returncode == 2 and words in run.stderr, run.stderr
    assert not (tmp_path / "out").exists()


def test_full_needs_a_full_section_and_the_shipped_sweeps_load(tmp_path):
    no_full = _write(tmp_path / "s.yaml", {"name": "s", "base": str(REPO / "scenarios" / "tiny.yaml"),
                                           "parameters": [{"path": "tap.amplitude_m", "values": [1.0e-3]}]})
    run = _vtap(no_full, "--full", "--list")
    assert run.returncode == 2 and "full = '(missing)'" in run.stderr and "no full-size variant" in run.stderr
    for path in sorted((REPO / "scenarios" / "sweeps").glob("*.yaml")):
        for extra in ([], ["--full"]):
            listed = _vtap(path, "--list", "-o", tmp_path / path.stem, *extra)
            assert listed.returncode == 0, (path, extra, listed.stderr)
            assert "point(s)" in listed.stdout


def test_a_failing_point_is_reported_and_the_others_are_kept(tmp_path):
    # an overlap guard of 0.01 % of a radius stops the pour at once (BlowUpError): deterministic, so not retried
    sweep = _write(tmp_path / "guard.yaml", {
        "name": "guard", "base": str(REPO / "scenarios" / "tiny.yaml"), "set": {"tap.max_taps": 2,
                                                                                 "tap.schedule": [2]},
        "parameters": [{"path": "time_step.max_overlap_ratio", "values": [0.1, 0.0001]}], "seeds": [1]})
    out = tmp_path / "out"
    run = _vtap(sweep, "-o", out, "--workers", "2")
    assert run.returncode == 1, run.stdout + run.stderr
    failed = json.loads((out / "failed.json").read_text())
    assert len(failed) == 1 and "BlowUpError" in next(iter(failed.values()))
    assert "1 point(s) failed" in run.stderr and "1/2 point(s) finished" in run.stdout
    (row,) = _csv(out / "results.csv")
    assert float(row["time_step.max_overlap_ratio"]) == 0.1
