"""The hourglass workflow (vtap_hourglass, `vtap hourglass`): schema errors, a tiny glass that discharges completely,
a tiny orifice that clogs, the Beverloo fit on data made by the law, the clog detector, Wilson intervals, determinism.

The tiny glasses are a few hundred 4 mm grains (E softened to 5 MPa as in scenarios/hourglass/) so each run takes
tens of seconds on this shared machine; the physics checks on them are coarse on purpose (see each tolerance).
"""
from __future__ import annotations

import csv
import math
import pathlib

import numpy as np
import pytest
import yaml

from vtap_hourglass.beverloo import beverloo_rate_kgps, fit_beverloo
from vtap_hourglass.clogs import detect_clogs
from vtap_hourglass.runner import run_hourglass
from vtap_hourglass.statistics import wilson_interval
from vtap_scenario import ScenarioError, load_hourglass

REPO = pathlib.Path(__file__).resolve().parent.parent

# 300 grains of 4 mm in a 40 mm glass with steep (30 deg) cones and a 32 mm orifice: D0/d = 8, drains in ~0.15 s.
TINY = """
name: tiny_hourglass
seed: 2
materials:
  glass_soft: {density_kgpm3: 2500.0, youngs_modulus_pa: 5.0e+6, poisson_ratio: 0.3, restitution: 0.5, friction: 0.5}
psd: {kind: normal, mean_m: 4.0e-3, std_m: 0.2e-3, min_m: 3.6e-3, max_m: 4.4e-3}
fill:
  material: glass_soft
  count: 300
  column: {packing_fraction: 0.3}
  settle: {kinetic_energy_per_grain_j: 1.0e-8, max_speed_mps: 0.05, min_time_s: 0.1, max_time_s: 1.0,
           hold_time_s: 0.02}
hourglass:
  glass: {cylinder_diameter_m: 0.04, cone_half_angle_deg: 30.0, orifice_diameter_m: 0.032, material: glass_soft}
  discharge: {duration_s: 1.0, steady_from_fraction: 0.1, steady_to_fraction: 0.7}
time_step: {critical_fraction: 1.0}
"""


def tiny(**replace: str) -> str:
    text = TINY
    for old, new in replace.items():
        assert old in text, old
        text = text.replace(old, new)
    return text


# ---- schema ------------------------------------------------------------------------------------------------------

@pytest.mark.parametrize("old, new, field, allowed", [
    ("cone_half_angle_deg: 30.0", "cone_half_angle_deg: 90.0", "hourglass.glass.cone_half_angle_deg", "[5, 85] deg"),
    ("orifice_diameter_m: 0.032", "orifice_diameter_m: 0.05", "hourglass.glass.orifice_diameter_m",
     "< cylinder_diameter_m = 0.04 m"),
    ("orifice_diameter_m: 0.032", "orifice_diameter_m: -0.01", "hourglass.glass.orifice_diameter_m", "(0, 10] m"),
    ("duration_s: 1.0", "duration_s: 0", "hourglass.discharge.duration_s", "(0, 10000] s"),
    ("steady_to_fraction: 0.7", "steady_to_fraction: 0.05", "hourglass.discharge.steady_to_fraction",
     "> steady_from_fraction = 0.1"),
    ("material: glass_soft}", "material: glas_soft}", "hourglass.glass.material", "a key of materials"),
    ("  discharge:", "  reversal: {at_time_s: 0.5, rotation_time_s: -1, run_after_s: 1}\n  discharge:",
     "hourglass.reversal.rotation_time_s", "(0, 100] s"),
    ("  discharge:", "  orifice_sweep: [3, 5, 4]\n  discharge:", "hourglass.orifice_sweep[2]", "> 5"),
    ("  discharge:", "  orifice_sweep: [3, 12]\n  discharge:", "hourglass.orifice_sweep[1]", "< 10"),
    ("  discharge:", "  orifce_sweep: [3]\n  discharge:", "hourglass.orifce_sweep", "orifice_sweep"),
])
def test_schema_errors_name_the_field_and_the_range(old, new, field, allowed):
    with pytest.raises(ScenarioError) as err:
        load_hourglass(tiny(**{old: new}))
    assert err.value.field == field, str(err.value)
    assert allowed in str(err.value), str(err.value)


