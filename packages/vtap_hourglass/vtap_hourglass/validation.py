"""The hourglass checks inside `vtap validate` (vtap_validate.registry imports this module when it is installed).

Quick mode runs the scaled series (scenarios/hourglass/orifice_sweep.yaml, one seed; clogging.yaml, 8 seeds: about
2-3 hours on 2 shared cores), full mode the bigger sweep (orifice_sweep_full.yaml) and 20 seeds of clogging. Each
run is simulated once per scenario content and engine version: a series' runs are kept under <run cache>/hourglass/
<scenario>-<hash of the scenario's normal form and engine version>/<orifice>/seed_<n>/ and analysed again from their
files afterwards (as `vtap hourglass --reanalyse` does), so a second `vtap validate` takes seconds. The seed count is
not in the key: full mode's 20 seeds start from quick mode's 8. With --jobs the runs go side by side; a series stopped
part way keeps its finished runs and the next `vtap validate` runs only the others (run_series with resume). Each run
made here records the Python code that made its files beside them (made_by.yaml: HOURGLASS_RUN_CODE's digest, as
vtap_validate records a tapped run's), not part of the key: the checks say how many runs other code made. The
checks themselves are vtap_hourglass.checks (Beverloo C and k, steady flow, clogging).
"""
from __future__ import annotations

import hashlib
import math
from pathlib import Path
from typing import Dict, List, Sequence

from vtap_hourglass import checks
from vtap_validate.comparison import Expectation, at_least, compare
from vtap_validate.registry import FULL, QUICK, Check, Context, Outcome
from vtap_validate.provenance import code_version, engine_version

# Clogging seeds: with D0/d = 4 not jamming within the ~320 grains a run lets through (Zuriguel et al. 2005: the
# mean avalanche grows steeply towards D0/d ~ 4.9), the pooled Wilson intervals can only part from 6 seeds per
# orifice on (3/6 vs 0/6 overlap; 6/12 vs 0/12 part by 0.01); 8 leave room for one stray run (8/16 vs 0/16 part by
# 0.09).
SERIES = {QUICK: {"sweep": ("orifice_sweep", 1), "clogging": ("clogging", 8)},
          FULL: {"sweep": ("orifice_sweep_full", 1), "clogging": ("clogging", 20)}}

# The Python code that makes a run's files (filling, opening, the discharge and its clog stop, turning the glass,
# writing); the analysis is not in it: it is done again from the files on every read.
HOURGLASS_RUN_CODE = {
    "vtap_engine": None,
    "vtap_scenario": None,
    "vtap_sim": ("world_builder.py",),
    "vtap_hourglass": ("runner.py", "glass.py", "filling.py", "opening.py", "reversal.py", "clogs.py", "outputs.py",
                       "series.py"),
}
MADE_BY_FILE = "made_by.yaml"
NOT_RECORDED = "not recorded"


def series_directory(cache_directory: Path, name: str, scenario, engine: str = "") -> Path:
    """Where a series' runs are kept: keyed by the scenario's normal form and the engine version (this build's
    unless `engine` is given), so a changed scenario file does not reuse the old file's runs; a run's seed is its
    own subdirectory, so series of more seeds reuse the runs of fewer (run_series' resume checks each run's
    scenario before reusing it)."""
    text = f"{scenario.to_yaml()}\nengine {engine or engine_version()}"
    return Path(cache_directory) / "hourglass" / f"{name}-{hashlib.sha256(text.encode()).hexdigest()[:16]}"


