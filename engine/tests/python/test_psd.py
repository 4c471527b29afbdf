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
