"""vtap_engine.psd: construction, dict round trips, sampling statistics (tolerances from the sampling error)."""

import math

import numpy as np
import pytest

from vtap_engine import psd


def test_paper_trimodal_mix_is_mostly_fines_by_count():
    mix = psd.Multimodal(diameters_m=[3.5e-3, 0.5e-3, 0.1e-3], mass_fractions=[70, 20, 10])
    raw = np.array([0.7 / 35 ** 3, 0.2 / 5 ** 3, 0.1])
    np.testing.assert_allclose(mix.number_fractions, raw / raw.sum(), rtol=1e-13)
    assert mix.number_fractions[2] > 0.98
    np.testing.assert_allclose(mix.mass_fractions, [0.7, 0.2, 0.1], rtol=1e-13)
    d, cls = mix.sample_diameters_m(count=400_000, seed=3, return_classes=True)
    assert d.shape == (400_000,) and cls.dtype == np.int32
    counts = np.bincount(cls, minlength=3)
    p = mix.number_fractions
    # Binomial counts: 5 sigma.
    assert np.all(np.abs(counts - len(d) * p) <= 5 * np.sqrt(len(d) * p * (1 - p)))


def test_sampling_by_mass_and_determinism():
    mix = psd.Multimodal(diameters_m=[2e-3, 1e-3], mass_fractions=[0.5, 0.5], relative_std=0.1)
    density = 1600.0
    d = mix.sample_diameters_m(mass_kg=0.01, density_kgpm3=density, seed=5)
    mass = density * math.pi / 6 * np.sum(d ** 3)
    largest = density * math.pi / 6 * mix.max_diameter_m ** 3
    assert abs(mass - 0.01) <= 0.5 * largest  # the stopping rule's guarantee
    np.testing.assert_array_equal(d, mix.sample_diameters_m(mass_kg=0.01, density_kgpm3=density, seed=5))
    assert not np.array_equal(d, mix.sample_diameters_m(mass_kg=0.01, density_kgpm3=density, seed=6))


# A 30 g bed of the scaled 70:20:10 blend (7 / 2.5 / 1 mm, broad modes) has ~50 coarse grains: drawn from the
# mixture its coarse mass fraction is 0.70 +- ~0.1 (the blends of docs/validation.md: 0.682 and 0.776). Drawn per
# class, every class is within half of its own largest grain of its share (the stopping rule, class by class).
@pytest.mark.parametrize("mix", [
    psd.Multimodal(diameters_m=[7e-3, 2.5e-3, 1e-3], mass_fractions=[0.7, 0.2, 0.1], relative_std=0.15),
    psd.SieveTable(edges_m=[0.5e-3, 1.5e-3, 3e-3, 8e-3], mass_fractions=[0.1, 0.2, 0.7]),
], ids=["multimodal", "sieve"])
def test_per_class_sampling_holds_the_mass_fractions_of_a_small_sample(mix):
    density, mass_kg = 2500.0, 0.03
    grain = [density * math.pi / 6 * mix.class_distribution(k).max_diameter_m ** 3 for k in range(3)]
    worst_mixture = 0.0
    for seed in range(1, 9):
        d, cls = mix.sample_diameters_m(mass_kg=mass_kg, density_kgpm3=density, seed=seed, return_classes=True,
                                        per_class=True)
        mass = density * math.pi / 6 * np.bincount(cls, weights=d ** 3, minlength=3)
        assert np.all(np.abs(mass - mass_kg * mix.mass_fractions) <= 0.5 * np.array(grain)), (seed, mass)
        for k in range(3):  # each grain is of the class it is labelled with
            sub = mix.class_distribution(k)
            assert np.all((d[cls == k] >= sub.min_diameter_m) & (d[cls == k] <= sub.max_diameter_m))
        assert np.any(np.diff(cls) != 0) and not np.all(np.diff(cls) >= 0)  # shuffled, not in class order
        again = mix.sample_diameters_m(mass_kg=mass_kg, density_kgpm3=density, seed=seed, per_class=True)
        np.testing.assert_array_equal(d, again)  # deterministic for a seed
        d0, c0 = mix.sample_diameters_m(mass_kg=mass_kg, density_kgpm3=density, seed=seed, return_classes=True)
        m0 = np.bincount(c0, weights=d0 ** 3, minlength=3)
        worst_mixture = max(worst_mixture, abs(m0[0] / m0.sum() - mix.mass_fractions[0]))
    if isinstance(mix, psd.Multimodal):  # 50 coarse grains drawn from the mixture are as far off as said above
        assert worst_mixture > 0.03


