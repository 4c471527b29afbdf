"""A pour in batches (fill.stages): the same grains as a pour from one column, each later batch placed just above the
bed once the one before has fallen, the time step set for the smallest grain of all batches."""
import math
import pathlib

import numpy as np
import pytest
import yaml

import vtap_scenario
from vtap_scenario import FieldError, ScenarioError
from vtap_sim import world_builder
from vtap_sim.experiment import POURING, Experiment, PourFinished

REPO = pathlib.Path(__file__).resolve().parents[3]
TINY = yaml.safe_load((REPO / "scenarios" / "tiny.yaml").read_text())


def scenario(stages=None, count=120, container=None):
    fill = {**TINY["fill"], "count": count}
    if stages is not None:
        fill["stages"] = stages
    return vtap_scenario.from_mapping({**TINY, "fill": fill, "container": {**TINY["container"], **(container or {})}})


def pour_watching_batches(s):
    """Pour; at each batch placed: (sim time, grains before, top of the bed before [m], lowest bottom of the new
    grains [m]); and the PourFinished event."""
    exp = Experiment(s, threads=1)
    exp.start_pour()
    placed, events = [], []
    while exp.mode == POURING:
        n_before = exp.world.n_particles
        top_before = float(np.max(np.asarray(exp.world.positions)[:, 2] + np.asarray(exp.world.radii)))
        events += exp.advance(2000).events
        if exp.world.n_particles > n_before and exp.mode == POURING:
            xyz, r = np.asarray(exp.world.positions), np.asarray(exp.world.radii)
            old_top = float(np.max(xyz[:n_before, 2] + r[:n_before]))
            assert old_top <= top_before + 1e-3  # the bed did not rise while the batch was placed
            placed.append((exp.time_s, n_before, old_top, float(np.min(xyz[n_before:, 2] - r[n_before:]))))
    assert isinstance(events[-1], PourFinished)
    return exp, placed, events[-1]


def test_a_pour_in_batches_places_each_batch_above_the_bed_after_the_one_before_has_fallen():
    s = scenario({"count": 3, "gap_m": 0.004})
    exp, placed, end = pour_watching_batches(s)
    assert end.settled and "after the last of 3 batches" in end.message, end.message
    assert [n for _, n, _, _ in placed] == [40, 80]  # 120 grains in three batches of 40, in the sampled order
    assert exp.world.n_particles == 120 and exp.pour_batches() == (0, 0)
    for _, _, old_top, new_bottom in placed:
        assert new_bottom >= old_top + 0.004 - 1e-12  # the column starts gap_m above the highest grain
    g = s.gravity_mps2
    first_column_m = world_builder.plan_fill(s).column_top_m
    assert placed[0][0] >= math.sqrt(2 * (first_column_m + 0.004) / g)  # not before batch 1 could have landed
    assert placed[1][0] - placed[0][0] >= math.sqrt(2 * 0.004 / g)
    # the settle clock starts with the last batch: min_time_s after it at the earliest
    assert end.state.time_s - placed[1][0] >= s.fill.settle.min_time_s


def test_a_pour_in_batches_pours_the_grains_of_one_column_at_its_time_step_and_is_deterministic():
    one = Experiment(scenario(), threads=1)
    one.start_pour()
    staged = [Experiment(scenario({"count": 4}), threads=1) for _ in range(2)]
    for exp in staged:
        assert exp.start_pour() == 120 and exp.world.n_particles == 30 and exp.pour_batches() == (1, 4)
        assert exp.pour_grains() == (30, 120)
    # the smallest grain of the fill sets the stable limit, whichever batch holds it
    radii = np.asarray(one.world.radii)
    first = np.asarray(staged[0].world.radii)
    assert first.min() > radii.min()  # (this seed's smallest grain comes in a later batch)
    assert staged[0].world.dt_s == one.world.dt_s
    for exp in staged:
        while exp.mode == POURING:
            exp.advance(3000)
    assert np.array_equal(np.sort(staged[0].world.radii), np.sort(radii))
    assert np.array_equal(np.asarray(staged[0].world.positions), np.asarray(staged[1].world.positions))


def test_a_batch_waits_at_most_max_interval_s_for_a_still_bed():
    # a release speed no bed gets below: each next batch comes max_interval_s after the one before
    s = scenario({"count": 3, "release_speed_mps": 1e-9, "max_interval_s": 0.12})
    _, placed, end = pour_watching_batches(s)
    times = [0.0] + [t for t, _, _, _ in placed]
    assert all(0.12 <= b - a < 0.12 + 0.01 for a, b in zip(times[:-1], times[1:], strict=True)), times
    assert end.settled, end.message


def test_a_last_batch_that_cannot_fit_above_the_bed_is_rejected_at_load_naming_the_count():
    vtap_scenario.from_mapping({**TINY, "container": {**TINY["container"], "height_m": 0.021}})  # one column fits
    with pytest.raises(ScenarioError) as err:
        scenario({"count": 2}, container={"height_m": 0.021})
    assert err.value.field == "fill.stages.count" and err.value.allowed.startswith(">= "), str(err.value)
    assert "above container.height_m = 0.021 m" in str(err.value)
    enough = int(err.value.allowed.split()[-1])
    assert scenario({"count": enough}, container={"height_m": 0.021}).fill.stages.count == enough


def test_more_batches_than_grains_and_batches_in_an_hourglass_are_rejected():
    exp = Experiment(scenario({"count": 3}, count=2), threads=1)
    with pytest.raises(FieldError) as err:
        exp.start_pour()
    assert err.value.field == "fill.count" and "fill.stages.count = 3" in err.value.allowed
    assert exp.world.n_particles == 0
    text = (REPO / "scenarios" / "hourglass" / "uniform.yaml").read_text()
    data = yaml.safe_load(text)
    data["fill"]["stages"] = {"count": 2}
    with pytest.raises(ScenarioError) as err:
        vtap_scenario.load_hourglass(yaml.safe_dump(data))
    assert err.value.field == "fill.stages.count"
