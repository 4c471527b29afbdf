"""The tap curve follows a compaction law, and the asymptotic density rises with the tap intensity.

Both laws of vtap_report.compaction_laws (inverse-logarithmic, Knight et al. 1995; stretched exponential, Philippe &
Bideau 2002) are fitted to the apparent packing fraction (what the graduated cylinder shows) of each method's rested tap
curve (vtap_validate.checks.tap_runs.curve_variant: the same bed and drop, read after a rest at 13-16 tap counts spaced
in log n; the readings at the end of each tap's cycle catch the scaled beds still moving and are only plotted); the
better law must reach R^2 >= 0.95 (the issue's threshold). The asymptote (rho_inf of the stretched exponential, the law
whose asymptote is a parameter of the fit) of the 14 mm drop must lie above that of the 3 mm drop on the same bed recipe
(the page says whether the two pours were the same bed), and so must the packing read after the same number of taps (the
longest count both programs reached: the fit's asymptote of a short curve is loosely constrained, the reading is not).
Caveat: over very many taps the reversible steady state of vibrated beds is denser at *lower* intensity (Nowak et al.
1998); within a pharmacopoeia-length program the stronger drop compacts further, which is what is checked.
"""
from __future__ import annotations

import math

import numpy as np

from vtap_report.compaction_laws import fit_all
from vtap_validate import correlations as corr
from vtap_validate.checks import plotting
from vtap_validate.checks.tap_runs import curve, curve_runs, r_squared, rested_curve
from vtap_validate.comparison import at_least, compare
from vtap_validate.registry import FULL, QUICK, Check, Context, Outcome

MIN_R2 = 0.95


def run(ctx: Context) -> Outcome:
    outcome = Outcome()
    runs = curve_runs(ctx)
    fig, ax = plotting.figure()
    asymptotes = {}
    rows = []
    for (base, (label, rec)), colour in zip(runs.items(), ("tab:blue", "tab:red"), strict=True):
        n, phi = rested_curve(rec)
        fits = fit_all(n, phi)
        r2 = {name: (r_squared(phi, f.predict(n)) if f.ok else math.nan) for name, f in fits.items()}
        best = max(r2, key=lambda k: -1.0 if math.isnan(r2[k]) else r2[k])
        se = fits["stretched_exp"]
        asymptotes[base] = se.values.get("rho_inf", math.nan) if se.ok else math.nan
        outcome.comparisons.append(compare(f"{label}: R^2 of the best compaction law ({best})", r2[best],
                                           at_least(MIN_R2, f"{corr.KNIGHT_1995.split(':')[0]} / "
                                                            f"{corr.PHILIPPE_BIDEAU_2002.split(':')[0]}")))
        for name, f in fits.items():
            vals = ", ".join(f"{k} = {v:.4g} ± {f.errors[k]:.2g}" for k, v in f.values.items()) if f.ok else f.message
            rows.append((label, name, f"{r2[name]:.4f}" if not math.isnan(r2[name]) else "n/a", vals))
        n_all, phi_all = curve(rec)
        ax.plot(n_all, phi_all, ".", ms=2, color=colour, alpha=0.35, label=f"{label}: end of each tap (moving)")
        ax.plot(n, phi, "o", ms=4, color=colour, label=f"{label}: at rest")
        dense = np.linspace(0, n.max(), 300)
        for name, style in (("inverse_log", "--"), ("stretched_exp", "-")):
            if fits[name].ok:
                ax.plot(dense, fits[name].predict(dense), style, color=colour, lw=1,
                        label=f"{name} (R² {r2[name]:.3f})")
    outcome.tables.append(("Compaction-law fits to the apparent packing fraction (rested readings)",
                           ("run", "law", "R^2", "parameters ± 1σ"), rows))
    (n3, phi3), (n14, phi14) = (rested_curve(runs[b][1]) for b in ("usp616_method2", "usp616_method1"))
    common = int(max(set(n3.tolist()) & set(n14.tolist())))  # the largest count both curves read
    at3, at14 = float(phi3[n3 == common][0]), float(phi14[n14 == common][0])
    outcome.comparisons.append(compare(f"apparent packing after {common} taps, 14 mm minus 3 mm drop", at14 - at3,
                                       at_least(0.0, "USP <616>: the stronger drop compacts further"),
                                       note=f"{at14:.4f} (14 mm) vs {at3:.4f} (3 mm)"))
    same_bed = runs["usp616_method2"][1]["pour"] == runs["usp616_method1"][1]["pour"]
    outcome.notes.append(f"poured beds: {'identical (a paired comparison)' if same_bed else 'different'}; apparent "
                         f"packing {phi3[0]:.4f} (3 mm program) and {phi14[0]:.4f} (14 mm program)")
    low, high = asymptotes["usp616_method2"], asymptotes["usp616_method1"]
    outcome.comparisons.append(compare("asymptotic packing, 14 mm minus 3 mm drop (stretched exp. rho_inf)",
                                       high - low, at_least(0.0, "USP <616>: the stronger drop compacts further"),
                                       note=f"rho_inf = {high:.4f} (14 mm) vs {low:.4f} (3 mm)"))
    ax.set_xscale("symlog", linthresh=1.0)
    ax.set_xlabel("taps n")
    ax.set_ylabel("apparent packing fraction")
    ax.set_title(f"Tap curves and compaction laws ({ctx.mode})")
    ax.legend(fontsize=7, loc="lower right")
    outcome.plots.append(plotting.save(fig, ctx.out_dir / "compaction_law.png"))
    return outcome


CHECK = Check("compaction_law", "Tap curve follows a compaction law; asymptote rises with intensity", (QUICK, FULL),
              run, __doc__ or "")
