"""Poured packing of equal spheres against the cylinder/grain diameter ratio D/d (the paper's Figure 3-1), compared
with the Benyahia-O'Neill correlation eps = 0.390 + 1.740 / (D/d + 1.140)^2 within 0.02 for D/d >= 7.

Which region: the correlation is the mean porosity of a long packed bed, measured (in the experiments it was fitted
to) by filling the bed's whole volume, so it includes the loose layer at the wall: that is what makes it depend on
D/d. We therefore measure over the whole cross-section (scenario wall_effect_mono: measurement.wall_exclusion_m = 0)
and leave out only the 2 diameters at the floor and below the free surface, whose layering a long bed does not have
(the correlation has no height in it). Excluding the wall region instead would measure the core, which the
correlation's D/d dependence does not describe.

The grains are glass beads (friction 0.092, measured for glass spheres by Foerster et al. 1994; see the scenario),
the material of the experiments behind the correlation. One extra point, shown but not checked: D/d = 10 with
friction 0.5 (grains and wall), the other scenarios' value, to show how much the poured packing depends on it
(frictional grains poured gently pack looser). A second column, the core (2 d off the wall), shows the two parts of
the mean: a core denser than the correlation's long-bed limit, a wall zone looser than its D/d term.

The sweep changes only container.diameter_m and fill.count (same bed depth: 8 d quick, 16 d full); each point is a
variant of scenarios/wall_effect_mono.yaml named wall_effect_mono_Dd<ratio>.
"""
from __future__ import annotations

import math

import numpy as np

from vtap_validate import correlations as corr
from vtap_validate.checks import plotting
from vtap_validate.comparison import band, compare
from vtap_validate.registry import FULL, QUICK, Check, Context, Outcome
from vtap_validate.run_cache import require_ok, variant

BASE = "wall_effect_mono"
RATIOS = {QUICK: (4, 7, 10, 13), FULL: (4, 5, 6, 7, 8, 10, 13, 16, 20, 25)}
DEPTH_D = {QUICK: 8.0, FULL: 16.0}   # bed depth in grain diameters
MIN_RATIO = 7                        # the check's domain (the issue: D/d >= 7)
TOLERANCE = 0.02                     # the tolerance on the packing fraction
FRICTION_PROBE, FRICTION_PROBE_RATIO = 0.5, 10  # one extra, unchecked point: glass's 0.092 -> 0.5 at D/d = 10


def sweep(ctx: Context, mode: str):
    base = ctx.scenario(BASE)
    d = base.psd.mean_diameter_m
    out = []
    for ratio in RATIOS[mode]:
        count = int(round(0.9 * ratio**2 * DEPTH_D[mode]))  # phi ~ 0.6 of a bed DEPTH_D d deep: 1.5 phi (D/d)^2 h/d
        height = max(base.container.height_m, 4.0 * DEPTH_D[mode] * d)
        s = variant(base, f"{BASE}_Dd{ratio}", {"container.diameter_m": ratio * d, "fill.count": count,
                                                "container.height_m": height})
        out.append((ratio, s))
    return out


