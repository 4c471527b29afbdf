"""The PSD section is exactly what the engine takes: psd.from_dict accepts it and agrees on the statistics.
Skipped while the engine is not built."""
import pytest

from vtap_scenario import load_psd

CASES = [
    {"kind": "normal", "mean_m": 2e-3, "std_m": 0.2e-3, "min_m": 1.6e-3, "max_m": 2.4e-3},
    {"kind": "uniform", "min_m": 1.8e-3, "max_m": 2.2e-3},
    {"kind": "lognormal", "median_m": 1e-3, "geometric_std": 1.3, "min_m": 0.5e-3, "max_m": 2e-3},
    {"kind": "multimodal", "diameters_m": [3.5e-3, 0.5e-3, 0.1e-3], "mass_fractions": [70, 20, 10],
     "relative_std": 0.1},
    {"kind": "sieve", "edges_m": [1e-3, 1.5e-3, 2e-3], "mass_fractions": [1, 3]},
]


@pytest.mark.parametrize("case", CASES, ids=[c["kind"] for c in CASES])
def test_engine_accepts_and_agrees(case):
    engine_psd = pytest.importorskip("vtap_engine.psd", reason="vtap_engine is not built")
    ours = load_psd(case)
    theirs = engine_psd.from_dict(ours.to_dict())
    assert abs(ours.max_diameter_m / theirs.max_diameter_m - 1) < 1e-9
    assert abs(ours.min_diameter_m / theirs.min_diameter_m - 1) < 1e-9
    assert abs(ours.mean_diameter_m / theirs.mean_diameter_m - 1) < 1e-3
    assert abs(ours.mean_cube_diameter_m3 / theirs.moment(3) - 1) < 1e-3


def test_fill_check_predicts_the_engines_insertion_column():
    """The load-time fill check computes the insertion column the way vtap_engine.insertion.region_height_for does."""
    import math
    from pathlib import Path

    engine_psd = pytest.importorskip("vtap_engine.psd", reason="vtap_engine is not built")
    insertion = pytest.importorskip("vtap_engine.insertion", reason="vtap_engine is not built")
    from vtap_scenario import feasibility, load

    s = load(Path(__file__).resolve().parents[3] / "scenarios" / "default.yaml")
    if s.fill.count is not None:  # by count the check uses the PSD's mean grain volume (sampling error ~1.5 % here)
        amount = {"count": s.fill.count}
    else:
        amount = {"mass_kg": s.fill.mass_kg, "density_kgpm3": s.grain_material.density_kgpm3}
    d = engine_psd.from_dict(s.psd.to_dict()).sample_diameters_m(**amount, seed=s.fill_seed)
    radius_m = s.container.diameter_m / 2
    engine_h = insertion.region_height_for(d / 2, radius_m=radius_m, packing_fraction=s.fill.column.packing_fraction)
    ours_h = feasibility.fill_solid_volume_m3(s) / (s.fill.column.packing_fraction * math.pi * radius_m**2) \
        + s.psd.max_diameter_m
    assert abs(ours_h / engine_h - 1) < 0.03
