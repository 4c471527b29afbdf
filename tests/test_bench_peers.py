"""The peers benchmark's damping map: LAMMPS and LIGGGHTS get the dashpot vtap uses (engine/bench/peers)."""
import math
import pathlib
import sys

import numpy as np
import pytest

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent.parent / "engine" / "bench"))

from peers import damping_map  # noqa: E402


@pytest.mark.parametrize("e", [0.2, 0.5, 0.8, 0.95])
def test_liggghts_restitution_gives_vtaps_beta_through_the_textbook_formula(e):
    beta = damping_map.vtap_beta(e)
    e_lig = damping_map.liggghts_restitution(beta)
    textbook = -math.log(e_lig) / math.sqrt(math.log(e_lig) ** 2 + math.pi**2)
    assert textbook == pytest.approx(beta, rel=1e-12)
    assert e_lig < e  # the textbook beta undershoots the tension-free one (CONTACT_LAWS.md): a smaller e is needed


@pytest.mark.parametrize("e", [0.3, 0.5, 0.8])
def test_lammps_tsuji_restitution_gives_sqrt5_beta(e):
    beta = damping_map.vtap_beta(e)
    e_t = damping_map.lammps_tsuji_restitution(beta)
    assert 0.0 < e_t <= 1.0
    assert damping_map.tsuji_alpha(e_t) == pytest.approx(math.sqrt(5.0) * beta, rel=1e-9)


def test_vtap_beta_is_the_engine_value_at_e_half():
    # CONTACT_LAWS.md tabulates zeta(0.5) = 0.255276 for the clipped law, and beta(e) = zeta(e)
    assert damping_map.vtap_beta(0.5) == pytest.approx(0.255276, abs=1e-6)


def test_tangential_damping_scale_is_sqrt_of_mindlin_over_hertz_stiffness():
    # equal materials: S_t / S_n = 8 G* / (2 E*) = 2 (1 - nu^2) / ((1 + nu) (2 - nu)) = 2 (1 - nu) / (2 - nu)
    for nu in (0.0, 0.25, 0.3, 0.45):
        assert damping_map.tangential_damping_scale(nu) ** 2 == pytest.approx(2 * (1 - nu) / (2 - nu), rel=1e-12)


def test_an_unreachable_tsuji_alpha_is_refused():
    with pytest.raises(ValueError, match="beta"):
        damping_map.lammps_tsuji_restitution(5.0)



def _bed(radii):
    from peers.problem import Bed, Material

    n = len(radii)
    return Bed(positions_m=np.zeros((n, 3)), velocities_mps=np.zeros((n, 3)), spins_radps=np.zeros((n, 3)),
               radii_m=np.asarray(radii, dtype=float), material=Material(2500.0, 5e6, 0.3, 0.5, 0.5),
               cylinder_radius_m=0.018, dt_s=1e-6)


def test_lammps_bins_equal_grains_and_uses_multi_collections_for_the_trimodal_mix():
    from peers import decks

    assert decks.lammps_neighbor(_bed([1e-3] * 5)).startswith("neighbor        0.0002 bin")
    assert " bin" in decks.lammps_neighbor(_bed([1e-3, 1.1e-3, 1.2e-3]))  # a narrow spread bins fine
    text = decks.lammps_neighbor(_bed([10.5e-3] + [1.5e-3] * 3 + [0.3e-3] * 50))
    assert " multi" in text
    cuts = [float(c) for c in text.split("collection/interval 3 ")[1].split()]
    # one collection per class, ascending, each just above that class's interaction diameter 2 r
    assert cuts == sorted(cuts)
    for cut, r in zip(cuts, (0.3e-3, 1.5e-3, 10.5e-3), strict=True):
        assert 2 * r < cut < 2 * r * 1.01


