"""How long a tapped bed takes to come to rest: the measurement behind tap.rest_before_reading_s's default.

Each case pours a small bed, taps it 3 times (headless, vtap_sim.experiment.Experiment) and then holds the plate at
rest, sampling every SAMPLE_S after the last impact: the read bed height (free-surface level, what a person reads),
the kinetic energy per grain and the fastest grain. Prints, per case, the end of the tap cycle and when the read
height came (for good) within 1e-2 and 1e-3 grain diameters of its level WATCH_S after the impact; writes
<out>/<case>.csv and <out>/rest_before_reading.png.

    .venv/bin/python scripts/measure_rest_before_reading.py [-o DIR] [CASE ...]     (cases: tiny smoke usp2 usp1)

About 5 minutes for all four on 2 idle cores. Deterministic: the same cases give the same numbers.
"""
from __future__ import annotations

import argparse
import json
import math
import pathlib
from typing import Dict

import numpy as np

WATCH_S = 0.6    # watched after the last impact; the level at its end is taken as the bed's final level
SAMPLE_S = 0.002
TAPS = 3
REPO = pathlib.Path(__file__).resolve().parent.parent
# 300 grains of tiny.yaml's soft glass in a 16 mm cylinder (as scenarios/sweeps/drop_height.yaml), on a USP preset
BED300 = {"fill.count": 300, "container.diameter_m": 0.016, "container.height_m": 0.06, "tap.extension_taps": 0,
          "tap.amplitude_m": None, "tap.frequency_hz": None, "tap.lift_fraction": None, "tap.lift_shape": None,
          "tap.impact_duration_s": None}
CASES = {"tiny": ("tiny.yaml", None), "smoke": ("smoke.yaml", None),
         "usp2": ("tiny.yaml", {**BED300, "tap.profile": "usp616_method2_low_drop"}),
         "usp1": ("tiny.yaml", {**BED300, "tap.profile": "usp616_method1_high_drop"})}


def settled_after(t: np.ndarray, ok: np.ndarray) -> float:
    """The first time after which `ok` holds to the end (nan: it never does for good)."""
    bad = np.flatnonzero(~ok)
    if bad.size == 0:
        return float(t[0])
    return math.nan if bad[-1] == len(t) - 1 else float(t[bad[-1] + 1])


def measure(case: str) -> Dict[str, object]:
    import vtap_scenario
    from vtap_bringup.headless_run import pour
    from vtap_scenario.variants import with_changes
    from vtap_sim.experiment import Experiment
    from vtap_tapper.tap_profiles import knots_for_taps

    file, changes = CASES[case]
    scenario = vtap_scenario.load_file(REPO / "scenarios" / file)
    if changes:
        scenario = with_changes(scenario, case, changes)
    exp = Experiment(scenario, threads=1)
    pour(exp)
    profile = scenario.tap_profile()
    knots = knots_for_taps(profile, 1, TAPS, exp.time_s)
    world = exp.world
    world.set_container_trajectory(knots.t_s, knots.z_m, knots.vz_mps)  # then held at rest (the last knot)
    impact_s, cycle_end_s = float(knots.impact_t_s[-1]), float(knots.reading_t_s[-1])
    dt = float(world.dt_s)
    world.step(max(1, math.ceil((impact_s - world.time_s) / dt)))
    rows = []
    while world.time_s < impact_s + WATCH_S:
        world.step(max(1, int(round(SAMPLE_S / dt))))
        bed = exp.measure(TAPS)
        rows.append((world.time_s - impact_s, bed.kinetic_energy_j / bed.particle_count, bed.max_speed_mps,
                     bed.bed_height_m))
    t, ke, vmax, height = (np.array(c) for c in zip(*rows, strict=True))
    d = scenario.psd.mean_diameter_m
    off_d = (height - height[-1]) / d
    cycle_end = cycle_end_s - impact_s
    return {"case": case, "drop_mm": profile.amplitude_m * 1e3, "frequency_hz": profile.frequency_hz,
            "grains": int(world.n_particles), "restitution": scenario.grain_material.restitution,
            "cycle_end_after_impact_s": cycle_end,
            "height_off_at_cycle_end_d": float(np.interp(cycle_end, t, off_d)),
            "within_1e-2_d_after_cycle_end_s": settled_after(t, np.abs(off_d) < 1e-2) - cycle_end,
            "within_1e-3_d_after_cycle_end_s": settled_after(t, np.abs(off_d) < 1e-3) - cycle_end,
            "ke_below_1e-10_j_after_cycle_end_s": settled_after(t, ke < 1e-10) - cycle_end,
            "series": {"t_after_impact_s": t, "ke_per_grain_j": ke, "max_speed_mps": vmax, "height_off_d": off_d}}


def plot(results, path: pathlib.Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (top, bottom) = plt.subplots(2, 1, figsize=(7.5, 6.5), sharex=True)
    for r in results:
        s = r["series"]
        label = f"{r['case']}: {r['drop_mm']:g} mm at {r['frequency_hz']:.3g} Hz, {r['grains']} grains"
        line, = top.semilogy(s["t_after_impact_s"] * 1e3, np.maximum(np.abs(s["height_off_d"]), 1e-6), label=label)
        bottom.semilogy(s["t_after_impact_s"] * 1e3, s["ke_per_grain_j"], color=line.get_color())
        for ax in (top, bottom):
            ax.axvline(r["cycle_end_after_impact_s"] * 1e3, color=line.get_color(), ls=":", lw=1)
    top.axhline(1e-3, color="grey", ls="--", lw=1)
    top.set_ylabel("|read height - final| / grain diameter")
    top.set_title("After the last of 3 taps (dotted: end of the cycle, where vtap used to read)", fontsize=9)
    top.legend(fontsize=7)
    bottom.axhline(1e-10, color="grey", ls="--", lw=1)
    bottom.set_ylabel("kinetic energy per grain [J]")
    bottom.set_xlabel("time after the impact [ms]")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("cases", nargs="*", metavar="CASE", help="any of " + ", ".join(CASES) + " (default: all)")
    parser.add_argument("-o", "--out", default="runs/rest-before-reading", help="output directory")
    args = parser.parse_args()
    unknown = [c for c in args.cases if c not in CASES]
    if unknown:
        parser.error(f"CASE {unknown[0]!r}: allowed " + ", ".join(CASES))
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    results = []
    for case in args.cases or list(CASES):
        r = measure(case)
        s = r["series"]
        np.savetxt(out / f"{case}.csv", np.column_stack([s[k] for k in s]), delimiter=",", header=",".join(s),
                   comments="")
        print(json.dumps({k: v for k, v in r.items() if k != "series"}), flush=True)
        results.append(r)
    plot(results, out / "rest_before_reading.png")
    print(f"plot: {out / 'rest_before_reading.png'}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