def test_scenario_files_load_and_round_trip():
    files = sorted((REPO / "scenarios" / "hourglass").glob("*.yaml"))
    assert {f.stem for f in files} >= {"uniform", "bimodal", "orifice_sweep", "orifice_sweep_full", "clogging",
                                       "reversal_fast", "reversal_slow"}
    for f in files:
        s = load_hourglass(f)
        assert s.name == f.stem
        assert load_hourglass(s.to_yaml()) == s
        assert f.read_text().startswith(f"# hourglass/{f.stem} "), f"{f.name}: documented header"
    sweep = load_hourglass(REPO / "scenarios" / "hourglass" / "orifice_sweep.yaml").sweep_points()
    ratios = [p.orifice_to_grain_ratio for p in sweep]
    assert ratios == pytest.approx([3, 4, 5, 6])
    assert all(p.hourglass.orifice_sweep is None for p in sweep)


def test_validation_series_are_cached_by_scenario_content(tmp_path):
    from vtap_hourglass.validation import series_directory

    base = load_hourglass(tiny())
    same = series_directory(tmp_path, "tiny", load_hourglass(tiny()))
    assert series_directory(tmp_path, "tiny", base) == same
    changed = load_hourglass(tiny(**{"duration_s: 1.0": "duration_s: 0.5"}))
    assert series_directory(tmp_path, "tiny", changed) != same  # an edited scenario runs again


# ---- analysis units ----------------------------------------------------------------------------------------------

def test_beverloo_fit_recovers_c_and_k_from_the_law_exactly():
    d, g = 2e-3, 9.81
    d0 = np.array([4, 5, 6, 8, 10, 14]) * d
    rho = np.array([1480.0, 1500.0, 1490.0, 1510.0, 1505.0, 1495.0])  # each point its own bulk density
    w = [beverloo_rate_kgps(x, d, 0.58, 1.4, r, g) for x, r in zip(d0, rho, strict=True)]
    fit = fit_beverloo(d0, w, d, rho, g)
    # exact data, linear fit in (W/rho)^(2/5): only rounding error remains
    assert fit.c == pytest.approx(0.58, rel=1e-9)
    assert fit.k == pytest.approx(1.4, rel=1e-9)
    assert fit.r_squared == pytest.approx(1.0, abs=1e-12)
    with pytest.raises(ValueError, match="at least 2 positive"):
        fit_beverloo([0.01], [0.1], d, [1500.0])


def test_wilson_interval_matches_the_closed_form():
    lo, hi = wilson_interval(0, 5)
    assert lo == 0.0 and hi == pytest.approx(0.4345, abs=1e-4)  # z^2/(n+z^2) for k = 0
    lo, hi = wilson_interval(5, 10)
    assert lo == pytest.approx(0.2366, abs=1e-4) and hi == pytest.approx(0.7634, abs=1e-4)  # 5/10, tabulated
    with pytest.raises(ValueError, match="trials"):
        wilson_interval(0, 0)


def test_clog_detector_finds_a_stop_and_its_resumption():
    t = np.arange(0, 1.0, 0.01)
    count = np.minimum(np.arange(t.size), 30)                       # one grain per record, stops at 0.3 s ...
    count[t >= 0.7] = 31 + np.arange(np.count_nonzero(t >= 0.7))   # ... and resumes at 0.7 s
    events = detect_clogs(t, count, np.full(t.size, 50), no_flow_time_s=0.2)
    assert len(events) == 1
    e = events[0]
    assert e.start_s == pytest.approx(0.30) and e.detected_s == pytest.approx(0.50)
    assert e.resumed_s == pytest.approx(0.70)
    # the same stop with nothing left above is an empty bulb, not a clog
    assert detect_clogs(t, count, np.zeros(t.size, dtype=int), no_flow_time_s=0.2) == []


