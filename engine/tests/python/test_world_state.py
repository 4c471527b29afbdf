"""World state: checkpoint round trip, thread-count invariance, blow-up handling, input validation."""

import math
import os
import pathlib
import struct
import subprocess
import sys

import numpy as np
import pytest

import vtap_engine as ve
from vtap_engine import insertion

R = 1e-3


def dense_lattice_world(threads=1, n_side=10, model="hertz_mindlin", seed=3, shuffled=False):
    """n_side^3 grains (radii 0.95-1.05 mm) on a jittered cubic lattice, each slightly pressed against its neighbours
    (dense from the first step: ~6 contacts per grain), in a closed cylinder, under gravity; plus a tap trajectory
    and a flux plane so every part of the state is in play."""
    rng = np.random.default_rng(seed)
    w = ve.World(contact_model=model, gravity_mps2=(0, 0, -9.81), seed=seed, threads=threads)
    m = w.add_material(density_kgpm3=2500.0, youngs_modulus_pa=1e7, poisson_ratio=0.3, restitution=0.6,
                       friction=0.5, rolling_friction=0.01)
    spacing = 2.0 * R
    idx = np.stack(np.meshgrid(*[np.arange(n_side)] * 3, indexing="ij"), -1).reshape(-1, 3)
    xyz = (idx - (n_side - 1) / 2) * spacing
    xyz[:, 2] += (n_side - 1) / 2 * spacing + R  # bottom layer resting on the floor z = 0
    xyz += rng.uniform(-0.0005 * R, 0.0005 * R, xyz.shape)
    radii = R * rng.uniform(1.001, 1.003, len(xyz))
    if shuffled:  # grains numbered at random: most pairs cross the threads' blocks (the all-slots schedule)
        xyz = xyz[rng.permutation(len(xyz))]
    # the cylinder touches the lattice's corner columns; the closed bottom and an extra plane both carry the floor
    w.add_cylinder(radius_m=(n_side - 1) / 2 * spacing * math.sqrt(2) + R, z_bottom_m=0.0, height_m=0.1,
                   closed_bottom=True, material=m)
    w.add_plane(point_m=(0, 0, 0.0), normal=(0, 0, 1), material=m)
    w.add_spheres(xyz, radii, material=m, velocities_mps=rng.normal(0, 0.01, xyz.shape))
    w.set_container_trajectory([0.0, 0.002, 0.004], [0.0, 0.0003, 0.0], [0.0, 0.0, -0.1])
    w.add_flux_plane(z_m=0.01)
    w.dt_s = 0.5 * w.critical_dt_s()
    return w


def state(w):
    return dict(x=w.positions.copy(), v=w.velocities.copy(), omega=w.angular_velocities.copy(), t=w.time_s,
                steps=w.step_count, flux=(w.flux_count(), w.flux_mass_kg()), contacts=w.contacts(),
                walls=w.wall_contacts())


def assert_identical(a, b):
    for key in ("x", "v", "omega"):
        assert np.array_equal(a[key], b[key]), key
    assert a["t"] == b["t"] and a["steps"] == b["steps"] and a["flux"] == b["flux"]
    for d in ("contacts", "walls"):
        for k in a[d]:
            assert np.array_equal(a[d][k], b[d][k]), (d, k)


# Exact equality is the requirement: the per-pair loads are summed per grain in a fixed order. Lattice order keeps
# most pairs inside a thread's block of grains; shuffled numbering sends them through slots; 3 threads make blocks
# that split the lattice's rows unevenly. Slabs of 300 grains cut the triangulation builds into one per thread (a
# superset of the single build's candidates: contact_detector.hpp), which must not change a bit either.
@pytest.mark.parametrize("shuffled, threads, slab", [(False, 2, 4096), (True, 2, 4096), (False, 3, 4096),
                                                     (False, 2, 300), (True, 3, 300)])
