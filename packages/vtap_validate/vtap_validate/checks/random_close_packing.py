"""Tapped beds of equal spheres approach random close packing (0.63-0.65) and never exceed it.

Measured: the exact bulk packing fraction (away from the wall, floor and surface by 2 diameters: the bed's interior,
the packing RCP refers to) of the tapped monodisperse runs: both USP methods' rested tap curves
(vtap_validate.checks.tap_runs.curve_variant: read after a rest, the bed still) and the paper's 4 mm cases 3 and 4
(read after every tap, at the end of its cycle). Compared: no reading above 0.65 (a random packing of equal spheres
cannot be denser without crystallising); the bed compacts (last reading above the poured one); and, for programs of
at least 10 taps, the asymptote of the stretched exponential fitted to that curve lies in 0.63-0.65. Short (quick)
programs pin the asymptote down poorly: the fit may miss the band, which is then reported, not hidden.
"""
from __future__ import annotations

import math

from vtap_report.compaction_laws import fit_law
from vtap_validate import correlations as corr
from vtap_validate.checks import plotting
from vtap_validate.checks.tap_runs import curve, curve_runs, rested_curve, run_named
from vtap_validate.comparison import at_least, at_most, compare, in_range
from vtap_validate.registry import FULL, QUICK, Check, Context, Outcome

MIN_TAPS_FOR_ASYMPTOTE = 10  # a 4-parameter law on fewer readings fits anything: no asymptote is claimed from it
MONO_TABLE_CASES = (("table3_1_case3", "Table 3-1 case 3 (4 mm)"), ("table3_1_case4", "Table 3-1 case 4 (4 mm)"))


def run(ctx: Context) -> Outcome:
    outcome = Outcome()
    runs = [(label, rested_curve(rec, "bulk_packing_fraction")) for label, rec in curve_runs(ctx).values()]
    runs += [(label, curve(run_named(ctx, base), "bulk_packing_fraction")) for base, label in MONO_TABLE_CASES]
    fig, ax = plotting.figure()
    ax.axhspan(corr.RCP_LOW, corr.RCP_HIGH, color="0.85", label="random close packing 0.63-0.65")
    rows = []
    for label, (n, phi) in runs:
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
                     f"{asymptote:.4f} ± {err:.2g}" if fit.ok else "no fit"))
        ax.plot(n, phi, "o-", ms=3, lw=1, label=label)
    outcome.tables.append(("Bulk packing fraction of tapped equal spheres",
                           ("run", "taps", "poured", "last", "largest", "asymptote (stretched exp.)"), rows))
    outcome.notes.append(corr.RCP_SOURCE)
    ax.set_xlabel("taps n")
    ax.set_ylabel("bulk packing fraction (interior)")
    ax.set_title(f"Tapped equal spheres vs random close packing ({ctx.mode})")
    ax.legend(fontsize=7, loc="lower right")
    outcome.plots.append(plotting.save(fig, ctx.out_dir / "random_close_packing.png"))
    return outcome


CHECK = Check("random_close_packing", "Tapped equal spheres approach RCP (0.63-0.65), never above", (QUICK, FULL), run,
              __doc__ or "")
