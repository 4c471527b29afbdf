"""The paper's Table 3-1: our final density against theirs, case by case, with the difference explained.

Our figure is the exact bulk packing fraction (2 mean diameters away from the wall, floor and free surface) after
the last tap, or of the poured bed for case 5 (no vibration). The paper does not say which region its "final
density" covers, nor its material parameters or tap count (see the scenario files).

Full mode (the full-size scenarios, hours here) compares each case with the paper's value within 0.02. Quick mode
runs the *_scaled scenarios (narrower cylinders, about 8 diameters deep, 4 taps): their numbers are not the paper's
experiment, so quick mode prints the table with the differences and what explains them, and attaches no pass/fail
to it (informational); the physics checks (wall effect, RCP, ...) carry the pass/fail in quick mode. Quick mode
also lists the full-size cases whose runs the cache already holds (from `vtap validate --full`, or one case run on
its own), compared within 0.02 as in full mode, without running the others.
"""
from __future__ import annotations

import math
from typing import Dict, Sequence, Tuple

from vtap_validate import correlations as corr
from vtap_validate.checks import plotting
from vtap_validate.comparison import band, compare
from vtap_validate.registry import FULL, QUICK, Check, Context, Outcome
from vtap_validate.run_cache import run_error

PAPER = {1: 0.6402, 2: 0.6434, 3: 0.6091, 4: 0.6270, 5: 0.6525}
TOLERANCE = 0.02  # full size: the same experiment, up to the unknown material parameters and tap count


def _explain(case: int, s, rec, mode: str) -> str:
    d = s.psd.mean_diameter_m
    parts = []
    depth_d = rec["pour"]["bed_height_m"] / d
    if mode == QUICK:
        parts.append(f"scaled: D/d {s.container.diameter_m / d:.0f} (paper {0.1 / d if case < 5 else 0.036 / d:.0f}), "
                     f"{rec['pour']['particle_count']} grains, bed {depth_d:.1f} d deep")
        if depth_d <= 4.0:
            parts.append("too shallow for a floor + surface margin of 2 d each: the bulk region is the whole height "
                         "(floor layer included)")
        elif depth_d < 6.0:
            parts.append(f"the bulk region (2 d off floor and surface) is only {depth_d - 4.0:.1f} d thick: a small, "
                         "noisy sample")
        if case < 5:
            parts.append(f"{rec['taps']['tap_index'][-1]} taps only")
    m = s.measurement
    slab_m = rec["pour"]["bed_height_m"] - m.bottom_exclusion_m - m.surface_exclusion_m
    # a wide PSD: the margins are 2 number-mean diameters (case 5: 95 % of the grains are 1 mm fines), so a bulk
    # region thick in mean diameters can be thinner than one coarse grain (equal spheres: said above, in d)
    if 0.0 < slab_m < s.psd.max_diameter_m and s.psd.max_diameter_m > 1.5 * d:
        parts.append(f"the bulk region is {slab_m * 1e3:.1f} mm thick, less than the largest grains "
                     f"({s.psd.max_diameter_m * 1e3:.0f} mm): its packing depends on where the few of them lie")
    if case == 5:
        parts.append("proportions assumed (mass 70:20:10)")
    else:
        parts.append("tap count not given by the paper")
    parts.append("material parameters not given by the paper")
    return "; ".join(parts)


def _final_packing(s, rec) -> float:
    if run_error(rec):
        return math.nan
    return rec["pour"]["bulk_packing_fraction"] if s.pour_only else rec["taps"]["bulk_packing_fraction"][-1]


def _row(case: int, label: str, name: str, s, rec, mode: str) -> Sequence[str]:
    value = _final_packing(s, rec)
    why = f"the run failed: {run_error(rec).split(';')[0]}" if run_error(rec) else _explain(case, s, rec, mode)
    return (label, name, "n/a" if math.isnan(value) else f"{value:.4f}", f"{PAPER[case]:.4f}",
            "n/a" if math.isnan(value) else f"{value - PAPER[case]:+.4f}", why)


def _full_size_in_cache(ctx: Context) -> Dict[int, Tuple[object, dict]]:
    """Quick mode: the full-size cases whose runs the cache holds (a `--full` suite, or one run on its own), read
    without running anything, so that a full-size result made once shows on the quick page too."""
    found = {}
    for case in sorted(PAPER):
        s = ctx.scenario(f"table3_1_case{case}")
        rec = ctx.cache.cached(s)
        if rec is not None:
            found[case] = (s, rec)
    return found


