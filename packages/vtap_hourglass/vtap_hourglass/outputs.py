"""Files of one run: records.csv (the counting plane every sample), flow_rate.csv (binned rate per phase),
flow.png (discharged mass and flow rate vs time, steady window, turn, clogs) and summary.yaml."""
from __future__ import annotations

import csv
from pathlib import Path
from typing import Any, Dict

import numpy as np
import yaml

from vtap_hourglass.analysis import phase_flows, summary
from vtap_hourglass.runner import RECORD_FIELDS, TURN, HourglassRun


def _plain(x: Any) -> Any:
    if isinstance(x, dict):
        return {k: _plain(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_plain(v) for v in x]
    if isinstance(x, (np.floating, np.integer)):
        return x.item()
    return x


def write_yaml(path: Path, data: Any) -> None:
    path.write_text(yaml.safe_dump(_plain(data), sort_keys=False, width=110), encoding="utf-8")


# a run directory's files: key -> file name
RUN_FILES = {"records": "records.csv", "flow_rate": "flow_rate.csv", "plot": "flow.png", "summary": "summary.yaml",
             "scenario": "scenario.yaml"}


def write_run(run: HourglassRun, out_dir: Path) -> Dict[str, Path]:
    """Write the run's files into out_dir (created); returns name -> path."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    paths = {key: out_dir / name for key, name in RUN_FILES.items()}
    rec = run.records
    with paths["records"].open("w", newline="") as f:
        w = csv.writer(f)
        w.writerow(RECORD_FIELDS)
        for i in range(rec["t_s"].size):
            w.writerow([repr(rec[k][i].item()) for k in RECORD_FIELDS])
    flows = phase_flows(run)
    with paths["flow_rate"].open("w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["phase", "t_s", "mass_flow_rate_kgps"])
        for fl in flows:
            for t, r in zip(fl.rate_t_s, fl.rate_kgps, strict=True):
                w.writerow([fl.phase.name, repr(float(t)), repr(float(r))])
    write_yaml(paths["summary"], summary(run))
    paths["scenario"].write_text(run.scenario.to_yaml(), encoding="utf-8")
    plot_run(run, paths["plot"])
    return paths


def plot_run(run: HourglassRun, path: Path) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    flows = phase_flows(run)
    end_s = float(run.records["t_s"][-1]) if run.records["t_s"].size else 0.0
    fig, (ax_m, ax_w) = plt.subplots(2, 1, figsize=(8, 6.5), sharex=True)
    colors = {"discharge": "tab:blue", "after_turn": "tab:green"}
    for fl in flows:
        c = colors.get(fl.phase.name, "tab:blue")
        ax_m.plot(fl.t_s, fl.discharged_kg * 1e3, color=c, label=f"{fl.phase.name}: out of the {fl.phase.feeding_bulb} "
                  "bulb")
        ax_w.step(fl.rate_t_s, fl.rate_kgps * 1e3, where="mid", color=c, lw=1.2)
        if fl.steady is not None:
            s = fl.steady
            sel = (fl.t_s >= s.start_s) & (fl.t_s <= s.end_s)
            slope, intercept = np.polyfit(fl.t_s[sel], fl.discharged_kg[sel], 1)  # the fitted line itself
            ax_m.plot([s.start_s, s.end_s], [(intercept + slope * s.start_s) * 1e3,
                                             (intercept + slope * s.end_s) * 1e3], "k--", lw=1)
            ax_w.hlines(s.rate_kgps * 1e3, s.start_s, s.end_s, colors="k", linestyles="--",
                        label=f"steady W = {s.rate_kgps * 1e3:.3g} g/s ({fl.phase.name}), parts within "
                              f"{100 * s.max_relative_deviation:.1f} %")
            for ax in (ax_m, ax_w):
                ax.axvspan(s.start_s, s.end_s, color=c, alpha=0.08)
    turn = run.phase(TURN)
    for ax in (ax_m, ax_w):
        if turn is not None:
            ax.axvspan(turn.start_s, turn.end_s, color="0.6", alpha=0.3, label="turn" if ax is ax_m else None)
        for i, e in enumerate(run.clog_events):
            ax.axvspan(e.start_s, e.resumed_s if e.resumed_s is not None else end_s, color="tab:red", alpha=0.2,
                       label="clog" if (i == 0 and ax is ax_m) else None)
        ax.grid(alpha=0.3)
    g = run.scenario.hourglass.glass
    ax_m.set_title(f"{run.scenario.name}: D0/d = {run.orifice_to_grain_ratio:.3g}, "
                   f"D0 = {g.orifice_diameter_m * 1e3:.3g} mm, {run.bed.grain_count} grains, "
                   f"rho_b = {run.bed.bulk_density_kgpm3:.0f} kg/m3, "
                   f"end: {run.end_reason}", fontsize=9)
    ax_m.set_ylabel("discharged mass (g)")
    ax_w.set_ylabel("mass flow rate (g/s)")
    ax_w.set_xlabel("time since opening (s)")
    ax_m.legend(fontsize=8, loc="upper left")
    if any(fl.steady is not None for fl in flows):
        ax_w.legend(fontsize=8, loc="lower right")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return Path(path)


def load_run(run_dir: Path) -> HourglassRun:
    """A run read back from its files (scenario.yaml, summary.yaml, records.csv): enough to analyse and plot it
    again (`vtap hourglass --reanalyse`); the engine world itself is not kept."""
    from vtap_hourglass.clogs import ClogEvent
    from vtap_hourglass.filling import FilledBed
    from vtap_hourglass.glass import GlassWalls
    from vtap_hourglass.runner import Phase
    from vtap_scenario.hourglass import load_hourglass

    run_dir = Path(run_dir)
    scenario = load_hourglass((run_dir / "scenario.yaml").read_text(encoding="utf-8"))
    s = yaml.safe_load((run_dir / "summary.yaml").read_text(encoding="utf-8"))
    with (run_dir / "records.csv").open() as f:
        rows = list(csv.DictReader(f))
    records = {k: np.asarray([float(r[k]) for r in rows], dtype=np.int64 if k.endswith("_count") else np.float64)
               for k in RECORD_FIELDS}
    glass = scenario.hourglass.glass
    walls = GlassWalls(materials={}, radius_m=0.5 * glass.cylinder_diameter_m,
                       orifice_radius_m=0.5 * glass.orifice_diameter_m, cone_height_m=glass.cone_height_m,
                       cylinder_height_m=float("nan"), flux_plane=-1, plate=-1)
    bed = FilledBed(world=None, walls=walls, grain_count=int(s["grains"]), mass_kg=float(s["fill_mass_kg"]),
                    solid_density_kgpm3=float(scenario.grain_material.density_kgpm3),
                    mean_diameter_m=float(s["mean_grain_diameter_m"]),
                    surface_z_m=float(s["fill_height_m"]) + glass.cone_height_m,
                    bulk_packing_fraction=float(s["bulk_packing_fraction"]), settle_time_s=float("nan"),
                    settled=bool(s["settled"]), message=str(s["fill_message"]))
    phases = [Phase(name=p["name"], start_s=p["start_s"], end_s=p["end_s"], feeding_bulb=p["feeding_bulb"],
                    feed_mass_kg=p["feed_mass_kg"], direction=1 if p["feeding_bulb"] == "upper" else -1,
                    end_reason=p["end_reason"]) for p in s["phases"]]
    if s.get("turn"):
        turn = Phase(name=TURN, start_s=s["turn"]["start_s"], end_s=s["turn"]["end_s"], feeding_bulb="upper",
                     feed_mass_kg=float("nan"), direction=1, end_reason="duration")
        phases = phases[:1] + [turn] + phases[1:]
    events = [ClogEvent(start_s=e["start_s"], detected_s=e["detected_s"], grains_above=int(e["grains_above"]),
                        resumed_s=e["resumed_s"]) for e in s["clog_events"]]
    return HourglassRun(scenario=scenario, bed=bed, dt_s=float(s["dt_s"]), records=records, clog_events=events,
                        phases=phases, wall_time_s=float(s["wall_time_s"]))