def rekey_series(cache_directory: Path, scenarios_dir: Path) -> List[tuple]:
    """After a schema change whose new fields' defaults keep the old behaviour (see run_cache.rekey): move the runs
    of each validation series into the directory the current schema keys it by, with its scenario.yaml in the
    current normal form, if that is exactly the run the current scenario file plans (same point, same seed);
    other runs stay. Returns (old run directory, new run directory) pairs."""
    import shutil

    from vtap_scenario import ScenarioError, load_hourglass

    moved = []
    names = sorted({name for mode in SERIES.values() for name, _ in mode.values()})
    for name in names:
        scenario = load_hourglass(Path(scenarios_dir) / "hourglass" / f"{name}.yaml")
        target = series_directory(cache_directory, name, scenario)
        points = {p.name: p for p in scenario.sweep_points()}
        for old in sorted((Path(cache_directory) / "hourglass").glob(f"{name}-*")):
            if old == target or not old.is_dir():
                continue
            for run_file in sorted(old.glob("*/seed_*/scenario.yaml")):
                run_dir = run_file.parent
                try:
                    run = load_hourglass(run_file.read_text(encoding="utf-8"))
                except ScenarioError:
                    continue
                point = points.get(run_dir.parent.name)
                if point is None or run_dir.name != f"seed_{run.seed}" or run != point.with_seed(run.seed):
                    continue
                new_dir = target / run_dir.parent.name / run_dir.name
                if new_dir.exists():
                    continue
                run_file.write_text(run.to_yaml(), encoding="utf-8")
                new_dir.parent.mkdir(parents=True, exist_ok=True)
                shutil.move(str(run_dir), str(new_dir))
                moved.append((run_dir, new_dir))
            if not any(old.glob("*/seed_*/scenario.yaml")):
                shutil.rmtree(old)
    return moved


CARRIED_FILE = "engine_carried.yaml"


def _summary_text(summary: Dict) -> str:
    """A run summary as comparable text, its wall time and file paths aside (as JSON: a NaN is a NaN)."""
    import json

    return json.dumps({k: v for k, v in summary.items() if k not in ("wall_time_s", "files")}, sort_keys=True,
                      default=str)


def carry_series(cache_directory: Path, scenarios_dir: Path, from_engine: str, because: str,
                 verify: int = 1) -> Dict[str, List[str]]:
    """After an engine change that provably leaves the hourglass runs' steps unchanged (see
    vtap_validate.run_cache.carry_to_this_engine): move each validation series' runs of engine build from_engine to
    this build's directory, once `verify` of them (the quickest) have been run again with this build and gave the
    same summary (wall time aside). The moved directory holds engine_carried.yaml (the build, `because`, the runs
    run again). RuntimeError, moving nothing, if a run run again differs. Returns {"carried", "verified"}."""
    import shutil
    import tempfile

    import yaml

    from vtap_hourglass.series import finished_run, run_one, series_plan
    from vtap_scenario import load_hourglass

    moves, runs = [], []
    names = sorted({name for mode in SERIES.values() for name, _ in mode.values()})
    for name in names:
        scenario = load_hourglass(Path(scenarios_dir) / "hourglass" / f"{name}.yaml")
        old = series_directory(cache_directory, name, scenario, from_engine)
        new = series_directory(cache_directory, name, scenario)
        if not old.is_dir() or new.exists():
            continue
        moves.append((old, new))
        seeds = max((int(d.name.removeprefix("seed_")) for d in old.glob("*/seed_*") if d.is_dir()), default=0)
        for run, run_dir in series_plan(scenario, seeds, old):
            done = finished_run(run, run_dir)
            if done is not None:
                runs.append((done.get("wall_time_s", 0.0), run, run_dir, done))
    verified = []
    with tempfile.TemporaryDirectory(prefix="vtap-carry-") as scratch:
        for _, run, run_dir, done in sorted(runs, key=lambda r: r[0])[:verify]:
            scratch_dir = Path(scratch) / run_dir.parent.name / run_dir.name
            run_one(run, scratch_dir, threads=1)
            again = finished_run(run, scratch_dir)  # read back from its files, as the stored run is
            if _summary_text(again) != _summary_text(done):
                raise RuntimeError(f"{run_dir}: run again with this engine, its summary differs: nothing carried")
            verified.append(str(run_dir.relative_to(cache_directory)))
    for old, new in moves:
        shutil.move(str(old), str(new))
        (new / CARRIED_FILE).write_text(yaml.safe_dump({"from_engine": from_engine, "because": because,
                                                        "verified_by": verified}), encoding="utf-8")
    return {"carried": [f"{old.name} -> {new.name}" for old, new in moves], "verified": verified}


