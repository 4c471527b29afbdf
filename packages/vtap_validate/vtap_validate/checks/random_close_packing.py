"""Tapped beds of equal spheres approach random close packing (0.63-0.65) and never exceed it.

Measured: the exact bulk packing fraction (away from the wall, floor and surface by 2 diameters: the bed's interior,
the packing RCP refers to), read with the bed at rest.

The approach to RCP is checked on a bed that has a bulk: scenarios/rcp_tapped_wide_scaled.yaml, equal spheres at
D/d = 16 tapped 150 times with the scaled 3 mm drop, whose interior holds about 600 grains. Its largest reading must
stay at or below 0.65 (a random packing of equal spheres cannot be denser without crystallising), the bed must
compact, and the asymptote of the stretched exponential fitted to its curve must lie in 0.63-0.65.

The pharmacopoeia's beds are narrower (D/d = 8): their interior holds about 75 grains, so one bed's reading is a
sample that scatters by about +/- 0.01 from bed to bed and tap to tap (single readings pass 0.65 at times), and it
lies within the few diameters next to the wall that the wall orders into shells (Mueller 1992). For them (the mean
curve of tap_runs.curve_ensembles: 8 beds per method, 40 taps) and for the paper's 4 mm cases 3 and 4 (4 taps;
quick mode adds their full-size runs, 12 taps, when the run cache holds them) only the bound and the compaction are
checked; the table gives the largest reading of any single bed beside the mean's. The same 150-tap program on the
USP cylinder is shown beside the wide bed (not checked), and the radial packing profiles of both after the last tap
are plotted (vtap_validate.radial). The 40-tap curves' fitted asymptotes are listed, not checked: that program
stops short of its plateau. So are the same beds' 400-tap programs (tap_runs.long_ensembles, 6 beds per method,
compaction_law's runs): shown, not checked, for the same reasons.

One extra curve, shown but not checked: the scaled 3 mm drop with glass beads' friction (the wall-effect scenario's
0.092, grains and wall) instead of 0.5, on the USP cylinder. Whether a bed above 0.65 crystallised is read from the
bond order of its interior after the last tap (vtap_validate.structure: q6 and ten Wolde's crystal-like grains).
"""
from __future__ import annotations

import math

from vtap_report.compaction_laws import fit_law
from vtap_validate import correlations as corr
from vtap_validate import radial, structure
from vtap_validate.checks import plotting
from vtap_validate.checks.tap_runs import (curve, curve_ensembles, curve_variant, long_ensembles, rested_curve,
                                           run_named)
from vtap_validate.comparison import at_least, at_most, compare, in_range
from vtap_validate.registry import FULL, QUICK, Check, Context, Outcome
from vtap_validate.run_cache import require_ok, run_error, variant

MONO_TABLE_CASES = (("table3_1_case3", "Table 3-1 case 3 (4 mm)"), ("table3_1_case4", "Table 3-1 case 4 (4 mm)"))
FRICTION_PROBE_BASE = "usp616_method2_scaled"  # the probe's bed and drop (scaled in both modes: minutes)
GLASS_SCENARIO = "wall_effect_mono"            # whose grains are glass beads: the probe takes their friction
# of the interior's grains: above it a dense bed is called crystallised (the friction-0.5 bed: ~1 %)
CRYSTAL_LIKE_FRACTION = 0.2
WIDE_SCENARIO = "rcp_tapped_wide_scaled"  # D/d = 16, 150 taps: a bed with a bulk (scaled in both modes: minutes)
NARROW_BED_OF = "usp616_method2_scaled"   # whose cylinder and fill (D/d = 8) the same program also taps, shown
LAYERED_ZONE_D = 4.0  # the wall's shells reach about this far (Mueller 1992: the oscillation fades within 4-5 d)


def long_program_scenarios(ctx: Context):
    """(the wide bed's scenario, the same program on the USP cylinder and fill)."""
    wide = ctx.scenario(WIDE_SCENARIO)
    usp = ctx.scenario(NARROW_BED_OF)
    ratio = usp.container.diameter_m / usp.psd.mean_diameter_m
    narrow = variant(wide, f"{wide.name}_Dd{ratio:.0f}", {"container.diameter_m": usp.container.diameter_m,
                                                          "fill.count": usp.fill.count})
    return wide, narrow


