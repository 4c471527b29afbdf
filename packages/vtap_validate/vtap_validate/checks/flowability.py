"""Hausner ratio and Carr index of cohesionless spheres: the 'excellent' class of USP <1174> (Carr index <= 10 %,
Hausner ratio 1.00-1.11; free-flowing glass beads typically read 1.05-1.11).

The figures are the tester's: V0 = the volume read before the first tap, Vf = the last reading of the tap program
(USP <616>, both methods), HR = V0 / Vf, CI = 100 (V0 - Vf) / V0 (vtap_tapper.tap_report).
"""
from __future__ import annotations

from vtap_validate import correlations as corr
from vtap_validate.checks import plotting
from vtap_validate.checks.tap_runs import usp_runs
from vtap_validate.comparison import at_most, compare, in_range
from vtap_validate.registry import FULL, QUICK, Check, Context, Outcome


def run(ctx: Context) -> Outcome:
    outcome = Outcome()
    runs = usp_runs(ctx)
    labels, hr = [], []
    rows = []
    for label, rec in runs.values():
        r = rec["report"]
        outcome.comparisons.append(compare(f"{label}: Hausner ratio", r["hausner_ratio"],
                                           in_range(1.0, corr.EXCELLENT_HAUSNER_MAX, "USP <1174> excellent")))
        outcome.comparisons.append(compare(f"{label}: Carr index", r["compressibility_index_percent"],
                                           at_most(corr.EXCELLENT_CARR_MAX_PERCENT, "USP <1174> excellent"),
                                           unit="%", fmt=".2f"))
        rows.append((label, f"{r['total_taps']}", f"{r['initial_volume_m3'] * 1e6:.4f}",
                     f"{r['final_volume_m3'] * 1e6:.4f}", f"{r['hausner_ratio']:.4f}",
                     f"{r['compressibility_index_percent']:.2f}", r["flowability_class"]))
        labels.append(label)
        hr.append(r["hausner_ratio"])
    outcome.tables.append(("Tester's figures", ("run", "taps", "V0 [mL]", "Vf [mL]", "Hausner ratio",
                                                 "Carr index [%]", "USP <1174> class"), rows))
    outcome.notes.append(corr.USP_1174)
    fig, ax = plotting.figure(5.6, 3.6)
    ax.axhspan(1.0, corr.EXCELLENT_HAUSNER_MAX, color="0.88", label="excellent (1.00-1.11)")
    ax.axhspan(1.05, corr.EXCELLENT_HAUSNER_MAX, color="0.75", label="typical spheres (1.05-1.11)")
    ax.bar(range(len(hr)), hr, color=["tab:blue", "tab:red"][:len(hr)], width=0.5)
    ax.set_xticks(range(len(hr)), labels, fontsize=8)
    ax.set_ylim(0.98, max(1.2, max(hr) + 0.02))
    ax.set_ylabel("Hausner ratio V0 / Vf")
    ax.set_title(f"Flowability of equal spheres ({ctx.mode})")
    ax.legend(fontsize=8)
    outcome.plots.append(plotting.save(fig, ctx.out_dir / "flowability.png"))
    return outcome


CHECK = Check("flowability", "Hausner ratio / Carr index of spheres: 'excellent'", (QUICK, FULL), run, __doc__ or "")