# ---- tiny glasses ------------------------------------------------------------------------------------------------

def test_tiny_hourglass_discharges_through_the_vtap_command(tmp_path):
    """`vtap hourglass` on 300 grains at D0/d = 8: every grain passes, the counted mass is the grains' mass, the
    flow rate is positive and roughly steady; the files are written."""
    from vtap_bringup.cli import main

    scenario = tmp_path / "tiny_hourglass.yaml"
    scenario.write_text(TINY)
    assert main(["hourglass", str(scenario), "-o", str(tmp_path / "out"), "--quiet"]) == 0
    run_dir = tmp_path / "out" / "tiny_hourglass" / "seed_2"
    for name in ("records.csv", "flow_rate.csv", "flow.png", "summary.yaml", "scenario.yaml"):
        assert (run_dir / name).stat().st_size > 0, name
    s = yaml.safe_load((run_dir / "summary.yaml").read_text())
    assert s["end_reason"] == "empty" and s["clog_events"] == []
    assert s["counted_grains"] == s["grains"] == 300
    # the plane sums the same float masses the engine holds: equal to rounding
    assert s["counted_mass_kg"] == pytest.approx(s["fill_mass_kg"], rel=1e-12)
    steady = s["phases"][0]["steady"]
    assert steady is not None and steady["rate_kgps"] > 0
    # 300 grains, a window of ~180: "roughly steady" = the line explains the discharge (R^2 >= 0.97) and no quarter
    # of the window runs more than 35 % off the mean rate (a quarter holds ~45 grains: +/- 15 % from counting alone)
    assert steady["r_squared"] >= 0.97, steady
    assert steady["max_relative_deviation"] <= 0.35, steady
    # a sanity bound on the physics: within a factor 3 of Beverloo with C = 0.58, k = 1.5 (a 30 deg hopper flows
    # faster than a flat silo, and D/D0 = 1.25 here is far outside Beverloo's range; only the order is checked)
    w_ref = beverloo_rate_kgps(s["orifice_diameter_m"], s["mean_grain_diameter_m"], 0.58, 1.5,
                               s["bulk_density_kgpm3"])
    assert w_ref / 3 < steady["rate_kgps"] < 3 * w_ref, (steady["rate_kgps"], w_ref)
    with (run_dir / "records.csv").open() as f:
        rows = list(csv.DictReader(f))
    assert int(rows[-1]["net_count"]) == 300 and int(rows[-1]["upper_count"]) == 0
    assert all(float(b["t_s"]) > float(a["t_s"]) for a, b in zip(rows, rows[1:], strict=False))
    # --reanalyse reads the run back from its files and writes the same summary and records again
    before = {n: (run_dir / n).read_text() for n in ("summary.yaml", "records.csv")}
    assert main(["hourglass", str(scenario), "-o", str(tmp_path / "out"), "--reanalyse", "--quiet"]) == 0
    assert {n: (run_dir / n).read_text() for n in before} == before
    assert (tmp_path / "out" / "runs.csv").read_text().count("tiny_hourglass") == 1


@pytest.mark.parametrize("flag, value, allowed", [
    ("--seeds", "0", "argument --seeds: 0: allowed an integer >= 1"),
    ("--jobs", "0", "argument --jobs: 0: allowed an integer >= 1"),
    ("--jobs", "two", "argument --jobs: 'two': allowed an integer >= 1"),
    ("--threads", "-1", "argument --threads: -1: allowed an integer >= 0 (0 = all cores)")])
def test_vtap_hourglass_refuses_bad_counts(tmp_path, capsys, flag, value, allowed):
    from vtap_bringup.cli import main

    scenario = tmp_path / "tiny_hourglass.yaml"
    scenario.write_text(TINY)
    with pytest.raises(SystemExit) as stop:  # argparse stops before anything runs
        main(["hourglass", str(scenario), "-o", str(tmp_path / "out"), flag, value])
    assert stop.value.code == 2
    assert allowed in capsys.readouterr().err and not (tmp_path / "out").exists()