def long_program_runs(ctx: Context):
    """((label, record) of the wide bed, (label, record) of the same program on the USP cylinder), run side by side."""
    scenarios = long_program_scenarios(ctx)
    records = ctx.cache.run_many(scenarios, require=("end_structure", "end_radial_packing"))
    wide, narrow = scenarios
    taps = wide.tap.max_taps
    ratios = [s.container.diameter_m / s.psd.mean_diameter_m for s in scenarios]
    return ((f"3 mm drop, {taps} taps, D/d = {ratios[0]:.0f}", require_ok(records[0])),
            (f"3 mm drop, {taps} taps, D/d = {ratios[1]:.0f} (the USP cylinder)", require_ok(records[1])))


def _order_text(order: dict) -> str:
    return (f"{order['crystal_like_fraction']:.1%} of {order['grains']} grains crystal-like, mean q6 "
            f"{order['mean_q6']:.3f}")


def _row(label: str, n, phi, each, fit) -> tuple:
    return (label, f"{int(n[-1])}", f"{phi[0]:.4f}", f"{phi[-1]:.4f}", f"{phi.max():.4f}", f"{each.max():.4f}",
            f"{fit.values['rho_inf']:.4f} ± {fit.errors['rho_inf']:.2g}" if fit.ok else "no fit")


def _shells(profile: dict, near: bool) -> str:
    """The range of a radial profile's annuli within LAYERED_ZONE_D of the wall (near) or beyond it."""
    phi = [p for x, p in zip(profile["distance_from_wall_d"], profile["packing_fraction"], strict=True)
           if (x < LAYERED_ZONE_D) == near and x > 1.0]  # the first diameter is the wall's own void
    return f"{min(phi):.3f}-{max(phi):.3f}" if phi else "none"