def run(ctx: Context) -> Outcome:
    outcome = Outcome()
    points = []
    variants = sweep(ctx, ctx.mode)
    # the D/d = 10 point again with the other scenarios' friction: how much the packing owes to friction
    base = next(s for r, s in variants if r == FRICTION_PROBE_RATIO)
    probe = variant(base, f"{base.name}_mu{FRICTION_PROBE}",
                    {f"materials.{base.fill.material}.friction": FRICTION_PROBE})
    *records, probe_record = ctx.cache.run_many([s for _, s in variants] + [probe])  # side by side with --jobs
    for (ratio, _), rec in zip(variants, records, strict=True):
        rec = require_ok(rec)
        points.append((ratio, rec["pour"]["particle_count"], rec["pour"]["bulk_packing_fraction"],
                       rec["pour"]["apparent_packing_fraction"], rec["pour"].get("core_packing_fraction", math.nan)))
    rows = []
    for ratio, n, phi, apparent, core in points:
        expected = float(corr.benyahia_oneill_packing(ratio))
        rows.append((f"{ratio}", f"{n}", f"{phi:.4f}", f"{expected:.4f}", f"{phi - expected:+.4f}",
                     "n/a" if math.isnan(core) else f"{core:.4f}", f"{apparent:.4f}"))
        if ratio >= MIN_RATIO:
            outcome.comparisons.append(compare(f"poured packing (whole cross-section) at D/d = {ratio}", phi,
                                               band(expected, TOLERANCE, "Benyahia & O'Neill 2005")))
    ratio = FRICTION_PROBE_RATIO
    rec = require_ok(probe_record)
    phi, core = rec["pour"]["bulk_packing_fraction"], rec["pour"].get("core_packing_fraction", math.nan)
    expected = float(corr.benyahia_oneill_packing(ratio))
    rows.append((f"{ratio} (friction {FRICTION_PROBE}, not checked)", f"{rec['pour']['particle_count']}", f"{phi:.4f}",
                 f"{expected:.4f}", f"{phi - expected:+.4f}", "n/a" if math.isnan(core) else f"{core:.4f}",
                 f"{rec['pour']['apparent_packing_fraction']:.4f}"))
    base_phi = next(p[2] for p in points if p[0] == FRICTION_PROBE_RATIO)
    friction = base.materials[base.fill.material].friction
    outcome.notes.append(f"friction at D/d = {ratio}: {friction:g} -> {FRICTION_PROBE:g} moves the whole-section "
                         f"packing from {base_phi:.4f} to {phi:.4f} (correlation {expected:.4f}): poured beds of "
                         "frictional grains are looser than the beds of glass beads the correlation was fitted to")
    long_bed = float(corr.benyahia_oneill_packing(math.inf))
    outcome.notes.append(f"core vs whole section: the correlation's long-bed limit is {long_bed:.3f}; where the core "
                         "(2 d off the wall) packs denser than that, the wall zone is looser than the correlation's "
                         "D/d term, so the agreement is of the mean, not of the radial profile")
    outcome.tables.append(("Poured packing fraction vs D/d (whole cross-section, 2 d off floor and surface)",
                           ("D/d", "grains", "measured (whole section)", "Benyahia-O'Neill", "difference",
                            "core (2 d off the wall)", "apparent (instrument)"),
                           rows))
    outcome.notes.append(corr.BENYAHIA_ONEILL)
    fig, ax = plotting.figure()
    x = np.linspace(3.0, max(r for r, *_ in points) + 2.0, 200)
    y = corr.benyahia_oneill_packing(x)
    ax.plot(x, y, "k-", label="Benyahia & O'Neill (2005)")
    ax.fill_between(x, y - TOLERANCE, y + TOLERANCE, color="0.85", label="± 0.02")
    ax.axvline(MIN_RATIO, color="0.6", ls=":", lw=1)
    ax.plot([p[0] for p in points], [p[2] for p in points], "o", color="tab:blue", label="vtap: whole section")
    ax.plot([p[0] for p in points], [p[3] for p in points], "s", mfc="none", color="tab:orange",
            label="vtap: apparent (mass / πR²h)")
    if not all(math.isnan(p[4]) for p in points):
        ax.plot([p[0] for p in points], [p[4] for p in points], "^", mfc="none", color="tab:green",
                label="vtap: core (2 d off the wall)")
    ax.set_xlabel("cylinder / grain diameter D/d")
    ax.set_ylabel("packing fraction")
    ax.set_title(f"Wall effect, poured equal spheres ({ctx.mode})")
    ax.legend(loc="lower right", fontsize=8)
    outcome.plots.append(plotting.save(fig, ctx.out_dir / "wall_effect.png"))
    return outcome


CHECK = Check("wall_effect", "Poured packing vs D/d (Benyahia-O'Neill)", (QUICK, FULL), run, __doc__ or "")
