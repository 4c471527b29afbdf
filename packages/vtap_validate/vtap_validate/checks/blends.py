"""The paper's blend claims (section 1): the tri-modal mass ratio 70:20:10 packs denser than Farris's 58:28:14,
broad fractions denser than narrow ones, and every blend denser than one size alone.

Runs the scaled blend scenarios (scenarios/blend_*.yaml: sizes 7 / 2.5 / 1 mm, since 35:5:1 is out of reach) and
compares the bulk packing fraction after the last tap. Informational in quick mode, deciding in full mode (the same
scenarios: they are scaled already). The scenarios use E = 2e7 Pa and an overlap guard of 35 % of the smaller radius:
with 5e6 Pa and the default 10 % guard the engine stopped the tri-modal pours within milliseconds (a 7 mm grain
landing on a 1 mm one overlaps it by more than 10 % of the smaller radius), and a run the engine stops has no figure
(its comparisons fail, the reason is in the table).

How each pour ended is listed with the table. Without settle.speed_quantile the tri-modal pours stopped at
settle.max_time_s (3 s) rather than settle, with a kinetic energy per grain far below the threshold, held by
settle.max_speed_mps. Measured in session 15 (the 70:20:10 narrow pour followed grain by grain from 0.7 s): the
fastest grains are 1 mm fines wedged between a coarse grain and the wall (or two coarse grains), rolling to and fro
along the groove at ~0.1 m/s with their energy constant to 1e-5: without rolling resistance (these materials have
none) nothing dissipates a grain that rolls without slipping at steady overlaps (engine/tests/python/
test_world_motion.py), while the skeleton is at rest from ~0.4 s. The blend scenarios therefore use
settle.speed_quantile 0.99: the pour ends once all but the fastest 1 % of the grains are still.

The table gives each bed's composition as sampled. Drawn from the mixture one by one until the fill mass is
reached, a 30 g bed with ~50 coarse grains holds its modes' mass fractions only to about +-0.1 (one coarse grain is
1.3 % of the mass), and a comparison of two blends is then also one of two draws; the blend scenarios therefore use
fill.sampling: per_class, which draws each mode to its own share (within half a grain).

One draw is still one bed: which grains land where in the interior of a 36 mm cylinder with ~50 coarse grains of
7 mm moves its packing by about 0.01-0.02 from seed to seed. The second table therefore pours each tri-modal blend
again with POUR_SEEDS (pour only: the taps are what makes a run cost ~40 min here) and the notes give the
differences seed by seed with their mean and its standard error. Measured (session 16, docs/validation.md, six
paired draws): 58:28:14 pours denser than 70:20:10, in the apparent packing in every draw and in the bulk packing in
all but one, by many standard errors; broad minus narrow is not resolved. That does not contradict the paper, whose
claim is for the size ratio 35:5:1: a coarse share of ~70 % is optimal when each finer mode fills the voids of the
coarser one without pushing its grains apart (Furnas 1931: a 0.64 packing of coarse grains with its voids filled by
fines is 1 / (1 + 0.36) = 74 % coarse by volume). A sphere passes the triangular window between three touching
spheres only below 2/sqrt(3) - 1 = 0.155 of their diameter. At 35:5:1 the medium and the fine grains both pass the
coarse grains' windows (5/35 = 0.14) and fill their voids; at 7:2.5:1 the medium grains do not (2.5/7 = 0.36), they
wedge the coarse grains apart, and the void-filling argument for 70:20:10 does not apply.
"""
from __future__ import annotations

import math
import statistics
from typing import Dict, List, Tuple

from vtap_validate.checks import plotting
from vtap_validate.checks.tap_runs import paired_difference
from vtap_validate.comparison import at_least, compare
from vtap_validate.registry import FULL, QUICK, Check, Context, Outcome
from vtap_validate.run_cache import run_error, variant