def test_tiny_orifice_clogs():
    """D0/d = 2.25: three grains bridge the orifice at once; detected as a lasting clog with the grains above."""
    s = load_hourglass(tiny(**{"orifice_diameter_m: 0.032": "orifice_diameter_m: 0.009",
                               "cone_half_angle_deg: 30.0": "cone_half_angle_deg: 45.0",
                               "count: 300": "count: 200",
                               "  discharge:": "  clog: {no_flow_time_s: 0.2, give_up_after_s: 0.3}\n  discharge:"}))
    run = run_hourglass(s, threads=0)
    assert run.clogged and run.end_reason == "clogged"
    assert len(run.clog_events) >= 1
    last = run.clog_events[-1]
    assert last.resumed_s is None and last.grains_above > 150
    assert int(run.records["net_count"][-1]) < 20


def test_same_seed_same_discharge():
    """Two runs of one scenario and seed give identical records (and another seed does not)."""
    text = tiny(**{"count: 300": "count: 120", "duration_s: 1.0": "duration_s: 0.06"})
    a = run_hourglass(load_hourglass(text), threads=0)
    b = run_hourglass(load_hourglass(text), threads=1)  # the thread count changes nothing either
    for k in a.records:
        assert np.array_equal(a.records[k], b.records[k]), k
    assert a.records["net_count"][-1] > 0
    c = run_hourglass(load_hourglass(text.replace("seed: 2", "seed: 3")), threads=0)
    assert not np.array_equal(a.records["net_mass_kg"], c.records["net_mass_kg"][: a.records["net_mass_kg"].size])


def test_a_series_runs_side_by_side_and_a_stopped_one_resumes(tmp_path, capfd):
    """run_series with jobs = 2 gives the summaries of the same runs one after the other; with resume a series keeps
    its complete runs and runs again only the missing one, not a run left half-written (.partial) nor a run
    directory of another scenario."""
    import shutil

    from vtap_hourglass.series import collect_run_summaries, finished_run, run_series, series_plan

    s = load_hourglass(tiny(**{"count: 300": "count: 120", "duration_s: 1.0": "duration_s: 0.06"}))

    def figures(entries):
        return [{k: v for k, v in e.items() if k not in ("wall_time_s", "files")} for e in entries]

    alone = run_series(s, seeds=2, out_dir=tmp_path / "alone", threads=1)
    side = run_series(s, seeds=2, out_dir=tmp_path / "side", threads=2, jobs=2)
    err = capfd.readouterr().err
    assert "2 runs, 2 side by side (1 thread(s) each)" in err and "2/2 runs done" in err
    assert "run 1/2 tiny_hourglass seed 2: fill" in err  # the workers' status lines
    assert figures(side) == figures(alone) and [e["seed"] for e in side] == [2, 3]
    assert figures(collect_run_summaries(tmp_path / "side")) == figures(side)  # read back from the files
    (first, first_dir), (second, second_dir) = series_plan(s, 2, tmp_path / "side")
    assert first_dir == tmp_path / "side" / "tiny_hourglass" / "seed_2" and finished_run(first, first_dir)
    assert finished_run(second, first_dir) is None  # another seed's directory is not this run's
    # run 2 stopped while writing: its files sit in seed_3.partial, and are not a finished run
    shutil.move(second_dir, second_dir.with_name("seed_3.partial"))
    assert [e["seed"] for e in collect_run_summaries(tmp_path / "side")] == [2]
    kept = (first_dir / "summary.yaml").stat().st_mtime_ns
    written = []
    resumed = run_series(s, seeds=2, out_dir=tmp_path / "side", threads=1, jobs=2, resume=True,
                         on_run_done=written.append)
    assert written == [second_dir]  # the run written now, not the one resumed
    err = capfd.readouterr().err
    assert "1/2 runs of tiny_hourglass already in" in err and "1/1 runs done" not in err  # one left: run here
    assert figures(resumed) == figures(alone)
    assert (first_dir / "summary.yaml").stat().st_mtime_ns == kept  # not run again
    assert (second_dir / "summary.yaml").is_file() and not second_dir.with_name("seed_3.partial").exists()
    # more seeds in the same directory: the two finished runs are kept, only the third is run
    more = run_series(s, seeds=3, out_dir=tmp_path / "side", threads=1, resume=True, on_run_done=written.append)
    assert written == [second_dir, tmp_path / "side" / "tiny_hourglass" / "seed_4"]  # one at a time, too
    assert "2/3 runs of tiny_hourglass already in" in capfd.readouterr().err
    assert figures(more[:2]) == figures(alone) and [e["seed"] for e in more] == [2, 3, 4]
    assert (first_dir / "summary.yaml").stat().st_mtime_ns == kept
    fewer = run_series(s, seeds=1, out_dir=tmp_path / "side", threads=1, resume=True)  # fewer: nothing to run
    assert figures(fewer) == figures(alone[:1]) and "1/1 runs of tiny_hourglass already in" in capfd.readouterr().err
    with pytest.raises(ValueError, match="jobs = 0"):
        run_series(s, jobs=0, out_dir=tmp_path / "x")


