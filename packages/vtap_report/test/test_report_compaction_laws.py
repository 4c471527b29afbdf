"""The compaction-law fits recover the parameters of a synthetic tap curve, and the tolerance is tight enough to
tell them from wrong ones."""
import numpy as np
import pytest

from vtap_report.compaction_laws import LAWS, fit_all, fit_law, inverse_log, stretched_exp

TAPS = np.arange(0, 501)
NOISE_KGPM3 = 0.5          # 1-sigma measurement noise added to the synthetic curves [kg/m^3]

# Stated tolerances (relative) for a 501-point curve with 0.5 kg/m^3 noise.
TOLERANCE = {"rho_f": 0.002, "delta_rho": 0.02, "B": 0.10, "tau": 0.15,
             "rho_inf": 0.002, "rho_0": 0.002, "beta": 0.05}
TRUE = {"inverse_log": {"rho_f": 1650.0, "delta_rho": 250.0, "B": 1.2, "tau": 3.0},
        "stretched_exp": {"rho_inf": 1640.0, "rho_0": 1400.0, "tau": 40.0, "beta": 0.55}}


def synthetic(law: str, params: dict, seed: int = 5) -> np.ndarray:
    fn = {"inverse_log": inverse_log, "stretched_exp": stretched_exp}[law]
    clean = fn(TAPS, *(params[p] for p in LAWS[law].parameters))
    return clean + np.random.default_rng(seed).normal(0.0, NOISE_KGPM3, TAPS.size)


def within(values: dict, expected: dict) -> bool:
    return all(abs(values[p] - v) <= TOLERANCE[p] * abs(v) for p, v in expected.items())


@pytest.mark.parametrize("law", ["inverse_log", "stretched_exp"])
def test_fit_recovers_known_parameters_within_tolerance(law):
    fit = fit_law(law, TAPS, synthetic(law, TRUE[law]))
    assert fit.ok, fit.message
    assert within(fit.values, TRUE[law]), (fit.values, TRUE[law])
    # the reported 1-sigma errors are honest: the truth lies within 4 sigma of every estimate
    for p, v in TRUE[law].items():
        assert abs(fit.values[p] - v) <= 4 * fit.errors[p] + 1e-12, (p, fit.values[p], fit.errors[p], v)
    assert fit.rmse == pytest.approx(NOISE_KGPM3, rel=0.15)


@pytest.mark.parametrize("law", ["inverse_log", "stretched_exp"])
@pytest.mark.parametrize("factor", [0.8, 1.25])
def test_the_check_rejects_wrong_parameters(law, factor):
    fit = fit_law(law, TAPS, synthetic(law, TRUE[law]))
    for p in LAWS[law].parameters:
        wrong = dict(TRUE[law])
        if p in ("rho_f", "rho_inf", "rho_0"):
            wrong[p] = wrong[p] + (factor - 1.0) * 0.1 * wrong[p]    # +/- 2-2.5 %: far outside 0.2 %
        else:
            wrong[p] = wrong[p] * factor
        assert not within(fit.values, wrong), (p, fit.values, wrong)


def test_the_laws_are_told_apart_by_their_residuals():
    rho = synthetic("stretched_exp", TRUE["stretched_exp"])
    fits = fit_all(TAPS, rho)
    assert fits["stretched_exp"].rmse < 0.6 < fits["inverse_log"].rmse


def test_too_few_points_flat_curves_and_bad_input_are_refused_clearly():
    short = fit_law("inverse_log", [0, 1, 2, 3], [1.0, 1.1, 1.15, 1.17])
    assert not short.ok and "at least 5" in short.message
    flat = fit_law("stretched_exp", range(10), [1500.0] * 10)
    assert not flat.ok and "flat" in flat.message
    with pytest.raises(ValueError, match="3 tap counts but 2"):
        fit_law("inverse_log", [0, 1, 2], [1.0, 2.0])
    with pytest.raises(ValueError, match="allowed inverse_log, stretched_exp"):
        fit_law("power_law", [0, 1], [1, 2])


def test_describe_prints_every_parameter_with_its_unit_and_error():
    fit = fit_law("inverse_log", TAPS, synthetic("inverse_log", TRUE["inverse_log"]))
    text = "\n".join(fit.describe("kg/m^3"))
    for p in ("rho_f", "delta_rho", "B", "tau"):
        assert p in text
    assert "+/-" in text and "kg/m^3" in text and "taps" in text