BLENDS = (("blend_monomodal", "monomodal 4 mm"), ("blend_58_28_14_narrow", "58:28:14 narrow"),
          ("blend_70_20_10_narrow", "70:20:10 narrow"), ("blend_70_20_10_broad", "70:20:10 broad"))
PAPER = "Ferrez et al., section 1"
# More draws of the tri-modal pours, pour only (their taps cost ~40 min a run here): the same seeds for each blend,
# so that the differences between blends are paired draw by draw.
POUR_SEEDS = (61, 62, 63, 64, 65, 66)
TRI_MODAL = BLENDS[1:]


def run(ctx: Context) -> Outcome:
    outcome = Outcome()
    phi = {}
    rows = []
    scenarios = [ctx.scenario(name) for name, _ in BLENDS]
    records = ctx.cache.run_many(scenarios)  # side by side with --jobs
    for (name, label), scenario, rec in zip(BLENDS, scenarios, records, strict=True):
        if run_error(rec):  # a blend the engine stopped: no figure (its comparisons fail), the reason in the table
            phi[name] = math.nan
            rows.append((label, name, "", sampled_mass_fractions(scenario), "FAILED: " + run_error(rec).split(";")[0],
                         "n/a", "n/a", "n/a"))
            continue
        phi[name] = rec["taps"]["bulk_packing_fraction"][-1]
        outcome.notes.append(f"{label} pour: {rec['pour']['message']}")
        rows.append((label, name, f"{rec['pour']['particle_count']}", sampled_mass_fractions(scenario),
                     f"{rec['pour']['bulk_packing_fraction']:.4f}", f"{phi[name]:.4f}",
                     f"{rec['pour']['apparent_packing_fraction']:.4f}", f"{rec['taps']['packing_fraction'][-1]:.4f}"))
    for better, worse, what in (("blend_70_20_10_narrow", "blend_58_28_14_narrow", "70:20:10 minus 58:28:14"),
                                ("blend_70_20_10_broad", "blend_70_20_10_narrow", "broad minus narrow 70:20:10"),
                                ("blend_58_28_14_narrow", "blend_monomodal", "58:28:14 minus monomodal")):
        outcome.comparisons.append(compare(f"tapped packing, {what}", phi[better] - phi[worse], at_least(0.0, PAPER)))
    outcome.tables.append(("Blends: packing fraction (bulk: the interior, compared; apparent: the cylinder's reading)",
                           ("blend", "scenario", "grains", "mass fractions as sampled (declared)", "bulk poured",
                            "bulk tapped", "apparent poured", "apparent tapped"), rows))
    poured = _pours_over_draws(ctx, outcome, dict(zip((name for name, _ in BLENDS), records, strict=True)))
    fig, ax = plotting.figure(6.0, 3.6)
    ax.bar(range(len(BLENDS)), [0.0 if math.isnan(phi[n]) else phi[n] for n, _ in BLENDS], color="tab:blue",
           label="tapped (the blend's run)")
    for k, (name, _) in enumerate(BLENDS):
        if name in poured:
            ax.plot([k + 0.25] * len(poured[name]), poured[name], "o", color="tab:orange", ms=4,
                    label="poured, each draw" if k == 1 else None)
    ax.legend(fontsize=8, loc="lower right")
    ax.set_xticks(range(len(BLENDS)), [lbl for _, lbl in BLENDS], fontsize=8)
    ax.set_ylim(0.5, 0.8)
    ax.set_ylabel("bulk packing fraction")
    ax.set_title("Blends (scaled size ratio 7:2.5:1)")
    outcome.plots.append(plotting.save(fig, ctx.out_dir / "blends.png"))
    return outcome


def pour_variants(ctx: Context) -> Dict[Tuple[str, int], object]:
    """Each tri-modal blend poured (no taps) with each of POUR_SEEDS."""
    return {(name, seed): variant(ctx.scenario(name), f"{name}_pour_seed{seed}", {"seed": seed, "tap.schedule": []})
            for seed in POUR_SEEDS for name, _ in TRI_MODAL}


