"""The friendly Python layer: insert_psd, settle, load() returning the subclass, repr."""

import numpy as np
import pytest

import vtap_engine as ve
from vtap_engine import insertion, psd


def world(seed=1):
    w = ve.World(contact_model="hertz_mindlin", seed=seed, threads=1)
    m = w.add_material(density_kgpm3=2500.0, youngs_modulus_pa=1e7, poisson_ratio=0.3, restitution=0.5,
                       friction=0.5)
    w.add_cylinder(radius_m=0.01, z_bottom_m=0.0, height_m=0.1, closed_bottom=True, material=m)
    return w, m


def min_gap(xyz, r):
    d = np.linalg.norm(xyz[:, None, :] - xyz[None, :, :], axis=-1) - (r[:, None] + r[None, :])
    np.fill_diagonal(d, np.inf)
    return d.min()


def test_insert_psd_by_count_places_without_overlap_and_is_reproducible():
    spec = psd.Uniform(min_m=1e-3, max_m=2e-3)
    region = insertion.CylinderRegion(0.01, 0.0, 0.03)
    w1, m1 = world(seed=5)
    idx = w1.insert_psd(spec, count=150, material=m1, region=region, species=2)
    assert list(idx) == list(range(150)) and w1.n_particles == 150
    assert np.all((w1.radii >= 0.5e-3) & (w1.radii <= 1e-3)) and np.all(w1.species == 2)
    assert min_gap(w1.positions, w1.radii) >= 0.0
    rho = np.hypot(w1.positions[:, 0], w1.positions[:, 1])
    assert np.all(rho + w1.radii <= 0.01 + 1e-12)
    # seed=None draws from the world's RNG: the same World seed gives the same grains, another seed others
    w2, m2 = world(seed=5)
    w2.insert_psd(spec, count=150, material=m2, region=region, species=2)
    assert np.array_equal(w1.positions, w2.positions) and np.array_equal(w1.radii, w2.radii)
    w3, m3 = world(seed=6)
    w3.insert_psd(spec, count=150, material=m3, region=region)
    assert not np.array_equal(w1.radii, w3.radii)


def test_insert_psd_by_mass_with_class_species():
    spec = psd.Multimodal(diameters_m=[2e-3, 1e-3], mass_fractions=[50, 50])
    w, m = world()
    mass = 2e-3
    idx = w.insert_psd(spec, mass_kg=mass, material=m, region=insertion.CylinderRegion(0.01, 0.0, 0.05),
                       species="classes", seed=9)
    assert len(idx) == w.n_particles > 0
    # within about half a grain of the target (the sampler's rule)
    assert abs(w.masses.sum() - mass) <= 0.5 * w.masses.max() + 1e-15
    big = w.radii > 0.75e-3
    assert set(np.unique(w.species[big])) == {0} and set(np.unique(w.species[~big])) == {1}
    with pytest.raises(ValueError, match="species"):
        w.insert_psd(spec, count=3, material=m, region=insertion.CylinderRegion(0.01, 0.06, 0.09), species="big")


def test_insert_psd_per_class_gives_each_class_its_share_of_the_mass():
    # 8 g of 2 mm and 1 mm grains, 50:50 by mass: each class within half of one of its grains of 4 g
    spec = psd.Multimodal(diameters_m=[2e-3, 1e-3], mass_fractions=[50, 50])
    w, m = world()
    w.insert_psd(spec, mass_kg=8e-3, material=m, region=insertion.CylinderRegion(0.01, 0.0, 0.09),
                 species="classes", seed=9, per_class=True)
    for k, d in ((0, 2e-3), (1, 1e-3)):
        grain = 2500.0 * np.pi / 6 * d ** 3
        assert abs(w.masses[w.species == k].sum() - 4e-3) <= 0.5 * grain + 1e-15
    assert min_gap(w.positions, w.radii) >= 0.0


def test_settle_returns_time_and_raises_when_not_settled():
    w, m = world()
    w.insert_psd(psd.Uniform(min_m=1.5e-3, max_m=2e-3), count=60, material=m,
                 region=insertion.CylinderRegion(0.01, 0.0, 0.02), seed=1)
    w.dt_s = w.critical_dt_s()
    with pytest.raises(ve.SettleError, match="not settled"):
        w.settle(max_kinetic_energy_per_grain_j=1e-30, max_time_s=0.002, check_every_steps=200)
    # ~7e-6 kg grains: 3e-10 J is a grain moving at 1 cm/s (a grain rolling on the flat floor keeps its energy
    # without rolling friction, so "settled" cannot mean "at rest" here)
    took = w.settle(max_kinetic_energy_per_grain_j=3e-10, max_time_s=0.5, check_every_steps=500)
    assert 0 < took < 0.5
    assert w.kinetic_energy_j() / w.n_particles < 3e-10
    with pytest.raises(ValueError, match="max_time_s"):
        w.settle(max_kinetic_energy_per_grain_j=1e-12, max_time_s=-1.0)
    assert "hertz_mindlin" in repr(w) and "n_particles=60" in repr(w)


def test_build_id_names_the_code_by_a_digest_of_its_sources():
    # the version stays 0.1.0 while the code changes; caches of results (vtap validate) key on the digest
    digest = ve.build_info()["source_digest"]
    assert len(digest) == 16 and int(digest, 16) >= 0
    assert ve.build_id() == f"{ve.__version__}+{digest}"