def _series(ctx: Context, which: str) -> List[Dict]:
    """The run summaries of one series, simulated once per scenario content and engine version; the runs made now
    record the code that made them (MADE_BY_FILE)."""
    import yaml

    from vtap_hourglass.series import StatusLines, run_series
    from vtap_scenario import load_hourglass

    name, seeds = SERIES[ctx.mode][which]
    scenario = load_hourglass(ctx.scenarios_dir / "hourglass" / f"{name}.yaml")
    out = series_directory(ctx.cache.directory, name, scenario)
    # run_series says how many of the runs it found finished (with resume) and runs the others
    print(f"  hourglass: {name} ({len(scenario.sweep_points())} orifices x {seeds} seed(s)) in {out}", flush=True)
    made_by = yaml.safe_dump({"run_code": code_version(HOURGLASS_RUN_CODE), "engine_version": engine_version()})
    # resumed: a series stopped part way keeps its finished runs (each run's directory is complete or absent)
    summaries = run_series(scenario, seeds=seeds, out_dir=out, threads=ctx.cache.threads, jobs=ctx.cache.jobs,
                           resume=ctx.cache.reuse, progress=StatusLines(prefix="vtap validate: hourglass"),
                           on_run_done=lambda run_dir: (run_dir / MADE_BY_FILE).write_text(made_by, encoding="utf-8"))
    return summaries


def run_code_of(summary: Dict) -> str:
    """The code that made a series' run (MADE_BY_FILE beside its files), or NOT_RECORDED."""
    import yaml

    path = Path(summary["files"]["summary"]).parent / MADE_BY_FILE
    return yaml.safe_load(path.read_text(encoding="utf-8"))["run_code"] if path.is_file() else NOT_RECORDED


def made_by_note(summaries: Sequence[Dict], check: str) -> str:
    """How many of the series' runs this code made, which other code made others, how many recorded none."""
    current = code_version(HOURGLASS_RUN_CODE)
    codes = [run_code_of(s) for s in summaries]
    other = sorted({c for c in codes if c not in (current, NOT_RECORDED)})
    text = (f"run code (vtap_hourglass.validation.HOURGLASS_RUN_CODE, recorded with each run, not part of its key): "
            f"this page's is {current}; {codes.count(current)} of {len(codes)} runs were made by it")
    if other:
        text += "; by other code: " + ", ".join(f"{c} ({codes.count(c)})" for c in other)
    if NOT_RECORDED in codes:
        text += f"; {codes.count(NOT_RECORDED)} before runs recorded their code"
    if codes.count(current) < len(codes):
        text += f" (`vtap validate --check {check} --no-reuse` runs them again)"
    return text


def _comparison(result: checks.CheckResult, low: float, high: float):
    return compare(result.name.removeprefix("hourglass: "), None if math.isnan(result.measured) else result.measured,
                   Expectation("range", result.source, low=low, high=high), note=result.tolerance)


def _outcome(results: Sequence[checks.CheckResult], ranges: Sequence[tuple]) -> Outcome:
    outcome = Outcome()
    for result, (low, high) in zip(results, ranges, strict=True):
        outcome.comparisons.append(_comparison(result, low, high))
        if result.plot_path and Path(result.plot_path) not in outcome.plots:
            outcome.plots.append(Path(result.plot_path))
    return outcome


def _beverloo(ctx: Context) -> Outcome:
    summaries = _series(ctx, "sweep")
    out = ctx.out_dir / "hourglass"
    out.mkdir(parents=True, exist_ok=True)
    results = checks.beverloo_checks(summaries, out) + [checks.steady_flow_check(summaries, out)]
    # steady_flow_check: measured = the worst relative deviation, accepted up to its tolerance
    outcome = _outcome(results, [checks.C_RANGE, checks.K_RANGE, (0.0, checks.STEADY_TOLERANCE)])
    outcome.notes.append(made_by_note(summaries, "hourglass_beverloo"))
    return outcome


def _clogging(ctx: Context) -> Outcome:
    summaries = _series(ctx, "clogging")
    out = ctx.out_dir / "hourglass"
    out.mkdir(parents=True, exist_ok=True)
    result = checks.clogging_check(summaries, out)
    outcome = Outcome()
    outcome.comparisons.append(clogging_comparison(checks.clog_split(summaries)))
    outcome.notes.append(avalanche_note(summaries))
    outcome.notes.append(made_by_note(summaries, "hourglass_clogging"))
    if result.plot_path:
        outcome.plots.append(Path(result.plot_path))
    return outcome


