"""The per-setting figures and the plots, from made-up rows (no simulation): grouping over seeds, the Wilson interval
of the clogging probability, the ternary coordinates, and which plots a sweep's shape produces."""
import math

import pytest

from vtap_sweep import aggregate, plots


def _tap_row(blend, std, seed, tapped, hausner):
    return {"point_id": f"{blend}-{std}-{seed}", "seed": seed, "kind": "tap_test",
            "changes": {"psd.mass_fractions": list(blend), "psd.relative_std": std},
            "pour": {"bulk_density_kgpm3": tapped / hausner},
            "report": {"tapped_density_kgpm3": tapped, "bulk_density_kgpm3": tapped / hausner,
                       "hausner_ratio": hausner}}


def _hourglass_row(ratio, seed, clogged):
    return {"point_id": f"{ratio}-{seed}", "seed": seed, "kind": "hourglass",
            "changes": {"hourglass.orifice_sweep": [ratio]},
            "hourglass": {"orifice_to_grain_ratio": ratio, "clogged": clogged, "steady_rate_kgps": None}}


def test_settings_group_seeds_and_give_mean_and_sample_sd():
    rows = [_tap_row((0.7, 0.2, 0.1), 0.02, s, t, 1.05) for s, t in ((1, 1500.0), (2, 1510.0), (3, 1520.0))]
    rows.append(_tap_row((0.58, 0.28, 0.14), 0.02, 1, 1480.0, 1.08))
    groups = aggregate.settings(rows)
    assert [len(g.rows) for g in groups] == [3, 1]
    mean, sd, n = groups[0].mean_std("tapped_density_kgpm3")
    assert (mean, n) == (1510.0, 3) and sd == pytest.approx(10.0, rel=1e-12)
    assert groups[1].mean_std("tapped_density_kgpm3")[1] == 0.0


def test_clogging_probability_has_the_wilson_interval():
    rows = [_hourglass_row(3.0, s, s <= 3) for s in range(1, 5)]
    (g,) = aggregate.settings(rows)
    clogged, runs, low, high = g.clogging()
    assert (clogged, runs) == (3, 4)
    # Wilson 1927 closed form at p = 0.75, n = 4, z = 1.96: 0.301 .. 0.954
    assert low == pytest.approx(0.3006, abs=5e-4) and high == pytest.approx(0.9544, abs=5e-4)


def test_ternary_coordinates_put_the_pure_components_at_the_corners():
    assert plots.ternary_xy((1, 0, 0)) == (0, 0)
    assert plots.ternary_xy((0, 1, 0)) == (1, 0)
    x, y = plots.ternary_xy((0, 0, 1))
    assert x == 0.5 and y == pytest.approx(math.sqrt(3) / 2)
    assert plots.blend_label((0.7, 0.2, 0.1)) == "70:20:10"


def test_a_blend_sweep_gets_the_ternary_and_hausner_plots_and_an_hourglass_one_the_clogging_plot(tmp_path):
    blends = [(0.7, 0.2, 0.1), (0.58, 0.28, 0.14), (0.6, 0.3, 0.1)]
    rows = [_tap_row(b, std, s, 1400.0 + 100 * b[0] + 10 * s, 1.04 + 0.01 * s)
            for b in blends for std in (0.02, 0.15) for s in (1, 2)]
    written = {p.name for p in plots.write_plots(aggregate.settings(rows), tmp_path / "blend", ("7", "2.5", "1"))}
    # and the broad vs narrow comparison, density vs relative_std with one line per blend
    assert written == {"ternary_tapped_density.png", "hausner_vs_blend.png", "density_vs_relative_std.png"}
    hg = [_hourglass_row(r, s, r < 4) for r in (3.0, 4.0, 6.0) for s in (1, 2)]
    assert [p.name for p in plots.write_plots(aggregate.settings(hg), tmp_path / "hg")] == ["clogging_vs_orifice.png"]
    for p in list((tmp_path / "blend" / "plots").iterdir()) + list((tmp_path / "hg" / "plots").iterdir()):
        assert p.stat().st_size > 10_000
