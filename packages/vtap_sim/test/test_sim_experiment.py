"""The headless experiment on a very small bed: pour, tap by chunks, read; the physics ignores timing and batching."""
import pathlib

import numpy as np
import pytest
import yaml

import vtap_scenario
from vtap_scenario import FieldError
from vtap_sim import world_builder
from vtap_sim.experiment import POURING, READY, Experiment, PourFinished, ProgramFinished, Reading
from vtap_sim.plate_commands import PlateChunk
from vtap_tapper.plate_plan import plan_chunk, split_step

REPO = pathlib.Path(__file__).resolve().parents[3]
TINY = yaml.safe_load((REPO / "scenarios" / "tiny.yaml").read_text())


def scenario(**changes):
    data = {**TINY, **changes}
    return vtap_scenario.from_mapping(data)


SMALL = {"fill": {**TINY["fill"], "count": 50}}


def poured(s, batch=3000):
    exp = Experiment(s, threads=1)
    exp.start_pour()
    events = []
    while exp.mode == POURING:
        events += exp.advance(batch).events
    assert isinstance(events[-1], PourFinished) and events[-1].settled, events
    return exp


def tap(exp, taps, per_chunk, batch, late=False):
    """Run `taps` taps in chunks; late: each chunk only after the sim waits at the previous horizon."""
    p = exp.scenario.tap_profile()
    t0 = exp.time_s
    chunks = [plan_chunk(p, t0, first, n) for first, n in split_step(1, taps, per_chunk)]
    msgs = [PlateChunk("prog", i, c.t_s, c.z_m, c.vz_mps, c.horizon_s, c.reading_tap_index, c.reading_t_s,
                       i == len(chunks) - 1) for i, c in enumerate(chunks)]
    readings = {}
    pending = list(msgs)
    if not late:
        for m in pending:
            exp.plate.submit(m, exp.time_s)
        pending = []
    else:
        exp.plate.submit(pending.pop(0), exp.time_s)
    finished = False
    while not finished:
        result = exp.advance(batch)
        for ev in result.events:
            if isinstance(ev, Reading):
                readings[ev.tap_index] = (ev.t_s, ev.state)
            finished |= isinstance(ev, ProgramFinished)
        if result.steps == 0 and pending:
            assert exp.plate.waiting(exp.time_s)
            exp.plate.submit(pending.pop(0), exp.time_s)
    return readings, chunks


@pytest.fixture(scope="module")
def small():
    return scenario(**SMALL)


def test_pour_tap_and_read_at_the_commanded_times(small):
    exp = poured(small)
    assert exp.mode == READY and exp.world.n_particles == 50
    readings, chunks = tap(exp, 2, per_chunk=1, batch=5000)
    assert sorted(readings) == [0, 1, 2]
    commanded = dict(zip(sum((c.reading_tap_index for c in chunks), ()), sum((c.reading_t_s for c in chunks), ()),
                         strict=True))
    for k, (t_s, state) in readings.items():
        assert t_s == commanded[k]
        assert t_s <= state.time_s < t_s + exp.world.dt_s * 1.001  # the first step at or after the time
        assert state.particle_count == 50 and state.bed_height_m > 0 and 0 < state.bulk_packing_fraction < 0.75
    assert exp.container_z_m == 0.0 and exp.container_vz_mps == 0.0  # at rest after the program
    idle = exp.advance(1000)
    assert idle.steps == 0  # idle: the world is frozen


def test_same_chunks_same_curve_whatever_the_batching_and_the_arrival(small):
    a, _ = tap(poured(small, batch=3000), 2, per_chunk=1, batch=5000)
    b, _ = tap(poured(small, batch=777), 2, per_chunk=1, batch=313, late=True)
    curve = {k: (t, s.apparent_density_kgpm3, s.bulk_packing_fraction) for k, (t, s) in a.items()}
    assert curve == {k: (t, s.apparent_density_kgpm3, s.bulk_packing_fraction) for k, (t, s) in b.items()}


def test_a_fill_that_cannot_fit_is_rejected_naming_the_field():
    with pytest.raises(FieldError) as err:  # at load, by the scenario's feasibility check
        scenario(fill={**TINY["fill"], "count": 120, "column": {"height_m": 0.0049}})
    assert err.value.field == "fill.column.height_m"
    exp = Experiment(scenario(), threads=1)  # and by the engine's insertion, for a Pour goal's own fill
    fill = vtap_scenario.parse_fill({"material": "glass_softer", "count": 400})
    with pytest.raises(FieldError) as err:
        exp.start_pour(fill=fill)
    assert err.value.field == "fill.count" and exp.world.n_particles == 0


def test_a_time_step_above_the_stable_limit_is_rejected_at_load():
    limit = world_builder.critical_dt_s(scenario())
    with pytest.raises(FieldError) as err:
        world_builder.check_time_step(scenario(time_step={"dt_s": 2 * limit}))
    assert err.value.field == "time_step.dt_s" and "stable limit" in str(err.value)
    world_builder.check_time_step(scenario(time_step={"dt_s": 0.5 * limit}))
    exp = Experiment(scenario(**SMALL, time_step={"dt_s": 0.5 * limit}), threads=1)
    exp.start_pour()
    assert exp.world.dt_s == pytest.approx(0.5 * limit)
    assert np.isfinite(exp.measure(0).kinetic_energy_j)