def run(ctx: Context) -> Outcome:
    outcome = Outcome()
    key = "bulk_packing_fraction"
    bound = at_most(corr.RCP_HIGH, corr.RCP_SOURCE.split(" (")[0])
    compacts = at_least(0.0, "tapping densifies a poured bed")
    fig, ax = plotting.figure()
    ax.axhspan(corr.RCP_LOW, corr.RCP_HIGH, color="0.85", label="random close packing 0.63-0.65")
    rows = []
    (wide_label, wide), (narrow_label, narrow) = long_program_runs(ctx)
    n, phi = rested_curve(wide, key)
    wide_phi = phi
    fit = fit_law("stretched_exp", n, phi)
    outcome.comparisons += [
        compare(f"{wide_label}: largest bulk packing", float(phi.max()), bound),
        compare(f"{wide_label}: compaction, last minus poured bulk packing", float(phi[-1] - phi[0]), compacts),
        compare(f"{wide_label}: asymptote of the bulk packing (stretched exp.)",
                fit.values["rho_inf"] if fit.ok else math.nan, in_range(corr.RCP_LOW, corr.RCP_HIGH, "RCP"),
                note=f"± {fit.errors['rho_inf']:.2g} (1σ)" if fit.ok else fit.message)]
    rows.append(_row(wide_label, n, phi, phi, fit))
    ax.plot(n, phi, "D-", ms=4, lw=1.5, color="k", label=wide_label)
    nn, nphi = rested_curve(narrow, key)
    nfit = fit_law("stretched_exp", nn, nphi)
    rows.append(_row(f"{narrow_label} (not checked)", nn, nphi, nphi, nfit))
    ax.plot(nn, nphi, "D--", ms=3, lw=1, mfc="none", color="k", label=f"{narrow_label} (not checked)")
    for ens in curve_ensembles(ctx).values():
        n, mean, _ = ens.mean_curve(key)
        each = ens.curves(key)[1]
        label = ens.label if len(ens.seeds) == 1 else f"{ens.label}, mean of {len(ens.seeds)} beds"
        outcome.comparisons += [compare(f"{label}: largest bulk packing over {int(n[-1])} taps", float(mean.max()),
                                        bound),
                                compare(f"{label}: compaction, last minus poured bulk packing",
                                        float(mean[-1] - mean[0]), compacts)]
        rows.append(_row(label, n, mean, each, fit_law("stretched_exp", n, mean)))
        line, = ax.plot(n, mean, "o-", ms=3, lw=1, label=label)
        for row in each:
            ax.plot(n, row, "-", lw=0.5, alpha=0.3, color=line.get_color())
    # the long programs of compaction_law on the same cylinder (quick mode; in full mode they are the curves above)
    for ens in (long_ensembles(ctx).values() if ctx.mode == QUICK else ()):
        n, mean, _ = ens.mean_curve(key)
        each = ens.curves(key)[1]
        label = f"{ens.label}, {int(n[-1])} taps, mean of {len(ens.seeds)} beds (not checked)"
        rows.append(_row(label, n, mean, each, fit_law("stretched_exp", n, mean)))
        ax.plot(n, mean, "v:", ms=3, lw=1, label=label)
        crystal = [r["end_structure"]["crystal_like_fraction"] for r in ens.records]
        outcome.notes.append(f"{label}: largest single-bed bulk reading {each.max():.4f}, the beds' largest "
                             f"{', '.join(f'{v:.4f}' for v in each.max(axis=1))}; crystal-like after the last tap "
                             f"{min(crystal):.1%}-{max(crystal):.1%} of the interior")
    for label, record in mono_table_runs(ctx):
        n, phi = curve(record, key)
        outcome.comparisons += [compare(f"{label}: largest bulk packing over {int(n[-1])} taps", float(phi.max()),
                                        bound),
                                compare(f"{label}: compaction, last minus poured bulk packing",
                                        float(phi[-1] - phi[0]), compacts)]
        rows.append(_row(label, n, phi, phi, fit_law("stretched_exp", n, phi)))
        ax.plot(n, phi, "o-", ms=3, lw=1, label=label)
    probe_label, (n, phi), order, base_phi, base_order, mu, mu_glass, probe_radial, base_radial = friction_probe(ctx)
    rows.append(_row(f"{probe_label} (not checked)", n, phi, phi, fit_law("stretched_exp", n, phi)))
    ax.plot(n, phi, "s--", ms=3, lw=1, mfc="none", color="0.3", label=f"{probe_label} (not checked)")
    near, far = (_shells(wide["end_radial_packing"], side) for side in (True, False))
    outcome.notes.append(
        f"the same {int(nn[-1])}-tap program on the USP cylinder: largest bulk reading {nphi.max():.4f}, last "
        f"{nphi[-1]:.4f} (D/d = 16: {wide_phi.max():.4f}, {wide_phi[-1]:.4f}); after the last tap the wide bed's "
        f"annuli between 1 and {LAYERED_ZONE_D:g} d from the wall read {near}, those farther in {far}; the narrow "
        f"bed's (all within {LAYERED_ZONE_D:g} d of the wall) {_shells(narrow['end_radial_packing'], True)}")
    crystals = order["crystal_like_fraction"] >= CRYSTAL_LIKE_FRACTION
    where = ("not above 0.65" if phi.max() <= corr.RCP_HIGH else
             "above 0.65, and crystallised" if crystals else "above 0.65, yet not crystallised")
    outcome.notes.append(f"friction of the 3 mm drop's bed on the USP cylinder: {mu:g} -> {mu_glass:g} (glass beads, "
                         f"grains and wall) moves the last bulk reading after 40 taps from {base_phi[-1]:.4f} to "
                         f"{phi[-1]:.4f}, the largest to {phi.max():.4f}: {where}; its annuli more than 1 d from the "
                         f"wall read {_shells(probe_radial, True)} after the last tap (friction {mu:g}: "
                         f"{_shells(base_radial, True)})")
    outcome.notes.append(
        f"bond order of the interior after the last tap ({structure.__name__}: q6 neighbours within "
        f"{structure.NEIGHBOUR_CUTOFF_D:g} d, crystal-like with >= {structure.MIN_SOLID_BONDS} aligned bonds, ten "
        f"Wolde et al. 1996; FCC: q6 0.575, all crystal-like): D/d = 16, {int(nn[-1])} taps: "
        f"{_order_text(wide['end_structure'])}; D/d = 8, {int(nn[-1])} taps: {_order_text(narrow['end_structure'])}; "
        f"D/d = 8, 40 taps, friction {mu:g}: {_order_text(base_order)}; friction {mu_glass:g}: {_order_text(order)}")
    outcome.tables.append(("Bulk packing fraction of tapped equal spheres",
                           ("run", "taps", "poured", "last", "largest", "largest of one bed",
                            "asymptote (stretched exp.)"), rows))
    outcome.notes.append(corr.RCP_SOURCE)
    plotting.tap_axes(ax, "bulk packing fraction (interior)",
                      f"Tapped equal spheres vs random close packing ({ctx.mode})", legend_size=6)
    outcome.plots.append(plotting.save(fig, ctx.out_dir / "random_close_packing.png"))
    outcome.plots.append(_radial_plot(ctx, ((wide_label, wide), (narrow_label, narrow))))
    return outcome


