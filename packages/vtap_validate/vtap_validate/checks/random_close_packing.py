"""Tapped beds of equal spheres approach random close packing (0.63-0.65) and never exceed it.

Measured: the exact bulk packing fraction (away from the wall, floor and surface by 2 diameters: the bed's interior,
the packing RCP refers to) of the tapped monodisperse runs: both USP methods' rested tap curves
(vtap_validate.checks.tap_runs.curve_variant: read after a rest, the bed still; in quick mode each an ensemble of 8
beds, tap_runs.curve_ensembles) and the paper's 4 mm cases 3 and 4 (read after every tap, at the end of its cycle).
Compared, on the mean curve (the ensemble's estimate of the packing: one bed's interior holds about 76 grains, and
its readings scatter by about +/- 0.01 as grains cross the sampled region's bounds): no reading above 0.65 (a random
packing of equal spheres cannot be denser without crystallising); the bed compacts (the last reading above the poured
one); and, for programs of at least 10 taps, the asymptote of the stretched exponential fitted to it lies in
0.63-0.65. The table gives the largest reading of any single bed beside it. Short (quick) programs
pin the asymptote down poorly: the fit may miss the band, which is then reported, not hidden.

One extra curve, shown but not checked: the scaled 3 mm drop with glass beads' friction (the wall-effect scenario's
0.092, grains and wall) instead of 0.5, to show which side of the band friction puts a tapped bed of equal spheres on:
with friction 0.5 the bed plateaus just below it; with 0.092 it packs above 0.65. Whether such a bed crystallised
is read from the bond order of its interior after the last tap (vtap_validate.structure: q6 and ten Wolde's
crystal-like grains), for both frictions.
"""
from __future__ import annotations

import math

from vtap_report.compaction_laws import fit_law
from vtap_validate import correlations as corr
from vtap_validate import structure
from vtap_validate.checks import plotting
from vtap_validate.checks.tap_runs import curve, curve_ensembles, curve_variant, rested_curve, run_named
from vtap_validate.comparison import at_least, at_most, compare, in_range
from vtap_validate.registry import FULL, QUICK, Check, Context, Outcome
from vtap_validate.run_cache import require_ok, variant

MIN_TAPS_FOR_ASYMPTOTE = 10  # a 4-parameter law on fewer readings fits anything: no asymptote is claimed from it
MONO_TABLE_CASES = (("table3_1_case3", "Table 3-1 case 3 (4 mm)"), ("table3_1_case4", "Table 3-1 case 4 (4 mm)"))
FRICTION_PROBE_BASE = "usp616_method2_scaled"  # the probe's bed and drop (scaled in both modes: minutes)
GLASS_SCENARIO = "wall_effect_mono"            # whose grains are glass beads: the probe takes their friction
# of the interior's grains: above it a dense bed is called crystallised (the friction-0.5 bed: ~1 %)
CRYSTAL_LIKE_FRACTION = 0.2


def _order_text(order: dict) -> str:
    return (f"{order['crystal_like_fraction']:.1%} of {order['grains']} grains crystal-like, mean q6 "
            f"{order['mean_q6']:.3f}")