def _pour_then_wait(s, wait_s=0.2):
    exp = Experiment(s, threads=1)
    exp.start_pour()
    events = []
    while exp.mode == POURING:
        events += exp.advance(5000).events
    at_settle = exp.measure(0)
    exp.world.step(int(round(wait_s / exp.world.dt_s)))
    return events[-1], at_settle, exp.measure(0)


def test_settle_waits_until_the_grains_have_landed_and_stayed_quiet():
    # The kinetic-energy criterion alone ends the tiny pour at ~0.094 s, while some grains still move at ~0.1 m/s
    # and the bed still compacts afterwards. With max_speed_mps and hold_time_s (the defaults: 0.05 m/s, 0.05 s)
    # it ends later, at rest, and the bed no longer changes.
    settle = TINY["fill"]["settle"]
    old = scenario(fill={**TINY["fill"], "settle": {**settle, "max_speed_mps": 100.0, "hold_time_s": 0.0}})
    old_end, old_state, old_later = _pour_then_wait(old)
    new_end, new_state, new_later = _pour_then_wait(scenario())
    assert old_end.settled and new_end.settled, (old_end.message, new_end.message)
    assert old_state.max_speed_mps >= 0.05  # ended while grains were still moving fast
    assert abs(old_later.bed_height_m - old_state.bed_height_m) > 5e-6
    assert new_state.time_s >= old_state.time_s + 0.05
    assert new_state.max_speed_mps < 0.05 and "since" in new_end.message
    assert abs(new_later.bed_height_m - new_state.bed_height_m) < 1e-6
    assert abs(new_later.bulk_packing_fraction - new_state.bulk_packing_fraction) < 1e-4
    assert new_later.max_speed_mps < 0.05


def test_a_pour_that_gives_up_says_which_settle_criterion_was_not_met():
    # the bed is still on average (kinetic energy below its threshold) while a grain moves faster than a
    # max_speed_mps no real bed gets below: the message names both figures, their fields and which one failed
    settle = {**TINY["fill"]["settle"], "max_speed_mps": 1e-9, "max_time_s": 0.2}
    exp = Experiment(scenario(fill={**TINY["fill"], "count": 50, "settle": settle}), threads=1)
    exp.start_pour()
    events = []
    while exp.mode == POURING:
        events += exp.advance(3000).events
    end = events[-1]
    assert isinstance(end, PourFinished) and not end.settled
    assert "not settled after 0.2" in end.message and "(settle.max_time_s)" in end.message, end.message
    assert "(settle.kinetic_energy_per_grain_j 1e-09 J: met)" in end.message, end.message
    assert "(settle.max_speed_mps 1e-09 m/s: not met)" in end.message, end.message


def test_a_per_class_fill_holds_the_declared_mass_fractions():
    # blend_70_20_10_broad drawn from the mixture came out 0.776:0.148:0.076 (its ~50 coarse grains); per class each
    # mode's mass is within half of its largest grain of its share (the stopping rule, class by class)
    import vtap_engine
    from vtap_scenario.variants import with_changes

    base = vtap_scenario.load_file(REPO / "scenarios" / "blend_70_20_10_broad.yaml")
    mixed_d, mixed_c = world_builder.sample_fill(with_changes(base, base.name, {"fill.sampling": "mixture"}))
    s = with_changes(base, base.name, {"fill.sampling": "per_class"})
    d, c = world_builder.sample_fill(s)
    mixed = np.bincount(mixed_c, weights=mixed_d ** 3) / np.sum(mixed_d ** 3)
    assert np.round(mixed, 3).tolist() == [0.776, 0.148, 0.076]
    rho = s.materials[s.fill.material].density_kgpm3
    mass = rho * np.pi / 6 * np.bincount(c, weights=d ** 3)
    mix = vtap_engine.psd.from_dict(s.psd.to_dict())
    half_grain = [0.5 * rho * np.pi / 6 * mix.class_distribution(k).max_diameter_m ** 3 for k in range(3)]
    assert np.all(np.abs(mass - s.fill.mass_kg * np.array([0.7, 0.2, 0.1])) <= half_grain), mass
    plan = world_builder.plan_fill(s)
    assert np.array_equal(np.sort(2 * plan.radii_m), np.sort(d))  # the pour places these grains


def test_settle_on_a_speed_quantile_leaves_the_fastest_grains_out():
    settle = {**TINY["fill"]["settle"], "max_speed_mps": 2e-3}
    ends = {}
    for q in (1.0, 0.5):
        exp = Experiment(scenario(fill={**TINY["fill"], "count": 50, "settle": {**settle, "speed_quantile": q}}),
                         threads=1)
        exp.start_pour()
        events = []
        while exp.mode == POURING:
            events += exp.advance(3000).events
            fastest = world_builder.settle_speed_mps(exp.world)
            assert fastest == exp.world.max_speed_mps()  # q = 1: the fastest grain, as before the quantile
            assert world_builder.settle_speed_mps(exp.world, 0.5) <= fastest
        ends[q] = events[-1]
    assert ends[1.0].settled and ends[0.5].settled, (ends[1.0].message, ends[0.5].message)
    assert ends[0.5].state.time_s <= ends[1.0].state.time_s
    assert "max speed" in ends[1.0].message and "grain speed at the 0.5 quantile" in ends[0.5].message