def test_turning_the_glass_reverses_the_flow():
    """A flip (0.05 s) after 0.04 s of discharge: the grains that had passed run back up through the orifice."""
    text = tiny(**{"count: 300": "count: 120", "duration_s: 1.0": "duration_s: 1.0",
                   "  discharge:": "  reversal: {at_time_s: 0.04, rotation_time_s: 0.05, run_after_s: 0.25}\n"
                                   "  discharge:"})
    run = run_hourglass(load_hourglass(text), threads=0)
    names = [p.name for p in run.phases]
    assert names == ["discharge", "turn", "after_turn"]
    rec = run.records
    turn = run.phase("turn")
    at_turn_end = int(rec["net_count"][np.searchsorted(rec["t_s"], turn.end_s)])
    assert at_turn_end > 0
    assert rec["net_count"][-1] < at_turn_end  # net crossings went back up after the turn
    assert rec["turn_angle_rad"][-1] == pytest.approx(math.pi)


def _summary(ratio: float, rate_kgps: float | None, clogged: bool, seed: int = 1, deviation: float = 0.02):
    """A run summary as analysis.summary writes it (only the fields the checks read)."""
    d = 4e-3
    steady = None if rate_kgps is None else {
        "rate_kgps": rate_kgps, "r_squared": 0.999, "complete": True, "max_relative_deviation": deviation,
        "part_rates_kgps": [rate_kgps * (1 + deviation), rate_kgps, rate_kgps, rate_kgps * (1 - deviation)],
        "level_start_m": 0.06, "level_end_m": 0.03}
    return {"scenario": f"p{ratio:g}", "seed": seed, "orifice_diameter_m": ratio * d, "mean_grain_diameter_m": d,
            "orifice_to_grain_ratio": ratio, "cylinder_diameter_m": 0.048, "bulk_density_kgpm3": 1400.0,
            "clogged": clogged, "clog_events": [], "phases": [{"name": "discharge", "steady": steady}],
            "grains": 600, "counted_grains": 20 + seed if clogged else 600}


