"""The report's text: one Markdown and one HTML page from the same rows (TapReport fields, the fits, segregation,
provenance). Volumes are shown in m^3 and mL, densities in kg/m^3 and g/mL, as a lab reads them.

USP <1174> scale of flowability (the class comes from the Carr index; the Hausner ratio is shown beside it):

    Carr index [%]   Hausner ratio   flow character
    <= 10            1.00 - 1.11     excellent
    11 - 15          1.12 - 1.18     good
    16 - 20          1.19 - 1.25     fair
    21 - 25          1.26 - 1.34     passable
    26 - 31          1.35 - 1.45     poor
    32 - 37          1.46 - 1.59     very poor
    > 38             > 1.60          very, very poor
"""
from __future__ import annotations

import html
import math
from typing import Dict, List, Optional, Sequence, Tuple

import numpy as np

from vtap_report.compaction_laws import FitResult
from vtap_report.run_data import Grains, RunData

USP_1174 = (("<= 10", "1.00 - 1.11", "excellent"), ("11 - 15", "1.12 - 1.18", "good"),
            ("16 - 20", "1.19 - 1.25", "fair"), ("21 - 25", "1.26 - 1.34", "passable"),
            ("26 - 31", "1.35 - 1.45", "poor"), ("32 - 37", "1.46 - 1.59", "very poor"),
            ("> 38", "> 1.60", "very, very poor"))


def _num(v, fmt: str = ".6g") -> str:
    try:
        f = float(v)
    except (TypeError, ValueError):
        return str(v)
    return "n/a" if not math.isfinite(f) else format(f, fmt)


def tap_report_rows(r: Dict) -> List[Tuple[str, str]]:
    g = r.get

    def scaled(key: str, factor: float, fmt: str) -> str:
        v = g(key)
        return _num(float(v) * factor if isinstance(v, (int, float)) else math.nan, fmt)

    rows = [("method", f"{g('method', '')}"),
            ("drop height", f"{_num(g('drop_height_m'))} m"),
            ("set speed", f"{_num(g('set_speed_taps_per_min'))} taps/min"),
            ("total taps", f"{g('total_taps', '')}"),
            ("sample mass", f"{_num(g('sample_mass_kg'))} kg"),
            ("bulk volume V0", f"{_num(g('initial_volume_m3'))} m³ ({scaled('initial_volume_m3', 1e6, '.4f')} mL)"),
            ("tapped volume Vf", f"{_num(g('final_volume_m3'))} m³ ({scaled('final_volume_m3', 1e6, '.4f')} mL)"),
            ("bulk density", f"{_num(g('bulk_density_kgpm3'), '.2f')} kg/m³ "
                             f"({scaled('bulk_density_kgpm3', 1e-3, '.4f')} g/mL)"),
            ("tapped density", f"{_num(g('tapped_density_kgpm3'), '.2f')} kg/m³ "
                               f"({scaled('tapped_density_kgpm3', 1e-3, '.4f')} g/mL)"),
            ("Hausner ratio", _num(g("hausner_ratio"), ".4f")),
            ("Carr compressibility index", f"{_num(g('compressibility_index_percent'), '.2f')} %"),
            ("flowability (USP <1174>)", f"{g('flowability_class', '')}"),
            ("bulk packing fraction", _num(g("bulk_packing_fraction"), ".4f")),
            ("tapped packing fraction", _num(g("tapped_packing_fraction"), ".4f"))]
    taps, vols = g("reading_taps") or [], g("reading_volumes_m3") or []
    if taps:
        rows.append(("volume readings", ", ".join(f"{t} taps: {_num(v * 1e6, '.4f')} mL"
                                                  for t, v in zip(taps, vols, strict=False))))
    return rows


def segregation_rows(before: Optional[Grains], after: Optional[Grains]) -> List[Tuple[str, str, str]]:
    """(species, mean height before [mm], after [mm]) and the relative offset from the mean of all grains."""
    rows = []
    species = sorted({int(s) for g in (before, after) if g is not None for s in np.unique(g.species)})
    if len(species) < 2:
        return rows

    def cell(g: Optional[Grains], s: int) -> str:
        if g is None or not np.any(g.species == s):
            return "n/a"
        zs, za = float(g.z_m[g.species == s].mean()), float(g.z_m.mean())
        return f"{zs * 1e3:.3f} mm ({100 * (zs - za) / za:+.1f} %)"

    for s in species:
        rows.append((str(s), cell(before, s), cell(after, s)))
    return rows


CURVE_HEADER = ("taps n", "apparent density [kg/m³]", "apparent packing fraction [1]", "bulk packing fraction [1]",
                "bed height [mm]")


def curve_rows(data: RunData) -> List[Tuple[str, ...]]:
    bulk = data.bulk_packing_fraction if data.bulk_packing_fraction is not None else [math.nan] * len(data.taps)
    return [(str(int(n)), f"{r:.3f}", f"{p:.5f}", _num(b, ".5f"), f"{h * 1e3:.4f}") for n, r, p, b, h in
            zip(data.taps, data.density_kgpm3, data.apparent_packing_fraction, bulk, data.bed_height_m, strict=True)]


