"""An experiment kept at any step (World.save + Experiment.state, the state through JSON) and taken back in another
object steps on bit for bit as the uninterrupted one: in the middle of a pour in batches (right after a batch was
placed onto the bed), and in the middle of a plate program's chunk with readings still ahead."""
import json
import pathlib

import numpy as np
import pytest
import yaml

import vtap_scenario
from vtap_sim.experiment import POURING, READY, Experiment, PourFinished, ProgramFinished, Reading
from vtap_sim.plate_commands import PlateChunk
from vtap_tapper.plate_plan import plan_chunk, split_step

REPO = pathlib.Path(__file__).resolve().parents[3]
TINY = yaml.safe_load((REPO / "scenarios" / "tiny.yaml").read_text())
BATCH = 700  # steps per advance(): not a multiple of the settle check, so a checkpoint falls between checks


def staged(count=90):
    return vtap_scenario.from_mapping({**TINY, "fill": {**TINY["fill"], "count": count,
                                                          "stages": {"count": 3, "max_interval_s": 0.1}}})


def kept_and_taken_back(exp, path):
    """exp saved to path and restored in a new Experiment (its state through JSON, as a file would carry it)."""
    exp.world.save(str(path))
    state = json.loads(json.dumps(exp.state()))
    return Experiment.from_checkpoint(exp.scenario, str(path), threads=2, state=state)


def pour_to_the_end(exp):
    events = []
    while exp.mode == POURING:
        events += exp.advance(BATCH).events
    return events


def same_world(a, b):
    for name in ("positions", "velocities", "angular_velocities", "radii"):
        assert np.array_equal(np.asarray(getattr(a.world, name)), np.asarray(getattr(b.world, name))), name
    assert a.time_s == b.time_s and a.world.step_count == b.world.step_count


def test_a_pour_kept_between_batches_settles_as_the_uninterrupted_one(tmp_path):
    s = staged()
    reference = Experiment(s, threads=1)
    reference.start_pour()
    end = pour_to_the_end(reference)[-1]

    exp = Experiment(s, threads=1)
    exp.start_pour()
    while exp.pour_batches()[0] < 2:  # kept right after the second batch was placed, the third still to come
        exp.advance(BATCH)
    assert exp.mode == POURING and exp.pour_batches() == (2, 3)
    back = kept_and_taken_back(exp, tmp_path / "pouring.vtap")
    assert back.mode == POURING and back.pour_batches() == (2, 3) and back.pour_grains() == (60, 90)
    resumed = pour_to_the_end(back)[-1]
    assert isinstance(resumed, PourFinished) and resumed.settled
    assert resumed.message == end.message and resumed.state.time_s == end.state.time_s
    assert resumed.state.bulk_packing_fraction == end.state.bulk_packing_fraction
    same_world(reference, back)


def program(exp, taps=3):
    p = exp.scenario.tap_profile()
    chunks = [plan_chunk(p, exp.time_s, first, n) for first, n in split_step(1, taps, 2)]
    return [PlateChunk("prog", i, c.t_s, c.z_m, c.vz_mps, c.horizon_s, c.reading_tap_index, c.reading_t_s,
                       i == len(chunks) - 1) for i, c in enumerate(chunks)]


def tap_to_the_end(exp):
    readings = {}
    while True:
        result = exp.advance(BATCH)
        readings.update({ev.tap_index: ev.state for ev in result.events if isinstance(ev, Reading)})
        if any(isinstance(ev, ProgramFinished) for ev in result.events):
            return readings


def test_a_program_kept_inside_a_chunk_reads_as_the_uninterrupted_one(tmp_path):
    s = vtap_scenario.from_mapping({**TINY, "fill": {**TINY["fill"], "count": 50}})
    exp = Experiment(s, threads=1)
    exp.start_pour()
    pour_to_the_end(exp)
    exp.world.save(str(tmp_path / "poured.vtap"))
    reference = Experiment.from_checkpoint(s, str(tmp_path / "poured.vtap"), threads=1)
    for c in program(reference):
        reference.plate.submit(c, reference.time_s)
    expected = tap_to_the_end(reference)

    for c in program(exp):
        exp.plate.submit(c, exp.time_s)
    early = {}
    while 2 not in early:  # into the second chunk (taps 3 ahead): readings and a chunk still queued
        early.update({ev.tap_index: ev.state for ev in exp.advance(BATCH).events if isinstance(ev, Reading)})
    assert exp.plate.state()["readings"] and exp.container_vz_mps != 0.0  # mid-tap, readings ahead
    back = kept_and_taken_back(exp, tmp_path / "tapping.vtap")
    assert back.mode == READY and back.plate.describe() == exp.plate.describe()
    late = tap_to_the_end(back)
    assert sorted({**early, **late}) == sorted(expected) == [0, 1, 2, 3]
    for k, state in {**early, **late}.items():
        assert state.time_s == expected[k].time_s
        assert state.bulk_packing_fraction == expected[k].bulk_packing_fraction
        assert state.apparent_density_kgpm3 == expected[k].apparent_density_kgpm3
    same_world(reference, back)


def test_a_pour_of_another_fill_is_not_kept():
    s = staged()
    exp = Experiment(s, threads=1)
    exp.start_pour(fill=vtap_scenario.from_mapping({**TINY, "fill": {**TINY["fill"], "count": 30}}).fill)
    with pytest.raises(ValueError, match="another fill than the scenario's"):
        exp.state()