def avalanche_note(summaries: Sequence[Dict]) -> str:
    """Per D0/d, the grains each run let through: before its lasting clog (the avalanche, Zuriguel et al.'s s), or
    in all, for a run that did not clog (s is larger: censored by the fill and the window)."""
    from vtap_hourglass.series import ended_clogged

    by: Dict[float, List[str]] = {}
    for s in summaries:
        passed = int(s["counted_grains"])
        by.setdefault(round(float(s["orifice_to_grain_ratio"]), 6), []).append(
            f"{passed}" if ended_clogged(s) else f">= {passed}")
    return ("grains through the orifice per run (a clogged run's avalanche; '>=' a run that did not clog, out of "
            f"{summaries[0]['grains'] if summaries else 0}): "
            + "; ".join(f"D0/d {r:g}: {', '.join(v)}" for r, v in sorted(by.items())))


def clogging_comparison(split):
    """The clogging check as one comparison: the 95 % Wilson intervals below and at or above D0/d = 5 must be
    disjoint, i.e. the low end below minus the high end above must be positive (clogging_check's verdict)."""
    r = checks.CLOG_SPLIT_RATIO
    quantity = f"clogging: Wilson low end below D0/d {r:g} minus high end at or above (> 0: disjoint)"
    if split is None:
        return compare(quantity, None, at_least(0.0, checks.CLOG_SOURCE), note=f"needs runs on both sides of {r:g}")
    return compare(quantity, split.gap, at_least(0.0, checks.CLOG_SOURCE),
                   note=f"{split.text()}; p(below) - p(at or above) = {split.difference:.2f}")


BEVERLOO_DOC = f"""The discharge of an hourglass through orifices of D0/d = 3, 4, 5 and 6 (quick mode:
scenarios/hourglass/orifice_sweep.yaml, 1800 glass beads of 4 mm, E softened to 5 MPa, in a 48 mm glass with 60 deg
cones, one seed per orifice; full mode: orifice_sweep_full.yaml). The Beverloo law
W = C rho_b sqrt(g) (D0 - k d)^(5/2) is fitted to the steady rates of the orifices at
D0/d >= {checks.BEVERLOO_MIN_RATIO:g} (narrower ones flow intermittently): C must lie in
{checks.C_RANGE[0]:g}-{checks.C_RANGE[1]:g} and k in {checks.K_RANGE[0]:g}-{checks.K_RANGE[1]:g}. The flow must be
steady while the fill height falls, for D0/d > {checks.STEADY_MIN_RATIO:g} with a complete window: each of four
equal-time parts of the steady window within {checks.STEADY_TOLERANCE * 100:g} % of the window's rate (a part holds ~300
grains: ~6 % from counting alone). The runs and their flow curves: docs/hourglass.md.

Sources: {checks.BEVERLOO_SOURCE}; {checks.STEADY_SOURCE}."""

CLOGGING_DOC = f"""The fraction of runs whose orifice jams for good (no grain for 0.1 s while grains remain above, not
resumed within 0.3 s) at D0/d = 3, 4, 5 and 6 (scenarios/hourglass/clogging.yaml: 600 grains of 4 mm glass, at most
1 s of flow; {SERIES[QUICK]["clogging"][1]} seeds per orifice in quick mode, {SERIES[FULL]["clogging"][1]} in full
mode). The runs below D0/d = {checks.CLOG_SPLIT_RATIO:g} and those at or above it are pooled: the 95 % Wilson interval
below must lie wholly above the one at or above. A run's chance to jam grows with the grains it lets through, which
the fill and the window bound (600 grains, 1 s): the grains each run passed are listed with the verdict.

Source: {checks.CLOG_SOURCE}."""


def validation_checks() -> List[Check]:
    return [
        Check("hourglass_beverloo", "Hourglass: Beverloo law (C, k) and steady flow while the fill height falls",
              (QUICK, FULL), _beverloo, BEVERLOO_DOC),
        Check("hourglass_clogging", "Hourglass: clogging probability rises sharply below D0/d ~ 5",
              (QUICK, FULL), _clogging, CLOGGING_DOC),
    ]
