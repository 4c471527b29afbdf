"""Shared fixture: a minimal valid scenario (as plain data) for the error tests to break one field at a time."""
import copy

import pytest

MINIMAL = {
    "name": "minimal",
    "materials": {"glass": {"density_kgpm3": 2500.0, "youngs_modulus_pa": 5e7, "poisson_ratio": 0.3,
                            "restitution": 0.5, "friction": 0.5}},
    "container": {"diameter_m": 0.024, "height_m": 0.12, "material": "glass"},
    "psd": {"kind": "normal", "mean_m": 2e-3, "std_m": 0.2e-3, "min_m": 1.6e-3, "max_m": 2.4e-3},
    "fill": {"material": "glass", "mass_kg": 0.018},
}


@pytest.fixture
def minimal():
    return copy.deepcopy(MINIMAL)