def test_per_class_sampling_by_count_splits_the_count_by_number_fraction():
    mix = psd.Multimodal(diameters_m=[7e-3, 2.5e-3, 1e-3], mass_fractions=[0.7, 0.2, 0.1])
    d, cls = mix.sample_diameters_m(count=1001, seed=4, return_classes=True, per_class=True)
    counts = np.bincount(cls, minlength=3)
    assert counts.sum() == 1001 == d.size
    assert np.all(np.abs(counts - 1001 * mix.number_fractions) < 1.0)
    one = psd.Uniform(min_m=1e-3, max_m=2e-3)  # one class: the same as the plain draw
    np.testing.assert_array_equal(one.sample_diameters_m(count=50, seed=2, per_class=True),
                                  one.sample_diameters_m(count=50, seed=2))
    with pytest.raises(ValueError, match="class = 3"):
        mix.class_distribution(3)


@pytest.mark.parametrize("dist", [
    psd.NormalTruncated(mean_m=2e-3, std_m=0.4e-3, min_m=1.2e-3, max_m=2.8e-3),
    psd.Uniform(min_m=2e-3, max_m=6e-3),
    psd.Lognormal(median_m=1e-4, geometric_std=1.5, min_m=3e-5, max_m=5e-4),
    psd.SieveTable(edges_m=[1e-4, 2e-4, 4e-4], mass_fractions=[0.3, 0.7]),
    psd.Multimodal(diameters_m=[1e-3, 3e-4], mass_fractions=[0.6, 0.4], relative_std=[0.1, 0.25]),
], ids=["normal", "uniform", "lognormal", "sieve", "multimodal"])
def test_sample_mean_matches_theory_and_round_trip(dist):
    n = 100_000
    d = dist.sample_diameters_m(count=n, seed=1)
    assert d.min() >= dist.min_diameter_m and d.max() <= dist.max_diameter_m
    sigma = math.sqrt((dist.moment(2) - dist.mean_diameter_m ** 2) / n)
    assert abs(d.mean() - dist.mean_diameter_m) <= 5 * sigma  # 5 standard errors of the mean
    again = psd.from_dict(dist.to_dict())
    assert again == dist
    np.testing.assert_array_equal(again.sample_diameters_m(count=100, seed=2),
                                  dist.sample_diameters_m(count=100, seed=2))


def test_from_dict_and_validation_errors_name_the_problem():
    m = psd.from_dict({"kind": "multimodal", "diameters_m": [1e-3, 2e-4], "mass_fractions": [0.8, 0.2],
                       "relative_std": [0.1, 0.2]})
    assert m.num_classes == 2
    with pytest.raises(ValueError, match="'gaussian'"):
        psd.from_dict({"kind": "gaussian", "mean_m": 1e-3})
    with pytest.raises(ValueError, match="'mean'"):
        psd.from_dict({"kind": "normal", "mean": 1e-3, "std_m": 1e-4, "min_m": 5e-4, "max_m": 2e-3})
    with pytest.raises(ValueError, match="'max_m'"):
        psd.from_dict({"kind": "uniform", "min_m": 1e-3})
    with pytest.raises(ValueError, match="std_m"):
        psd.NormalTruncated(mean_m=1e-3, std_m=0.0, min_m=5e-4, max_m=2e-3)
    with pytest.raises(ValueError, match="geometric_std"):
        psd.Lognormal(median_m=1e-3, geometric_std=0.5, min_m=5e-4, max_m=2e-3)
    with pytest.raises(ValueError, match="edges_m"):
        psd.SieveTable(edges_m=[2e-4, 1e-4], mass_fractions=[1.0])
    u = psd.Uniform(min_m=1e-3, max_m=2e-3)
    with pytest.raises(ValueError, match="exactly one"):
        u.sample_diameters_m(count=10, mass_kg=1.0)
    with pytest.raises(ValueError, match="density_kgpm3"):
        u.sample_diameters_m(mass_kg=1.0)