def test_stacked_beds_are_the_p1_multiples_of_the_mono_unit_bed():
    import bench_engine as be

    assert be.is_stacked("mono", 50_000)
    assert not be.is_stacked("mono", 10_000)     # the unit itself is poured
    assert not be.is_stacked("mono", 100_000)    # the paper's case 1 bed is poured in its 100 mm cylinder
    assert not be.is_stacked("mono", 25_000)     # not a multiple of the unit
    assert not be.is_stacked("trimodal", 30_000)  # built at its own size (P2)
    assert be.is_side_by_side("trimodal", 100_000) and not be.is_side_by_side("trimodal", 30_000)
    assert not be.is_side_by_side("mono", 50_000) and not be.is_side_by_side("trimodal", 10_000)
    # stacked and side-by-side beds keep the unit's cylinder; one built at its size gets a wider one
    assert be.bed_geometry("mono", 50_000)[0] == be.bed_geometry("mono", 10_000)[0] == 0.018
    r = be.bed_geometry("trimodal", 10_000)[0]
    assert be.bed_geometry("trimodal", 100_000)[0] == r and 0.013 < r < 0.015
    assert be.bed_geometry("trimodal", 30_000)[0] == pytest.approx(r * 3 ** (1 / 3), rel=1e-12)


def test_side_by_side_cylinders_are_a_centred_grid_whose_walls_never_meet():
    import bench_engine as be

    assert be.cylinder_axes("trimodal", 10_000) == [(0.0, 0.0)]
    axes = np.array(be.cylinder_axes("trimodal", 100_000))
    r = be.bed_geometry("trimodal", 100_000)[0]
    assert axes.shape == (10, 2) and len({tuple(a) for a in axes}) == 10
    gaps = np.linalg.norm(axes[:, None] - axes[None], axis=2)[np.triu_indices(10, k=1)] - 2 * r
    assert gaps.min() == pytest.approx(be.SIDE_BY_SIDE_GAP_M, rel=1e-9)
    np.testing.assert_allclose(axes.min(axis=0), -axes.max(axis=0), atol=1e-15)  # centred on the origin


def test_a_committed_bed_file_gives_back_the_grains_and_refuses_another_size(tmp_path):
    import bench_engine as be
    import vtap_engine as ve

    w = ve.World(contact_model="hertz_mindlin", seed=1)
    m = w.add_material(density_kgpm3=2500.0, youngs_modulus_pa=5e6, poisson_ratio=0.3, restitution=0.5,
                       friction=0.5)
    rng = np.random.default_rng(2)
    xyz = np.column_stack([np.arange(50) * 2.1e-3 - 0.05, rng.uniform(-1e-3, 1e-3, 50), np.full(50, 1e-3)])
    w.add_spheres(xyz, np.full(50, 1e-3), material=m)
    path = tmp_path / "mono_50.npz"
    be.write_bed_file(w, "mono", 50, path)
    again = be.bed_from_file("mono", 50, path, threads=1)
    np.testing.assert_array_equal(np.asarray(again.positions), xyz)
    np.testing.assert_array_equal(np.asarray(again.radii), np.full(50, 1e-3))
    assert again.dt_s == again.critical_dt_s()
    with pytest.raises(ValueError, match="50 grains; allowed: 60"):
        be.bed_from_file("mono", 60, path, threads=1)


def test_grains_in_side_by_side_cylinders_touch_only_their_own_walls():
    import bench_engine as be

    axes = be.cylinder_axes("trimodal", 100_000)[:2]
    radius = be.bed_geometry("trimodal", 100_000)[0]
    w, m = be.empty_bed("trimodal", radius, threads=1, axes=axes)
    # one 3 mm grain in each cylinder, against the wall that faces the other cylinder, resting on the base
    r = 1.5e-3
    (x0, y0), (x1, y1) = axes
    w.add_spheres(np.array([[x0 + radius - r, y0, r], [x1 - radius + r, y1, r]]), np.full(2, r), material=m)
    w.dt_s = 0.5 * w.critical_dt_s()
    w.step(2000)
    c = w.wall_contacts()
    # each rests on its own cylinder's base; the neighbour's wall, 1 mm (SIDE_BY_SIDE_GAP_M) away, is never touched
    assert set(zip(c["particle"].tolist(), c["wall"].tolist(), strict=True)) == {(0, 0), (1, 1)}
    assert w.max_speed_mps() < 1e-3