def run(ctx: Context) -> Outcome:
    outcome = Outcome()
    key = "bulk_packing_fraction"
    runs = []  # (label, tap counts, the curve compared, the beds' curves)
    for ens in curve_ensembles(ctx).values():
        n, mean, _ = ens.mean_curve(key)
        label = ens.label if len(ens.seeds) == 1 else f"{ens.label}, mean of {len(ens.seeds)} beds"
        runs.append((label, n, mean, ens.curves(key)[1]))
    for base, label in MONO_TABLE_CASES:
        n, phi = curve(run_named(ctx, base), key)
        runs.append((label, n, phi, phi[None, :]))
    fig, ax = plotting.figure()
    ax.axhspan(corr.RCP_LOW, corr.RCP_HIGH, color="0.85", label="random close packing 0.63-0.65")
    rows = []
    for label, n, phi, each in runs:
        fit = fit_law("stretched_exp", n, phi)
        asymptote = fit.values["rho_inf"] if fit.ok else math.nan
        err = fit.errors["rho_inf"] if fit.ok else math.nan
        outcome.comparisons.append(compare(f"{label}: largest bulk packing over {int(n[-1])} taps", float(phi.max()),
                                           at_most(corr.RCP_HIGH, corr.RCP_SOURCE.split(" (")[0])))
        outcome.comparisons.append(compare(f"{label}: compaction, last minus poured bulk packing",
                                           float(phi[-1] - phi[0]), at_least(0.0, "tapping densifies a poured bed")))
        if n[-1] >= MIN_TAPS_FOR_ASYMPTOTE:
            outcome.comparisons.append(compare(f"{label}: asymptote of the bulk packing (stretched exp.)", asymptote,
                                               in_range(corr.RCP_LOW, corr.RCP_HIGH, "RCP"),
                                               note=f"± {err:.2g} (1σ)" if fit.ok else fit.message))
        rows.append((label, f"{int(n[-1])}", f"{phi[0]:.4f}", f"{phi[-1]:.4f}", f"{phi.max():.4f}",
                     f"{each.max():.4f}", f"{asymptote:.4f} ± {err:.2g}" if fit.ok else "no fit"))
        line, = ax.plot(n, phi, "o-", ms=3, lw=1, label=label)
        if each.shape[0] > 1:
            for row in each:
                ax.plot(n, row, "-", lw=0.5, alpha=0.3, color=line.get_color())
    probe_label, (n, phi), order, base_phi, base_order, mu, mu_glass = friction_probe(ctx)
    fit = fit_law("stretched_exp", n, phi)
    rows.append((f"{probe_label} (not checked)", f"{int(n[-1])}", f"{phi[0]:.4f}", f"{phi[-1]:.4f}",
                 f"{phi.max():.4f}", f"{phi.max():.4f}",
                 f"{fit.values['rho_inf']:.4f} ± {fit.errors['rho_inf']:.2g}" if fit.ok else "no fit"))
    ax.plot(n, phi, "s--", ms=3, lw=1, mfc="none", color="0.3", label=f"{probe_label} (not checked)")
    crystals = order["crystal_like_fraction"] >= CRYSTAL_LIKE_FRACTION
    where = ("not above 0.65" if phi.max() <= corr.RCP_HIGH else
             "above 0.65, and crystallised" if crystals else
             "above 0.65, denser than a random packing of equal spheres, yet not crystallised: a bed this narrow is "
             "layered in shells around the axis (the wall's layering), and with little friction the layers pack "
             "closer")
    outcome.notes.append(f"friction of the 3 mm drop's bed: {mu:g} -> {mu_glass:g} (glass beads, grains and wall) "
                         f"moves the last bulk reading from {base_phi[-1]:.4f} to {phi[-1]:.4f}, the largest to "
                         f"{phi.max():.4f}: {where}")
    outcome.notes.append(
        f"bond order of the interior after the last tap ({structure.__name__}: q6 neighbours within "
        f"{structure.NEIGHBOUR_CUTOFF_D:g} d, crystal-like with >= {structure.MIN_SOLID_BONDS} aligned bonds, ten "
        f"Wolde et al. 1996; FCC: q6 0.575, all crystal-like): friction {mu:g}: {_order_text(base_order)}; friction "
        f"{mu_glass:g}: {_order_text(order)}")
    outcome.tables.append(("Bulk packing fraction of tapped equal spheres",
                           ("run", "taps", "poured", "last", "largest", "largest of one bed",
                            "asymptote (stretched exp.)"), rows))
    outcome.notes.append(corr.RCP_SOURCE)
    ax.set_xlabel("taps n")
    ax.set_ylabel("bulk packing fraction (interior)")
    ax.set_title(f"Tapped equal spheres vs random close packing ({ctx.mode})")
    ax.legend(fontsize=7, loc="lower right")
    outcome.plots.append(plotting.save(fig, ctx.out_dir / "random_close_packing.png"))
    return outcome


def friction_probe(ctx: Context):
    """(label, rested bulk curve (n, phi) and end structure of the scaled 3 mm drop with glass beads' friction on
    grains and wall (one material), the same of that bed with its own friction, that friction, glass beads')."""
    base = curve_variant(ctx.scenario(FRICTION_PROBE_BASE))
    glass = ctx.scenario(GLASS_SCENARIO)
    mu_glass = glass.materials[glass.fill.material].friction
    if base.container.material != base.fill.material:
        raise ValueError(f"{FRICTION_PROBE_BASE}: the probe expects grains and wall of one material")
    probe = variant(base, f"{base.name}_mu{mu_glass:g}", {f"materials.{base.fill.material}.friction": mu_glass})
    runs = [require_ok(ctx.cache.run(s, require=("end_structure",))) for s in (probe, base)]  # quick: base cached
    (n, phi), (_, base_phi) = (rested_curve(r, "bulk_packing_fraction") for r in runs)
    label = f"3 mm drop, scaled, friction {mu_glass:g} (glass beads)"
    return (label, (n, phi), runs[0]["end_structure"], base_phi, runs[1]["end_structure"],
            base.materials[base.fill.material].friction, mu_glass)


CHECK = Check("random_close_packing", "Tapped equal spheres approach RCP (0.63-0.65), never above", (QUICK, FULL), run,
              __doc__ or "")