def provenance_rows(data: RunData) -> List[Tuple[str, str]]:
    sc = data.scenario or {}
    p = data.provenance
    rows = [("scenario", f"{sc.get('name', 'n/a')} — {sc.get('description', '')}".rstrip(" —")),
            ("seed", str(sc.get("seed", "n/a"))),
            ("engine version", str(p.get("engine_version", "n/a"))),
            ("date", str(p.get("date_utc", "n/a"))),
            ("source", f"{data.source} ({data.kind})")]
    for key in ("bag", "host", "wall_time_s", "note"):
        if p.get(key) is not None:
            rows.append((key.replace("_", " "), str(p[key])))
    return rows


def _fit_lines(fits: Dict[str, FitResult]) -> List[str]:
    out = []
    for fit in fits.values():
        out += fit.describe("kg/m^3")
    return out


def _md_table(header: Sequence[str], rows) -> List[str]:
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(str(c).replace("|", "\\|") for c in r) + " |" for r in rows]
    return lines


def markdown(data: RunData, fits: Dict[str, FitResult], images: Dict[str, str]) -> str:
    computed = " (computed here from the tap curve: no TapReport was recorded)" if data.tap_report_computed else ""
    lines = [f"# vtap tapped-density report: {data.name}", "", f"## Tester's report{computed}", ""]
    lines += _md_table(("quantity", "value"), tap_report_rows(data.tap_report))
    lines += ["", "USP <1174> scale: " + "; ".join(f"{c} % / {h} -> {n}" for c, h, n in USP_1174), ""]
    lines += ["## Tap curve and compaction laws", ""]
    if "tap_curve" in images:
        lines += [f"![tap curve]({images['tap_curve']})", ""]
    lines += ["```", *(_fit_lines(fits) or ["no fit"]), "```", ""]
    lines += _md_table(CURVE_HEADER, curve_rows(data))
    lines += ["", "## Layer density profile", ""]
    lines += [f"![layer profiles]({images['layer_profiles']})" if "layer_profiles" in images
              else "No layer profile recorded.", ""]
    seg = segregation_rows(data.grains_before, data.grains_after)
    lines += ["## Segregation by species", ""]
    if seg:
        lines += ["Mean grain-centre height per species (offset from the mean of all grains):", ""]
        lines += _md_table(("species", "before tapping", "after tapping"), seg)
        if "segregation" in images:
            lines += ["", f"![segregation]({images['segregation']})"]
    else:
        lines += ["One species (or no particle frames): no segregation to show."]
    lines += ["", "## Provenance", ""]
    lines += _md_table(("", ""), provenance_rows(data))
    return "\n".join(lines) + "\n"


def _html_table(header: Optional[Sequence[str]], rows) -> str:
    head = "" if header is None else "<tr>" + "".join(f"<th>{html.escape(h)}</th>" for h in header) + "</tr>"
    body = "".join("<tr>" + "".join(f"<td>{html.escape(str(c))}</td>" for c in r) + "</tr>" for r in rows)
    return f"<table>{head}{body}</table>"


def html_page(data: RunData, fits: Dict[str, FitResult], images: Dict[str, str]) -> str:
    e = html.escape
    computed = " (computed from the tap curve: no TapReport was recorded)" if data.tap_report_computed else ""
    parts = [f"<!DOCTYPE html><html><head><meta charset='utf-8'><title>vtap report: {e(data.name)}</title>",
             "<style>body{font-family:sans-serif;max-width:960px;margin:2em auto}table{border-collapse:collapse}"
             "td,th{border:1px solid #bbb;padding:3px 8px;text-align:left}img{max-width:100%}</style></head><body>",
             f"<h1>vtap tapped-density report: {e(data.name)}</h1>",
             f"<h2>Tester's report{e(computed)}</h2>",
             _html_table(("quantity", "value"), tap_report_rows(data.tap_report)),
             "<p>USP &lt;1174&gt; scale:</p>",
             _html_table(("Carr index [%]", "Hausner ratio", "flow character"), USP_1174),
             "<h2>Tap curve and compaction laws</h2>"]
    if "tap_curve" in images:
        parts.append(f"<img src='{e(images['tap_curve'])}' alt='tap curve'>")
    parts.append("<pre>" + e("\n".join(_fit_lines(fits))) + "</pre>")
    parts.append(_html_table(CURVE_HEADER, curve_rows(data)))
    parts.append("<h2>Layer density profile</h2>")
    parts.append(f"<img src='{e(images['layer_profiles'])}' alt='layer profiles'>" if "layer_profiles" in images
                 else "<p>No layer profile recorded.</p>")
    parts.append("<h2>Segregation by species</h2>")
    seg = segregation_rows(data.grains_before, data.grains_after)
    if seg:
        parts.append(_html_table(("species", "mean height before tapping", "after tapping"), seg))
        if "segregation" in images:
            parts.append(f"<img src='{e(images['segregation'])}' alt='segregation'>")
    else:
        parts.append("<p>One species (or no particle frames): no segregation to show.</p>")
    parts += ["<h2>Provenance</h2>", _html_table(None, provenance_rows(data)), "</body></html>"]
    return "\n".join(parts) + "\n"