def test_validation_checks_on_known_summaries(tmp_path):
    """The plain check functions `vtap validate` calls: pass on law-made, steady, sharply clogging data; fail when
    the statistics cannot separate the two sides of D0/d = 5; each writes its plot."""
    from vtap_hourglass import checks

    d = 4e-3
    runs = [_summary(r, beverloo_rate_kgps(r * d, d, 0.6, 1.6, 1400.0), clogged=False) for r in (4, 5, 6, 8)]
    runs += [_summary(3, None, clogged=True, seed=k) for k in range(5)]
    runs += [_summary(6, 0.1, clogged=False, seed=k + 10) for k in range(4)]
    c_res, k_res = checks.beverloo_checks(runs[:4], tmp_path)
    assert c_res.passed and k_res.passed
    assert c_res.measured == pytest.approx(0.6, rel=1e-9) and k_res.measured == pytest.approx(1.6, rel=1e-9)
    steady = checks.steady_flow_check(runs, tmp_path)
    assert steady.passed and steady.measured == pytest.approx(0.02)
    assert not checks.steady_flow_check([_summary(6, 0.1, False, deviation=0.2)], tmp_path).passed
    clog = checks.clogging_check(runs, tmp_path)  # 5/6 below 5 (D0/d = 3 and 4), 0/7 at or above
    assert clog.passed and clog.measured == pytest.approx(5 / 6)
    weak = checks.clogging_check([_summary(3, None, True), _summary(6, 0.1, False)], tmp_path)
    assert not weak.passed  # 1/1 vs 0/1: the Wilson intervals overlap
    # vtap validate's comparison: the gap between the intervals, positive exactly when clogging_check passes
    from vtap_hourglass.statistics import wilson_interval
    from vtap_hourglass.validation import clogging_comparison

    split = checks.clog_split(runs)
    assert (split.below.clogged, split.below.runs, split.above.clogged, split.above.runs) == (5, 6, 0, 7)
    assert split.gap == pytest.approx(wilson_interval(5, 6)[0] - wilson_interval(0, 7)[1]) and split.gap > 0
    assert clogging_comparison(split).passed and clogging_comparison(split).measured == pytest.approx(split.gap)
    weak_split = checks.clog_split([_summary(3, None, True), _summary(6, 0.1, False)])
    assert weak_split.gap < 0 and not clogging_comparison(weak_split).passed
    assert checks.clog_split([_summary(6, 0.1, False)]) is None and not clogging_comparison(None).passed
    from vtap_hourglass.validation import avalanche_note

    assert avalanche_note(runs[4:7] + runs[9:11]).endswith("D0/d 3: 20, 21, 22; D0/d 6: >= 600, >= 600")
    for r in (c_res, steady, clog):
        assert pathlib.Path(r.plot_path).stat().st_size > 0 and r.source and r.tolerance


def test_rekey_series_moves_a_validation_run_written_before_the_new_fields(tmp_path):
    from vtap_hourglass.validation import rekey_series, series_directory

    clogging = load_hourglass(REPO / "scenarios" / "hourglass" / "clogging.yaml")
    point = clogging.sweep_points()[0].with_seed(2)
    old_text = "".join(line for line in point.to_yaml().splitlines(keepends=True)
                       if line.strip() not in ("sampling: mixture", "speed_quantile: 1.0"))
    assert old_text != point.to_yaml() and load_hourglass(old_text) == point
    old_run = tmp_path / "hourglass" / "clogging-0123456789abcdef" / point.name / "seed_2"
    old_run.mkdir(parents=True)
    (old_run / "scenario.yaml").write_text(old_text)
    (old_run / "summary.yaml").write_text("seed: 2\n")
    wrong = tmp_path / "hourglass" / "clogging-fedcba9876543210" / point.name / "seed_3"  # its seed is 2: not moved
    wrong.mkdir(parents=True)
    (wrong / "scenario.yaml").write_text(old_text)
    moved = rekey_series(tmp_path, REPO / "scenarios")
    new_run = series_directory(tmp_path, "clogging", clogging) / point.name / "seed_2"
    assert moved == [(old_run, new_run)]
    assert (new_run / "scenario.yaml").read_text() == point.to_yaml() and (new_run / "summary.yaml").is_file()
    assert not old_run.parent.parent.exists() and (wrong / "scenario.yaml").is_file()


