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
"""
from __future__ import annotations

import math

from vtap_validate.checks import plotting
from vtap_validate.comparison import at_least, compare
from vtap_validate.registry import FULL, QUICK, Check, Context, Outcome
from vtap_validate.run_cache import run_error

BLENDS = (("blend_monomodal", "monomodal 4 mm"), ("blend_58_28_14_narrow", "58:28:14 narrow"),
          ("blend_70_20_10_narrow", "70:20:10 narrow"), ("blend_70_20_10_broad", "70:20:10 broad"))
PAPER = "Ferrez et al., section 1"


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
                         "n/a"))
            continue
        phi[name] = rec["taps"]["bulk_packing_fraction"][-1]
        outcome.notes.append(f"{label} pour: {rec['pour']['message']}")
        rows.append((label, name, f"{rec['pour']['particle_count']}", sampled_mass_fractions(scenario),
                     f"{rec['pour']['bulk_packing_fraction']:.4f}", f"{phi[name]:.4f}"))
    for better, worse, what in (("blend_70_20_10_narrow", "blend_58_28_14_narrow", "70:20:10 minus 58:28:14"),
                                ("blend_70_20_10_broad", "blend_70_20_10_narrow", "broad minus narrow 70:20:10"),
                                ("blend_58_28_14_narrow", "blend_monomodal", "58:28:14 minus monomodal")):
        outcome.comparisons.append(compare(f"tapped packing, {what}", phi[better] - phi[worse], at_least(0.0, PAPER)))
    outcome.tables.append(("Blends: bulk packing fraction",
                           ("blend", "scenario", "grains", "mass fractions as sampled (declared)", "poured", "tapped"),
                           rows))
    fig, ax = plotting.figure(6.0, 3.6)
    ax.bar(range(len(BLENDS)), [0.0 if math.isnan(phi[n]) else phi[n] for n, _ in BLENDS], color="tab:blue")
    ax.set_xticks(range(len(BLENDS)), [lbl for _, lbl in BLENDS], fontsize=8)
    ax.set_ylim(0.5, 0.8)
    ax.set_ylabel("tapped bulk packing fraction")
    ax.set_title("Blends (scaled size ratio 7:2.5:1)")
    outcome.plots.append(plotting.save(fig, ctx.out_dir / "blends.png"))
    return outcome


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