def _pours_over_draws(ctx: Context, outcome: Outcome, main: Dict[str, dict]) -> Dict[str, List[float]]:
    """The poured packing of each tri-modal blend over several draws (its own run and POUR_SEEDS), and the paired
    differences between blends draw by draw: how far one draw of a 30 g bed can be trusted. Returns each blend's
    poured bulk packing, draw by draw."""
    variants = pour_variants(ctx)
    records = dict(zip(variants, ctx.cache.run_many(list(variants.values())), strict=True))  # side by side
    figure = {key: (math.nan, math.nan) if run_error(rec) else
              (rec["pour"]["bulk_packing_fraction"], rec["pour"]["apparent_packing_fraction"])
              for key, rec in records.items()}
    rows = []
    bulk: Dict[str, List[float]] = {}
    for name, label in TRI_MODAL:
        own = main[name]
        draws = [(math.nan, math.nan) if run_error(own) else
                 (own["pour"]["bulk_packing_fraction"], own["pour"]["apparent_packing_fraction"])]
        draws += [figure[(name, seed)] for seed in POUR_SEEDS]
        bulk[name] = [d[0] for d in draws]
        cells = []
        for k in (0, 1):
            values = [d[k] for d in draws]
            cells += [", ".join("n/a" if math.isnan(v) else f"{v:.4f}" for v in values), _mean_sd(values)]
        rows.append((label, f"{ctx.scenario(name).seed}, " + ", ".join(map(str, POUR_SEEDS)), *cells))
    outcome.tables.append(("Blends: poured packing over draws (the blend's own run, then pours of seeds "
                           + ", ".join(map(str, POUR_SEEDS)) + ")",
                           ("blend", "seeds", "bulk poured", "bulk mean ± sd", "apparent poured",
                            "apparent mean ± sd"), rows))
    for better, worse, what in (("blend_70_20_10_narrow", "blend_58_28_14_narrow", "70:20:10 minus 58:28:14"),
                                ("blend_70_20_10_broad", "blend_70_20_10_narrow", "broad minus narrow 70:20:10")):
        for k, which in ((0, "bulk"), (1, "apparent")):
            low = [figure[(worse, seed)][k] for seed in POUR_SEEDS]
            high = [figure[(better, seed)][k] for seed in POUR_SEEDS]
            mean, se = paired_difference(low, high)
            mean_text = "n/a" if math.isnan(mean) else f"{mean:+.4f}" + (
                f" ± {se:.4f} (standard error; {mean / se:+.1f} of them)" if se > 0 else "")
            outcome.notes.append(f"poured {which} packing, {what}, seed by seed ({', '.join(map(str, POUR_SEEDS))}): "
                                 + ", ".join("n/a" if math.isnan(h - w) else f"{h - w:+.4f}"
                                             for w, h in zip(low, high, strict=True)) + f"; mean {mean_text}")
    return bulk


def _mean_sd(values) -> str:
    """Mean ± sample standard deviation of the draws that have a figure."""
    values = [v for v in values if not math.isnan(v)]
    return f"{statistics.mean(values):.4f} ± {statistics.stdev(values):.4f}" if len(values) > 1 else "n/a"


def sampled_mass_fractions(scenario) -> str:
    """The bed's mass fraction per PSD mode as its pour samples it, with the declared ones (a multimodal PSD)."""
    import numpy as np
    from vtap_sim.world_builder import sample_fill

    diameters, classes = sample_fill(scenario)
    mass = np.bincount(classes, weights=np.asarray(diameters) ** 3)
    sampled = ":".join(f"{m:.3f}" for m in mass / mass.sum())
    declared = scenario.psd.to_dict().get("mass_fractions")
    return sampled if not declared else sampled + " (" + ":".join(f"{f / sum(declared):.2f}" for f in declared) + ")"


CHECK = Check("blends", "Tri-modal blends: 70:20:10 vs 58:28:14, broad vs narrow, vs monomodal", (QUICK, FULL), run,
              __doc__ or "", informational_modes=(QUICK,))