def test_carry_series_moves_the_runs_of_another_engine_once_one_gives_the_same_summary(tmp_path):
    # vtap_hourglass.validation.carry_series on a stand-in scenario directory: the series' runs, kept under another
    # engine build's key, move to this build's once the quickest, run again, gave the same summary.
    from vtap_hourglass.series import run_series
    from vtap_hourglass.validation import CARRIED_FILE, SERIES, carry_series, series_directory

    small = tiny(**{"count: 300": "count: 120", "duration_s: 1.0": "duration_s: 0.06"})
    scenarios = tmp_path / "scenarios" / "hourglass"
    scenarios.mkdir(parents=True)
    names = sorted({name for mode in SERIES.values() for name, _ in mode.values()})
    for name in names:
        (scenarios / f"{name}.yaml").write_text(small.replace("name: tiny_hourglass", f"name: {name}"))
    name = names[0]
    s = load_hourglass(scenarios / f"{name}.yaml")
    old = series_directory(tmp_path / "cache", name, s, "0.0.0+old")
    run_series(s, seeds=1, out_dir=old, threads=1)
    summary = (old / name / "seed_2" / "summary.yaml").read_text()
    (old / name / "seed_2" / "summary.yaml").write_text(summary.replace("grains: 120", "grains: 121"))
    with pytest.raises(RuntimeError, match="its summary differs: nothing carried"):
        carry_series(tmp_path / "cache", tmp_path / "scenarios", "0.0.0+old", "test")
    assert old.is_dir() and not series_directory(tmp_path / "cache", name, s).exists()
    (old / name / "seed_2" / "summary.yaml").write_text(summary)
    out = carry_series(tmp_path / "cache", tmp_path / "scenarios", "0.0.0+old", "the change touches only X")
    new = series_directory(tmp_path / "cache", name, s)
    assert out["verified"] == [str((old / name / "seed_2").relative_to(tmp_path / "cache"))]
    assert not old.exists() and (new / name / "seed_2" / "summary.yaml").read_text() == summary
    assert yaml.safe_load((new / CARRIED_FILE).read_text())["because"] == "the change touches only X"


def test_validation_series_runs_record_the_code_that_made_them(tmp_path):
    # The runs `vtap validate` makes for a series say which code made their files (made_by.yaml); runs found in the
    # cache keep what they say, and the checks' note counts the runs of this code, of other code, of none recorded.
    from vtap_hourglass import validation
    from vtap_validate.provenance import code_version
    from vtap_validate.registry import QUICK, Context
    from vtap_validate.run_cache import RunCache

    name, _ = validation.SERIES[QUICK]["sweep"]
    scenarios = tmp_path / "scenarios" / "hourglass"
    scenarios.mkdir(parents=True)
    small = tiny(**{"count: 300": "count: 120", "duration_s: 1.0": "duration_s: 0.06"})
    (scenarios / f"{name}.yaml").write_text(small.replace("name: tiny_hourglass", f"name: {name}"))
    ctx = Context(mode=QUICK, cache=RunCache(tmp_path / "cache", threads=1), scenarios_dir=tmp_path / "scenarios",
                  out_dir=tmp_path / "out")
    current = code_version(validation.HOURGLASS_RUN_CODE)
    (summary,) = validation._series(ctx, "sweep")
    made_by = pathlib.Path(summary["files"]["summary"]).parent / validation.MADE_BY_FILE
    assert yaml.safe_load(made_by.read_text())["run_code"] == current == validation.run_code_of(summary)
    assert validation.made_by_note([summary], "x").endswith(f"this page's is {current}; 1 of 1 runs were made by it")

    made_by.write_text(yaml.safe_dump({"run_code": "0123456789ab"}))
    (again,) = validation._series(ctx, "sweep")  # found in the cache: not run again, its record left as it was
    assert validation.run_code_of(again) == "0123456789ab"
    made_by.unlink()
    note = validation.made_by_note([again, summary], "hourglass_beverloo")
    assert "0 of 2 runs were made by it; 2 before runs recorded their code" in note
    assert note.endswith("(`vtap validate --check hourglass_beverloo --no-reuse` runs them again)")
    made_by.write_text(yaml.safe_dump({"run_code": "0123456789ab"}))
    assert "; by other code: 0123456789ab (2) (`vtap validate" in validation.made_by_note([again, summary], "x")