def mono_table_runs(ctx: Context):
    """[(label, record)] of the paper's 4 mm cases: the mode's own runs, and in quick mode also the full-size runs the
    cache holds (read, never run: 20-35 min each here; a failed one is left out, table_3_1 reports it)."""
    runs = [(label, run_named(ctx, base)) for base, label in MONO_TABLE_CASES]
    if ctx.mode == QUICK:
        for base, label in MONO_TABLE_CASES:
            record = ctx.cache.cached(ctx.scenario(base))
            if record is not None and not run_error(record):
                runs.append((f"{label}, full size (run cache)", record))
    return runs


def _radial_plot(ctx: Context, runs):
    fig, ax = plotting.figure()
    ax.axhspan(corr.RCP_LOW, corr.RCP_HIGH, color="0.85", label="random close packing 0.63-0.65")
    for (label, record), style in zip(runs, ("D-", "o--"), strict=True):
        profile = record["end_radial_packing"]
        ax.plot(profile["distance_from_wall_d"], profile["packing_fraction"], style, ms=3, lw=1, label=label)
    ax.axvline(LAYERED_ZONE_D, color="0.5", lw=0.8, ls=":", label=f"{LAYERED_ZONE_D:g} d from the wall")
    ax.set_xlabel("distance from the wall (mean diameters)")
    ax.set_ylabel(f"packing fraction of {radial.STEP_D:g} d annuli")
    ax.set_title(f"Radial packing after the last tap ({ctx.mode})")
    ax.legend(fontsize=7, loc="lower right")
    return plotting.save(fig, ctx.out_dir / "random_close_packing_radial.png")


def friction_probe(ctx: Context):
    """(label, rested bulk curve (n, phi) and end structure of the scaled 3 mm drop with glass beads' friction on
    grains and wall (one material), the same of that bed with its own friction, that friction, glass beads', the
    radial profiles of both after the last tap)."""
    base = curve_variant(ctx.scenario(FRICTION_PROBE_BASE))
    glass = ctx.scenario(GLASS_SCENARIO)
    mu_glass = glass.materials[glass.fill.material].friction
    if base.container.material != base.fill.material:
        raise ValueError(f"{FRICTION_PROBE_BASE}: the probe expects grains and wall of one material")
    probe = variant(base, f"{base.name}_mu{mu_glass:g}", {f"materials.{base.fill.material}.friction": mu_glass})
    runs = ctx.cache.run_many((probe, base), require=("end_structure", "end_radial_packing"))  # quick: base cached
    runs = [require_ok(r) for r in runs]
    (n, phi), (_, base_phi) = (rested_curve(r, "bulk_packing_fraction") for r in runs)
    label = f"3 mm drop, scaled, friction {mu_glass:g} (glass beads)"
    return (label, (n, phi), runs[0]["end_structure"], base_phi, runs[1]["end_structure"],
            base.materials[base.fill.material].friction, mu_glass, runs[0]["end_radial_packing"],
            runs[1]["end_radial_packing"])


CHECK = Check("random_close_packing", "Tapped equal spheres approach RCP (0.63-0.65), never above", (QUICK, FULL), run,
              __doc__ or "")
