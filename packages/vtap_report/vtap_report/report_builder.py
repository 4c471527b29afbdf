"""`vtap report`: a run directory or a bag -> PNG figures + report.md + report.html + fits.json.

    files = write_report("runs/tiny-20261214-220000")          # into <run dir>/report/
    files = write_report("bags/run-42", out_dir="/tmp/r")       # a bag: default <bag>-report/ beside it

The compaction laws are fitted to the apparent density rho(n) [kg/m^3] (the instrument's reading).
"""
from __future__ import annotations

import json
import pathlib
from dataclasses import dataclass, field
from typing import Dict, List, Optional

from vtap_report import plots, summary
from vtap_report.compaction_laws import FitResult, fit_all
from vtap_report.run_data import RunData, load_run


@dataclass
class ReportFiles:
    out_dir: pathlib.Path
    files: List[pathlib.Path] = field(default_factory=list)
    fits: Dict[str, FitResult] = field(default_factory=dict)
    data: Optional[RunData] = None


def default_out_dir(source: pathlib.Path) -> pathlib.Path:
    if source.is_dir() and (source / "report.json").is_file():
        return source / "report"
    base = source.with_suffix("") if source.suffix == ".mcap" else source
    return base.parent / f"{base.name}-report"


def write_report(source, out_dir=None) -> ReportFiles:
    src = pathlib.Path(source)
    data = load_run(src)
    out = pathlib.Path(out_dir) if out_dir else default_out_dir(src)
    out.mkdir(parents=True, exist_ok=True)
    result = ReportFiles(out_dir=out, data=data)
    result.fits = fit_all(data.taps, data.density_kgpm3)
    images: Dict[str, str] = {}
    for key, make in (("tap_curve", lambda p: plots.tap_curve_png(data, result.fits, p)),
                      ("layer_profiles", lambda p: plots.layer_profiles_png(data, p)),
                      ("segregation", lambda p: plots.segregation_png(data, p))):
        written = make(out / f"{key}.png")
        if written is not None:
            images[key] = written.name
            result.files.append(written)
    for name, text in (("report.md", summary.markdown(data, result.fits, images)),
                       ("report.html", summary.html_page(data, result.fits, images)),
                       ("fits.json", json.dumps({k: f.to_dict() for k, f in result.fits.items()}, indent=2) + "\n")):
        (out / name).write_text(text, encoding="utf-8")
        result.files.append(out / name)
    return result
