"""What a run's records say: per phase the discharged mass, the binned flow rate and the steady-rate fit; the run's
summary (the numbers written to summary.yaml and used by the checks).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Dict, List, Optional

import numpy as np

from vtap_hourglass.flow_rate import SteadyFit, binned_rate, discharged_mass_kg, steady_rate
from vtap_hourglass.runner import HourglassRun, Phase, TURN


@dataclass(frozen=True)
class PhaseFlow:
    phase: Phase
    t_s: np.ndarray
    discharged_kg: np.ndarray
    rate_t_s: np.ndarray
    rate_kgps: np.ndarray
    steady: Optional[SteadyFit]


def phase_flows(run: HourglassRun) -> List[PhaseFlow]:
    """The flowing phases (discharge, after_turn) of a run with their rates and steady fits."""
    rec = run.records
    dis = run.scenario.hourglass.discharge
    out = []
    for ph in run.phases:
        if ph.name == TURN:
            continue
        t, m = discharged_mass_kg(rec["t_s"], rec["net_mass_kg"], ph.start_s, ph.end_s, ph.direction)
        sel = (rec["t_s"] >= ph.start_s - 1e-12) & (rec["t_s"] <= ph.end_s + 1e-12)
        level = rec["feed_level_m"][sel]
        bt, br = binned_rate(t, m, dis.rate_bin_s)
        fit = steady_rate(t, m, level, ph.feed_mass_kg, dis.steady_from_fraction, dis.steady_to_fraction)
        out.append(PhaseFlow(phase=ph, t_s=t, discharged_kg=m, rate_t_s=bt, rate_kgps=br, steady=fit))
    return out


def _fit_dict(fit: Optional[SteadyFit]) -> Optional[Dict[str, Any]]:
    if fit is None:
        return None
    return {"rate_kgps": fit.rate_kgps, "r_squared": fit.r_squared, "start_s": fit.start_s, "end_s": fit.end_s,
            "discharged_fraction": list(fit.discharged_fraction), "complete": fit.complete,
            "part_rates_kgps": list(fit.part_rates_kgps), "max_relative_deviation": fit.max_relative_deviation,
            "level_start_m": fit.level_start_m, "level_end_m": fit.level_end_m, "samples": fit.samples}


def summary(run: HourglassRun) -> Dict[str, Any]:
    """Plain data (YAML-ready) of one run."""
    s = run.scenario
    glass = s.hourglass.glass
    bed = run.bed
    rec = run.records
    end_s = float(rec["t_s"][-1]) if rec["t_s"].size else 0.0
    flows = phase_flows(run)
    return {
        "scenario": s.name, "seed": s.seed,
        "orifice_diameter_m": glass.orifice_diameter_m, "mean_grain_diameter_m": bed.mean_diameter_m,
        "orifice_to_grain_ratio": run.orifice_to_grain_ratio,
        "cylinder_diameter_m": glass.cylinder_diameter_m, "cone_half_angle_deg": glass.cone_half_angle_deg,
        "grains": bed.grain_count, "fill_mass_kg": bed.mass_kg,
        "bulk_packing_fraction": bed.bulk_packing_fraction, "bulk_density_kgpm3": bed.bulk_density_kgpm3,
        "fill_height_m": bed.fill_height_m, "settled": bed.settled, "fill_message": bed.message,
        "dt_s": run.dt_s, "wall_time_s": run.wall_time_s,
        "counted_grains": int(rec["net_count"][-1]) if rec["net_count"].size else 0,
        "counted_mass_kg": float(rec["net_mass_kg"][-1]) if rec["net_mass_kg"].size else 0.0,
        "end_s": end_s, "end_reason": run.end_reason, "clogged": run.clogged,
        "phases": [{"name": f.phase.name, "start_s": f.phase.start_s, "end_s": f.phase.end_s,
                    "feeding_bulb": f.phase.feeding_bulb, "feed_mass_kg": f.phase.feed_mass_kg,
                    "end_reason": f.phase.end_reason,
                    "discharged_kg": float(f.discharged_kg[-1]) if f.discharged_kg.size else 0.0,
                    "steady": _fit_dict(f.steady)} for f in flows],
        "turn": ({"start_s": p.start_s, "end_s": p.end_s} if (p := run.phase(TURN)) is not None else None),
        "clog_events": [{"start_s": e.start_s, "detected_s": e.detected_s, "resumed_s": e.resumed_s,
                         "grains_above": e.grains_above, "duration_s": e.duration_s(end_s)}
                        for e in run.clog_events],
    }