def test_thread_count_invariance_bit_identical(shuffled, threads, slab):
    w1 = dense_lattice_world(threads=1, shuffled=shuffled)
    w2 = dense_lattice_world(threads=threads, shuffled=shuffled)
    w2.min_grains_per_slab = slab
    w1.step(100)
    w2.step(100)
    assert w2.detector_stats()["slabs_last_build"] == (threads if slab < 1000 else 1)
    assert w1.coordination_number() > 3.0  # the bed is dense: the test exercises the pair summation
    assert len(w1.wall_contacts()["particle"]) > 50
    assert_identical(state(w1), state(w2))
    w1.step(200)
    w2.step(200)
    assert_identical(state(w1), state(w2))


def test_fewer_threads_than_planned_give_the_same_bits(tmp_path):
    # OMP_THREAD_LIMIT=1 makes OpenMP give one thread where the world plans two blocks (World::compute_forces: the
    # first thread then does all the work as one block); a subprocess, since the limit is read at start-up.
    script = tmp_path / "limited.py"
    script.write_text(
        "import sys, numpy as np\n"
        f"sys.path.insert(0, {str(pathlib.Path(__file__).parent)!r})\n"
        "from test_world_state import dense_lattice_world\n"
        "w = dense_lattice_world(threads=2)\n"
        "w.step(200)\n"
        f"np.save({str(tmp_path / 'x.npy')!r}, w.positions)\n")
    env = dict(os.environ, OMP_THREAD_LIMIT="1")
    done = subprocess.run([sys.executable, str(script)], env=env, capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    w = dense_lattice_world(threads=1)
    w.step(200)
    assert np.array_equal(np.load(tmp_path / "x.npy"), w.positions)


def test_checkpoint_continuation_is_bit_identical(tmp_path):
    w = dense_lattice_world()
    w.step(200)
    path = tmp_path / "bed.vtap"
    w.save(str(path))
    w.step(400)  # crosses rebuilds and the container motion
    reference = state(w)

    loaded = ve.World.load(str(path))
    assert isinstance(loaded, ve.World) and type(loaded) is ve.World  # the Python subclass, not _core.World
    assert loaded.step_count == 200 and loaded.n_particles == w.n_particles
    assert loaded.dt_s == w.dt_s and loaded.gravity_mps2 == w.gravity_mps2
    loaded.step(400)
    assert_identical(reference, state(loaded))
    # the RNG state travels too
    assert w._draw_seed() == loaded._draw_seed()


def test_grains_added_to_a_bed_leave_the_wall_springs_of_the_grains_present(tmp_path):
    # A grain added far above the bed touches nothing for these steps, so the grains present must move exactly as
    # without it: their wall contacts keep their tangential springs (a pour in batches adds grains onto a bed that
    # rests on the walls). Adding grains makes the next step evaluate the forces of the current state again, as a
    # new trajectory does: the bed without the grain gets its trajectory again at the same step. A checkpoint taken
    # right after the addition steps on bit for bit too.
    w = dense_lattice_world()
    w.step(200)
    path = tmp_path / "bed.vtap"
    w.save(str(path))
    without = ve.World.load(str(path))
    n = w.n_particles
    assert any(np.any(w.wall_contacts()["particle"] == i) for i in range(n))  # the bed rests on its walls
    w.add_spheres(np.array([[0.0, 0.0, 0.09]]), np.array([R]), material=0)
    w.save(str(tmp_path / "added.vtap"))
    added_then_loaded = ve.World.load(str(tmp_path / "added.vtap"))
    without.set_container_trajectory([0.0, 0.002, 0.004], [0.0, 0.0003, 0.0], [0.0, 0.0, -0.1])  # dense_lattice_world's
    w.step(100)
    without.step(100)
    for name in ("positions", "velocities", "angular_velocities"):
        assert np.array_equal(getattr(w, name)[:n], getattr(without, name)), name
    added_then_loaded.step(100)
    assert_identical(state(w), state(added_then_loaded))


def test_checkpoint_rejects_other_versions_and_garbage(tmp_path):
    w = dense_lattice_world(n_side=3)
    path = tmp_path / "w.vtap"
    w.save(str(path))
    data = bytearray(path.read_bytes())
    assert data[:8] == b"VTAPWRLD"
    bad_version = tmp_path / "v99.vtap"
    bad_version.write_bytes(bytes(data[:8]) + struct.pack("<I", 99) + bytes(data[12:]))
    with pytest.raises(ValueError, match="version 99"):
        ve.World.load(str(bad_version))
    not_a_checkpoint = tmp_path / "junk.vtap"
    not_a_checkpoint.write_bytes(b"hello world, not a checkpoint")
    with pytest.raises(ValueError, match="not a vtap world checkpoint"):
        ve.World.load(str(not_a_checkpoint))
    truncated = tmp_path / "short.vtap"
    truncated.write_bytes(bytes(data[: len(data) // 2]))
    with pytest.raises(ValueError, match="truncated|corrupt"):
        ve.World.load(str(truncated))


def test_blow_up_raises_and_rolls_back():
    w = ve.World(contact_model="linear", gravity_mps2=(0, 0, 0), seed=1, threads=1)
    m = w.add_material(density_kgpm3=2500.0, youngs_modulus_pa=1e7, poisson_ratio=0.3, restitution=0.5,
                       friction=0.5)
    w.add_sphere((0, 0, 0), R, material=m)
    w.add_sphere((2.05 * R, 0, 0), R, material=m, velocity_mps=(-50.0, 0, 0))  # far too fast for this stiffness
    w.dt_s = 0.5 * w.critical_dt_s()
    with pytest.raises(ve.BlowUpError) as info:
        w.step(10000)
    err = info.value
    assert isinstance(err, RuntimeError)
    assert "overlap of particles 0 and 1" in str(err) and "max_overlap_ratio" in str(err)
    assert err.particle == 0 and err.value > 0.1 and err.time_s > 0
    # rolled back to the last good step: consistent and finite, time before the failing step
    assert w.time_s < err.time_s
    assert np.all(np.isfinite(w.positions)) and w.step_count == round(w.time_s / w.dt_s)
    gap = np.linalg.norm(w.positions[1] - w.positions[0]) - 2 * R
    assert -gap <= 0.1 * R
    # the restored state is usable: slow the grain down and carry on
    w.velocities[1] = (-0.1, 0.0, 0.0)
    w.step(200)
    assert np.all(np.isfinite(w.positions)) and w.time_s > err.time_s


def test_a_failed_step_leaves_the_world_bit_for_bit_at_its_last_good_step():
    # The batch's start is kept and the good steps are replayed: the state must equal that of a world that only ever
    # took those steps, and go on the same way. The dense bed, stirred and pressed by a 100 g gravity, trips the
    # overlap guard (0.1 of the radius) some 270 steps into the batch, after several rebuilds.
    def world():
        w = dense_lattice_world()
        w.step(50)
        w.velocities[:] = np.random.default_rng(5).normal(0.0, 0.3, w.velocities.shape)
        w.gravity_mps2 = (0.0, 0.0, -1000.0)
        return w

    failing = world()
    rebuilds_before = failing.detector_stats()["rebuilds"]
    with pytest.raises(ve.BlowUpError, match="max_overlap_ratio") as info:
        failing.step(5000)
    good = failing.step_count - 50
    assert 100 < good < 5000 and failing.time_s < info.value.time_s
    reference = world()
    reference.step(good)
    assert reference.detector_stats()["rebuilds"] - rebuilds_before >= 3  # the batch crossed rebuilds
    assert_identical(state(reference), state(failing))
    assert failing.contacts()["i"].size > 0  # the replay's last step recorded the per-pair results
    for w in (failing, reference):  # let the bed relax, the same way in both
        w.gravity_mps2 = (0.0, 0.0, -9.81)
        w.max_overlap_ratio = 0.3
    failing.step(100)
    reference.step(100)
    assert_identical(state(reference), state(failing))


def test_non_finite_velocity_is_reported():
    w = ve.World(contact_model="hertz_mindlin", seed=1, threads=1)
    m = w.add_material(density_kgpm3=2500.0, youngs_modulus_pa=1e7, poisson_ratio=0.3, restitution=0.5,
                       friction=0.5)
    w.add_sphere((0, 0, 0), R, material=m)
    w.add_sphere((0, 0, 0.01), R, material=m)
    w.dt_s = 0.5 * w.critical_dt_s()
    w.step(10)
    w.velocities[1, 2] = np.nan  # the velocity view is writeable
    before = w.time_s
    with pytest.raises(ve.BlowUpError, match="non-finite position of particle 1"):
        w.step(5)
    assert w.time_s == before


def new_world():
    w = ve.World(contact_model="hertz_mindlin", seed=1)
    m = w.add_material(density_kgpm3=2500.0, youngs_modulus_pa=1e8, poisson_ratio=0.3, restitution=0.5,
                       friction=0.5)
    return w, m


def test_bad_input_raises_value_error_naming_the_field():
    with pytest.raises(ValueError, match="contact model 'hooke'"):
        ve.World(contact_model="hooke")
    with pytest.raises(ValueError, match="threads"):
        ve.World(threads=-1)
    w, m = new_world()
    with pytest.raises(ValueError, match="poisson_ratio"):
        w.add_material(density_kgpm3=2500.0, youngs_modulus_pa=1e8, poisson_ratio=0.7, restitution=0.5, friction=0.5)
    with pytest.raises(ValueError, match="restitution"):
        w.add_material(density_kgpm3=2500.0, youngs_modulus_pa=1e8, poisson_ratio=0.3, restitution=0.0, friction=0.5)
    with pytest.raises(ValueError, match="density_kgpm3"):
        w.add_material(density_kgpm3=-1.0, youngs_modulus_pa=1e8, poisson_ratio=0.3, restitution=0.5, friction=0.5)
    with pytest.raises(ValueError, match="radius_m"):
        w.add_sphere((0, 0, 0), -1e-3, material=m)
    with pytest.raises(ValueError, match="position_m"):
        w.add_sphere((0, float("nan"), 0), 1e-3, material=m)
    with pytest.raises(ValueError, match="material"):
        w.add_sphere((0, 0, 0), 1e-3, material=7)
    with pytest.raises(ValueError, match=r"radii_m\[1\]"):
        w.add_spheres(np.zeros((2, 3)), np.array([1e-3, 0.0]), material=m)
    with pytest.raises(ValueError, match="positions_m"):
        w.add_spheres(np.zeros((2, 2)), np.array([1e-3, 1e-3]), material=m)
    assert w.n_particles == 0  # nothing half-added
    with pytest.raises(ValueError, match="n_particles = 0"):
        w.critical_dt_s()
    w.add_sphere((0, 0, 0), 1e-3, material=m)
    with pytest.raises(ValueError, match="dt_s = 0 is not set"):
        w.step(1)
    limit = w.critical_dt_s()
    with pytest.raises(ValueError, match="dt_s = .*critical_dt_s"):
        w.dt_s = 2 * limit
    with pytest.raises(ValueError, match="dt_s"):
        w.dt_s = -1.0
    w.dt_s = limit  # at the limit is accepted
    with pytest.raises(ValueError, match="gravity_mps2"):
        w.gravity_mps2 = (0, float("inf"), 0)
    with pytest.raises(ValueError, match="max_overlap_ratio"):
        w.max_overlap_ratio = 0.0
    with pytest.raises(ValueError, match="rebuild_fraction"):
        w.rebuild_fraction = 2.0
    with pytest.raises(ValueError, match="min_grains_per_slab"):
        w.min_grains_per_slab = 0
    with pytest.raises(ValueError, match="t_s"):
        w.set_container_trajectory([0.0, 0.0], [0.0, 0.0], [0.0, 0.0])
    with pytest.raises(ValueError):
        w.add_cylinder(radius_m=-0.01, z_bottom_m=0.0, height_m=0.1, material=m)
    # a smaller grain added later lowers the limit: stepping with the old dt is refused
    w.add_sphere((0.01, 0, 0), 0.2e-3, material=m)
    with pytest.raises(ValueError, match="above the stable limit"):
        w.step(1)


def test_numpy_views_share_memory_and_keep_the_world_alive():
    w, m = new_world()
    w.add_spheres(np.array([[0, 0, 0], [0.01, 0, 0]]), np.array([1e-3, 2e-3]), material=m, species=4)
    pos = w.positions
    assert pos.shape == (2, 3) and not pos.flags.writeable
    assert np.shares_memory(pos, w.positions)
    assert list(w.species) == [4, 4] and w.radii[1] == 2e-3
    assert w.masses[1] == pytest.approx(2500.0 * 4 / 3 * math.pi * 8e-9)
    v = w.velocities
    v[0, 0] = 1.5
    assert w.velocities[0, 0] == 1.5
    del w
    assert pos[1, 0] == 0.01  # the view holds a reference to the world


# ---- renumbering (World.reorder / sort_spatially) ----

def stepped_lattice(threads=1, steps=300):
    w = dense_lattice_world(threads=threads)
    w.step(steps)  # touching pairs with springs, grains on the walls with theirs
    return w


def test_reorder_moves_every_grain_and_contact_state_with_its_grain():
    w, r = stepped_lattice(), stepped_lattice()
    order = np.random.default_rng(5).permutation(w.n_particles)
    new_index = np.argsort(order)
    r.reorder(order)
    for field in ("positions", "velocities", "angular_velocities", "forces", "radii", "masses", "species",
                  "materials"):
        assert np.array_equal(getattr(r, field), getattr(w, field)[order]), field
    a, b = w.contacts(), r.contacts()
    assert len(a["i"]) == len(b["i"]) > 1000
    old = {(min(new_index[i], new_index[j]), max(new_index[i], new_index[j])): (o, f)
           for i, j, o, f in zip(a["i"], a["j"], a["overlap_m"], a["normal_force_n"], strict=True)}
    assert {(int(i), int(j)): (o, f)
            for i, j, o, f in zip(b["i"], b["j"], b["overlap_m"], b["normal_force_n"], strict=True)} == old
    swapped = 0
    # the spring is kept in the frame of the lower index: a swap flips its sign
    for i, j in zip(a["i"], a["j"], strict=True):
        sign = 1.0 if new_index[i] < new_index[j] else -1.0
        swapped += sign < 0
        assert np.array_equal(r.pair_history_m(int(new_index[i]), int(new_index[j])),
                              sign * np.array(w.pair_history_m(int(i), int(j))))
    assert 0 < swapped < len(a["i"])
    wa, wb = w.wall_contacts(), r.wall_contacts()
    assert len(wa["particle"]) > 50
    key = np.argsort(new_index[wa["particle"]], kind="stable")  # each grain keeps its walls' order
    assert np.array_equal(wb["particle"], new_index[wa["particle"]][key])
    for k in ("wall", "feature", "overlap_m", "normal_force_n"):
        assert np.array_equal(wb[k], wa[k][key]), k


def test_reordered_world_steps_on_along_the_same_trajectory():
    # Reversing the numbering swaps the ends of every pair. After 20 steps the two worlds differ only by rounding
    # (the grains' sums run in another order): measured 6e-17 m/s and 8e-13 rad/s; with the springs not carried
    # (or their sign not flipped) the same comparison gives 5e-4 m/s after ONE step and 0.016 m/s, 36 rad/s after
    # 20. The bounds sit 4 orders of magnitude above the rounding and 8 below a lost spring.
    w, r = stepped_lattice(), stepped_lattice()
    order = w.n_particles - 1 - np.arange(w.n_particles)
    r.reorder(order)
    w.step(20)
    r.step(20)
    assert np.abs(r.positions - w.positions[order]).max() < 1e-12
    assert np.abs(r.velocities - w.velocities[order]).max() < 1e-12
    assert np.abs(r.angular_velocities - w.angular_velocities[order]).max() < 1e-9
    assert r.flux_count() == w.flux_count() and r.time_s == w.time_s


def test_reorder_and_back_is_bit_identical_and_any_thread_count_agrees(tmp_path):
    w, r = stepped_lattice(), stepped_lattice(threads=2)
    order = np.random.default_rng(6).permutation(w.n_particles)
    view = r.positions  # a view taken before stays valid and follows the new numbering
    r.reorder(order)
    assert np.array_equal(view, w.positions[order])
    r.reorder(np.argsort(order))
    w.step(200)
    r.step(200)
    assert_identical(state(w), state(r))
    # a reordered world checkpoints and continues bit for bit, on any thread count
    r.reorder(order)
    r.save(str(tmp_path / "reordered.vtap"))
    loaded = ve.World.load(str(tmp_path / "reordered.vtap"))
    loaded.threads = 1
    r.step(100)
    loaded.step(100)
    assert_identical(state(r), state(loaded))


@pytest.mark.parametrize("order, message", [
    (lambda n: np.arange(n - 1), "length"),
    (lambda n: np.r_[np.arange(n - 1), 0], "repeats"),
    (lambda n: np.r_[np.arange(n - 1), n], "out of range"),
    (lambda n: np.r_[np.arange(n - 1), -1], "out of range"),
    (lambda n: np.zeros((n, 2), dtype=int), "1-D"),
    (lambda n: np.arange(n) + 0.5, "integer"),
])
def test_reorder_refuses_a_non_permutation_and_changes_nothing(order, message):
    w, ref = stepped_lattice(steps=50), stepped_lattice(steps=50)
    with pytest.raises(ValueError, match=message) as err:
        w.reorder(order(w.n_particles))
    assert "order" in str(err.value)
    assert_identical(state(w), state(ref))
    w.step(50)
    ref.step(50)
    assert_identical(state(w), state(ref))


def test_sort_spatially_numbers_neighbours_close_together():
    w = dense_lattice_world(n_side=10, shuffled=True)
    w.step(50)
    before = w.positions.copy()

    def median_gap(world):
        c = world.contacts()
        return float(np.median(np.abs(c["i"].astype(np.int64) - c["j"])))

    shuffled_gap = median_gap(w)
    order = w.sort_spatially()
    assert np.array_equal(np.sort(order), np.arange(w.n_particles))
    assert np.array_equal(w.positions, before[order])
    # 1000 grains numbered at random: touching pairs lie ~n/3 apart (median |i - j|, measured 292); along the Morton
    # curve mostly within a few places (measured 6; the lattice's own row-by-row numbering gives 10)
    assert shuffled_gap > 200 and median_gap(w) < 20


# ---- the equal-sphere displacement budget (contact_detector.hpp) ----

def equal_sphere_pour(max_overlap_ratio):
    w = ve.World(contact_model="hertz_mindlin", gravity_mps2=(0, 0, -9.81), seed=2, threads=1)
    m = w.add_material(density_kgpm3=2500.0, youngs_modulus_pa=1e7, poisson_ratio=0.3, restitution=0.5,
                       friction=0.5)
    w.add_cylinder(radius_m=0.012, z_bottom_m=0.0, height_m=0.2, closed_bottom=True, material=m)
    radii = np.full(600, 1e-3)
    w.add_spheres(insertion.place_without_overlap(radii, insertion.CylinderRegion(0.012, 0.0, 0.04), seed=1), radii,
                  material=m)
    w.add_flux_plane(z_m=0.01)
    w.max_overlap_ratio = max_overlap_ratio
    w.dt_s = w.critical_dt_s()
    return w


def test_the_wide_budget_of_equal_spheres_rebuilds_less_and_changes_no_bit():
    # The guard 0.6 leaves no provable equal-sphere budget (it needs g < 2 - sqrt(2)): the base budget 0.1 r. The
    # pour never overlaps 0.1 r, so the two worlds compute the same physics; a candidate out of contact adds
    # nothing, so they must agree bit for bit while the guarded one rebuilds far less often.
    # 0.1 s: the column lands and packs (measured: Z = 3.2, 116 rebuilds against 330, 91 of them wide)
    wide, base = equal_sphere_pour(0.1), equal_sphere_pour(0.6)
    steps = int(0.1 / wide.dt_s)
    budgets = set()  # the wide budget while the column falls; the base one may come back once the bed is quiet
    for _ in range(20):
        wide.step(steps // 20)
        base.step(steps // 20)
        budgets.add(round(wide.detector_stats()["displacement_budget_m"], 12))
    assert_identical(state(wide), state(base))
    assert wide.coordination_number() > 2.5
    sw, sb = wide.detector_stats(), base.detector_stats()
    assert sb["wide_builds"] == 0 and sw["wide_builds"] > 0
    assert round(0.98 * 0.5 * (math.sqrt(2) * 1.9 - 2) * 1e-3, 12) in budgets, budgets
    assert sw["rebuilds"] < 0.5 * sb["rebuilds"], (sw["rebuilds"], sb["rebuilds"])  # 2.9x fewer measured
    assert max(c for c in wide.contacts()["overlap_m"]) < 0.1e-3
