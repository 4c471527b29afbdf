"""The scale benchmark's lattice bed (engine/bench/bench_scale.py): what it claims about the bed holds at small N."""
import pathlib
import sys

import numpy as np

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent.parent / "engine" / "bench"))

import bench_scale  # noqa: E402


def test_lattice_bed_is_dense_and_touching_from_the_start():
    w = bench_scale.lattice_bed(2000, threads=1)
    assert w.n_particles == 2000
    w.step(5)
    # a cubic lattice pressed by 0.1 % of a diameter: every interior grain touches its 6 neighbours; the faces and
    # edges have fewer, so the mean of a 10 x 10 x 20 column is below 6 but well above a loose bed's
    assert 5.0 < w.coordination_number() <= 6.0
    assert len(w.wall_contacts()["particle"]) > 0
    r = np.asarray(w.radii)
    c = w.contacts()
    assert np.max(c["overlap_m"] / r[c["i"]]) < 0.01  # pressed, not squashed


def test_step_bench_reports_its_fields():
    out = bench_scale.step_bench(1000, steps=10, threads=1)
    assert out["n"] == 1000 and out["steps"] == 10
    assert out["ns_per_particle_step"] > 0 and out["first_build_s"] > 0
    assert 2.0 < out["candidates_per_grain"] < 4.0