def run(ctx: Context) -> Outcome:
    outcome = Outcome()
    header = ("case", "scenario", "vtap", "paper", "difference", "why they differ")
    names = {case: f"table3_1_case{case}" + ("_scaled" if ctx.mode == QUICK else "") for case in sorted(PAPER)}
    scenarios = {case: ctx.scenario(name) for case, name in names.items()}
    records = dict(zip(scenarios, ctx.cache.run_many(list(scenarios.values())), strict=True))  # side by side
    ours = [_final_packing(scenarios[case], records[case]) for case in names]
    theirs = [PAPER[case] for case in names]
    rows = [_row(case, f"{case}" + (" (scaled)" if ctx.mode == QUICK else ""), name, scenarios[case], records[case],
                 ctx.mode) for case, name in names.items()]
    if ctx.mode == FULL:
        for case, value in zip(names, ours, strict=True):
            outcome.comparisons.append(compare(f"Table 3-1 case {case}: final packing", value,
                                               band(PAPER[case], TOLERANCE, corr.PAPER_TABLE_3_1)))
    outcome.tables.append(("Table 3-1: final packing fraction, vtap vs the paper", header, rows))
    if not any(math.isnan(v) for v in ours[2:4]):
        outcome.notes.append(f"cases 3 and 4 differ only in the number of grains (bed depth): paper case 4 - case 3 = "
                             f"{PAPER[4] - PAPER[3]:+.4f}, vtap {ours[3] - ours[2]:+.4f}")
    full = _full_size_in_cache(ctx) if ctx.mode == QUICK else {}
    if ctx.mode == QUICK:
        outcome.notes.append("quick mode: scaled cases, informational (no pass/fail); `vtap validate --full` runs the "
                             "full-size cases (hours) and compares within 0.02")
    if full:
        for case, (s, rec) in full.items():
            outcome.comparisons.append(compare(f"Table 3-1 case {case} (full size, from the run cache): final packing",
                                               _final_packing(s, rec),
                                               band(PAPER[case], TOLERANCE, corr.PAPER_TABLE_3_1)))
            if not run_error(rec):
                taps = "" if s.pour_only else (f"; poured bulk packing {rec['pour']['bulk_packing_fraction']:.4f}, "
                                               f"{rec['taps']['message']}")
                outcome.notes.append(f"case {case} at full size: {rec['pour']['message']}{taps}")
        if {3, 4} <= full.keys() and not any(run_error(full[c][1]) for c in (3, 4)):
            outcome.notes.append(f"cases 3 and 4 at full size: vtap case 4 - case 3 = "
                                 f"{_final_packing(*full[4]) - _final_packing(*full[3]):+.4f} (paper "
                                 f"{PAPER[4] - PAPER[3]:+.4f})")
        outcome.tables.append(("Table 3-1 at full size: the cases the run cache holds (not run by quick mode)", header,
                               [_row(case, f"{case}", s.name, s, rec, FULL) for case, (s, rec) in full.items()]))
    fig, ax = plotting.figure(6.0, 3.8)
    x = list(range(1, len(ours) + 1))
    width = 0.27 if full else 0.36
    ax.bar([i - width / 2 * (2 if full else 1) for i in x], theirs, width=width, color="0.6",
           label="paper (Table 3-1)")
    ax.bar([i + (0.0 if full else width / 2) for i in x], [0.0 if math.isnan(v) else v for v in ours], width=width,
           color="tab:blue", label="vtap" + (" (scaled cases)" if ctx.mode == QUICK else ""))
    if full:
        values = [_final_packing(*full[case]) for case in full]
        ax.bar([case + width for case in full], [0.0 if math.isnan(v) else v for v in values], width=width,
               color="tab:green", label="vtap, full size (run cache)")
    ax.set_xticks(x, [f"case {i}" for i in x])
    ax.set_ylim(0.45, 0.7)
    ax.set_ylabel("final packing fraction")
    ax.set_title(f"Table 3-1 ({ctx.mode})")
    ax.legend(fontsize=8, loc="lower right")
    outcome.plots.append(plotting.save(fig, ctx.out_dir / "table_3_1.png"))
    return outcome


CHECK = Check("table_3_1", "The paper's Table 3-1 cases", (QUICK, FULL), run, __doc__ or "",
              informational_modes=(QUICK,))
