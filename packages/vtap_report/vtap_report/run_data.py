"""Everything a report shows about one experiment, from a run directory or from a bag.

    data = load_run(path)      # a run dir (report.json from `vtap run`), a bag directory or an .mcap file

A run directory is read from its report.json (format "vtap-report", version 1; the optional "profiles", "grains"
and "provenance" blocks are written by `vtap run` through vtap_report.run_capture); a bag inside the run directory
(any sub-directory with metadata.yaml or .mcap files) fills in what report.json lacks.

From a bag, the tap curve is the READING of each tap: the simulation publishes a PackingMetrics with tap_index = k
when it measures the bed at the end of tap k (vtap_sim README, rule 4), and the periodic messages after it carry
the same k, so the reading is the first message of each k >= 1. For k = 0 (the untapped bed) it is the last tap-0
message stamped before the container first moves. The grains "before" are the last particle frame stamped before
the container first moves, "after" the last frame of the bag; heights are taken above the container base. These
are the rules of vtap_report.run_capture.CaptureState, which `vtap run` applies live.
"""
from __future__ import annotations

import datetime as dt
import json
import math
import pathlib
from dataclasses import dataclass, field
from typing import Any, Dict, List, Optional

import numpy as np
import yaml

REPORT_FORMAT = "vtap-report"
REPORT_VERSIONS = (1,)

TAP_REPORT_FIELDS = ("method", "drop_height_m", "set_speed_taps_per_min", "total_taps", "sample_mass_kg",
                     "initial_volume_m3", "final_volume_m3", "bulk_density_kgpm3", "tapped_density_kgpm3",
                     "hausner_ratio", "compressibility_index_percent", "flowability_class", "reading_taps",
                     "reading_volumes_m3", "bulk_packing_fraction", "tapped_packing_fraction")


class RunDataError(ValueError):
    """The input cannot be reported on; the message names the file and the field."""


@dataclass
class Profile:
    tap_index: int
    edges_m: np.ndarray           # layer edges above the container base [m], one more than phi
    packing_fraction: np.ndarray  # per layer [1]

    def to_dict(self) -> dict:
        return {"tap_index": self.tap_index, "layer_edges_m": self.edges_m.tolist(),
                "layer_packing_fraction": self.packing_fraction.tolist()}


@dataclass
class Grains:
    z_m: np.ndarray          # centre height above the container base [m]
    radius_m: np.ndarray
    species: np.ndarray

    def to_dict(self) -> dict:
        return {"z_m": self.z_m.tolist(), "radius_m": self.radius_m.tolist(), "species": self.species.tolist()}


@dataclass
class RunData:
    source: str
    kind: str                                   # "run dir" or "bag"
    scenario: Optional[Dict[str, Any]]
    taps: np.ndarray                            # tap counts of the curve [1]
    density_kgpm3: np.ndarray                   # apparent density after each tap [kg/m^3]
    apparent_packing_fraction: np.ndarray       # mass / (solid density x read volume) after each tap [1]
    bed_height_m: np.ndarray
    bulk_packing_fraction: Optional[np.ndarray] = None   # exact solid fraction of the bulk region [1], if known
    profiles: List[Profile] = field(default_factory=list)
    grains_before: Optional[Grains] = None
    grains_after: Optional[Grains] = None
    tap_report: Dict[str, Any] = field(default_factory=dict)
    tap_report_computed: bool = False           # True: computed here from the curve (no TapReport recorded)
    provenance: Dict[str, Any] = field(default_factory=dict)

    @property
    def name(self) -> str:
        return str((self.scenario or {}).get("name") or pathlib.Path(self.source).name)


# ---- helpers ---------------------------------------------------------------------------------------------------
def _get(d: Dict[str, Any], key: str, where: str):
    if not isinstance(d, dict) or key not in d:
        raise RunDataError(f"{where}: missing field '{key}'")
    return d[key]


def _array(values, where: str, dtype=np.float64) -> np.ndarray:
    try:
        return np.asarray(values, dtype=dtype)
    except (TypeError, ValueError) as exc:
        raise RunDataError(f"{where}: not a list of numbers ({exc})") from exc


def _profile(d: Dict[str, Any], where: str) -> Profile:
    edges = _array(_get(d, "layer_edges_m", where), f"{where}.layer_edges_m")
    phi = _array(_get(d, "layer_packing_fraction", where), f"{where}.layer_packing_fraction")
    if phi.size and edges.size != phi.size + 1:
        raise RunDataError(f"{where}.layer_edges_m: {edges.size} edges for {phi.size} layers (expected one more)")
    return Profile(int(d.get("tap_index", 0)), edges, phi)


def _grains(d: Dict[str, Any], where: str) -> Grains:
    z = _array(_get(d, "z_m", where), f"{where}.z_m")
    r = _array(_get(d, "radius_m", where), f"{where}.radius_m")
    s = _array(d.get("species", [0] * z.size), f"{where}.species", np.int64)
    if not (z.size == r.size == s.size):
        raise RunDataError(f"{where}: z_m, radius_m and species differ in length ({z.size}, {r.size}, {s.size})")
    return Grains(z, r, s)


def computed_tap_report(scenario: Optional[dict], taps, density, packing, mass_kg: float) -> Dict[str, Any]:
    """The TapReport numbers from the tap curve (V = m / rho), when no TapReport was recorded; `packing` is the bulk
    packing fraction of each reading (first = bulk, last = tapped, as vtap_tapper reports them)."""
    from vtap_tapper.tap_report import report_numbers

    if len(taps) < 2 or not mass_kg > 0:
        return {}
    v = [mass_kg / r if r > 0 else math.nan for r in density]
    nums = report_numbers(mass_kg, v[0], v[-1])
    tap = (scenario or {}).get("tap", {}) or {}
    schedule = [int(t) for t in tap.get("schedule", []) if int(t) in set(int(x) for x in taps)]
    by_tap = dict(zip((int(t) for t in taps), v, strict=True))
    freq = tap.get("frequency_hz")
    return {"method": str(tap.get("profile", "")), "drop_height_m": float(tap.get("amplitude_m", math.nan)),
            "set_speed_taps_per_min": float(freq) * 60 if freq else math.nan, "total_taps": int(taps[-1]),
            "sample_mass_kg": mass_kg, **nums.__dict__, "reading_taps": schedule,
            "reading_volumes_m3": [by_tap[t] for t in schedule], "bulk_packing_fraction": float(packing[0]),
            "tapped_packing_fraction": float(packing[-1])}


def _find_bag(run_dir: pathlib.Path) -> Optional[pathlib.Path]:
    for p in sorted(run_dir.rglob("metadata.yaml")):
        if any(p.parent.glob("*.mcap")):
            return p.parent
    found = sorted(run_dir.rglob("*.mcap"))
    return found[0] if found else None


# ---- run directory ---------------------------------------------------------------------------------------------
def load_run_dir(run_dir: pathlib.Path) -> RunData:
    path = run_dir / "report.json"
    try:
        d = json.loads(path.read_text(encoding="utf-8"))
    except json.JSONDecodeError as exc:
        raise RunDataError(f"{path}: not valid JSON ({exc})") from exc
    if d.get("format") != REPORT_FORMAT:
        raise RunDataError(f"{path}: field 'format' is {d.get('format')!r}; expected {REPORT_FORMAT!r}")
    if d.get("version") not in REPORT_VERSIONS:
        raise RunDataError(f"{path}: field 'version' is {d.get('version')!r}; this reader knows {REPORT_VERSIONS}")
    taps_d = _get(d, "taps", str(path))
    where = f"{path}: taps"
    taps = _array(_get(taps_d, "tap_index", where), f"{where}.tap_index", np.int64)
    rho = _array(_get(taps_d, "apparent_density_kgpm3", where), f"{where}.apparent_density_kgpm3")
    phi = _array(_get(taps_d, "packing_fraction", where), f"{where}.packing_fraction")
    h = _array(taps_d.get("bed_height_m", [math.nan] * taps.size), f"{where}.bed_height_m")
    if not (taps.size == rho.size == phi.size == h.size):
        raise RunDataError(f"{where}: tap_index, apparent_density_kgpm3, packing_fraction and bed_height_m differ in "
                           f"length ({taps.size}, {rho.size}, {phi.size}, {h.size})")
    scenario = None
    if d.get("scenario_yaml"):
        try:
            scenario = yaml.safe_load(d["scenario_yaml"])
        except yaml.YAMLError as exc:
            raise RunDataError(f"{path}: field 'scenario_yaml' is not YAML ({exc})") from exc
    data = RunData(source=str(run_dir), kind="run dir", scenario=scenario, taps=taps, density_kgpm3=rho,
                   apparent_packing_fraction=phi, bed_height_m=h)
    data.profiles = [_profile(p, f"{path}: profiles[{i}]") for i, p in enumerate(d.get("profiles", []))]
    bulk = {int(p["tap_index"]): p["bulk_packing_fraction"] for p in d.get("profiles", [])
            if isinstance(p, dict) and "bulk_packing_fraction" in p and "tap_index" in p}
    if bulk and all(int(k) in bulk for k in taps):
        data.bulk_packing_fraction = np.array([bulk[int(k)] for k in taps], dtype=np.float64)
    grains = d.get("grains", {}) or {}
    if grains.get("before"):
        data.grains_before = _grains(grains["before"], f"{path}: grains.before")
    if grains.get("after"):
        data.grains_after = _grains(grains["after"], f"{path}: grains.after")
    data.tap_report = dict(_get(d, "report", str(path)))
    data.provenance = dict(d.get("provenance", {}) or {})
    data.provenance.setdefault("date_utc", dt.datetime.fromtimestamp(path.stat().st_mtime, dt.timezone.utc)
                               .strftime("%Y-%m-%d %H:%M:%S UTC") + " (report.json written)")
    data.provenance["wall_time_s"] = d.get("wall_time_s")
    bag = _find_bag(run_dir)
    if bag is not None and (not data.profiles or data.grains_before is None):
        from_bag = load_bag(bag)
        data.profiles = data.profiles or from_bag.profiles
        data.grains_before = data.grains_before or from_bag.grains_before
        data.grains_after = data.grains_after or from_bag.grains_after
        data.provenance.setdefault("bag", str(bag))
    if not data.profiles and isinstance(d.get("pour"), dict) and d["pour"].get("layer_packing_fraction"):
        data.profiles = [_profile(d["pour"], f"{path}: pour")]
    return data


# ---- bag -------------------------------------------------------------------------------------------------------
def _tap_report_from_bag(metadata: Dict[str, Dict[str, str]], attachments: Dict[str, bytes]) -> Dict[str, Any]:
    texts = [v for name, rec in metadata.items() if "tap_report" in name.lower() or "tapreport" in name.lower()
             for v in rec.values()]
    for name, rec in metadata.items():
        if ("tap_report" in name.lower() or "tapreport" in name.lower()) and "hausner_ratio" in rec:
            texts.insert(0, json.dumps(rec))
    texts += [a.decode("utf-8", "replace") for n, a in attachments.items() if "report" in n.lower()]
    for text in texts:
        try:
            d = yaml.safe_load(text)
        except yaml.YAMLError:
            continue
        if isinstance(d, dict) and isinstance(d.get("report"), dict):
            d = d["report"]
        if isinstance(d, dict) and "hausner_ratio" in d:
            out = {}
            for k in TAP_REPORT_FIELDS:
                if k in d:
                    v = d[k]
                    if isinstance(v, str) and k not in ("method", "flowability_class"):
                        v = yaml.safe_load(v)
                    out[k] = v
            return out
    return {}


def _tap_report_topic(bag, topics: Dict[str, str]) -> Dict[str, Any]:
    """The last vtap_interfaces/msg/TapReport message of the bag, if one was recorded."""
    names = [t for t, ty in topics.items() if ty == "vtap_interfaces/msg/TapReport"]
    last = None
    for m in bag.messages(names):
        last = m.message
    if last is None:
        return {}
    out = {}
    for k in TAP_REPORT_FIELDS:
        v = getattr(last, k)
        out[k] = list(v) if isinstance(v, (list, tuple, np.ndarray)) else v
    return out


def load_bag(bag_path: pathlib.Path) -> RunData:
    from vtap_report.bag_reader import Bag
    from vtap_report.rerun_export import T_CLOUD, T_METRICS, T_PLATE, T_POSE
    from vtap_report.run_capture import CaptureState
    from vtap_report.scenario_info import find_scenario

    bag = Bag(bag_path)
    topics = bag.topics()
    metrics_topics = [t for t, ty in topics.items() if ty == T_METRICS]
    if not metrics_topics:
        raise RunDataError(f"{bag.path}: no {T_METRICS} topic, so no tap curve (topics: "
                           f"{', '.join(sorted(topics)) or 'none'})")
    clouds = [t for t, ty in topics.items() if ty == T_CLOUD]
    poses = [t for t, ty in topics.items() if ty == T_POSE and "container" in t]
    plate = [t for t, ty in topics.items() if ty == T_PLATE]
    capture = CaptureState()   # the same rules as `vtap run` live: readings, grains before/after
    handlers = {T_POSE: capture.on_pose, T_METRICS: capture.on_metrics, T_CLOUD: capture.on_cloud,
                T_PLATE: capture.on_plate_trajectory}
    for m in bag.messages(set(metrics_topics) | set(clouds) | set(poses) | set(plate)):
        handlers[m.type_name](m.message)
    readings = capture.readings()
    if not readings:
        raise RunDataError(f"{bag.path}: {', '.join(metrics_topics)} has no message")
    scenario = find_scenario(bag.metadata(), bag.attachments())
    data = RunData(source=str(bag.path), kind="bag", scenario=scenario,
                   taps=np.array([r["tap_index"] for r in readings], dtype=np.int64),
                   density_kgpm3=np.array([r["apparent_density_kgpm3"] for r in readings], dtype=np.float64),
                   apparent_packing_fraction=np.array([r["apparent_packing_fraction"] for r in readings],
                                                      dtype=np.float64),
                   bed_height_m=np.array([r["bed_height_m"] for r in readings], dtype=np.float64),
                   bulk_packing_fraction=np.array([r["bulk_packing_fraction"] for r in readings], dtype=np.float64))
    data.profiles = [_profile(r, f"{bag.path}: PackingMetrics (tap {r['tap_index']})") for r in readings
                     if r["layer_packing_fraction"]]
    captured = capture.to_dict()["grains"]
    data.grains_before = _grains(captured["before"], f"{bag.path}: particles") if captured["before"] else None
    data.grains_after = _grains(captured["after"], f"{bag.path}: particles") if captured["after"] else None
    mass = readings[-1]["total_mass_kg"]
    metadata, attachments = bag.metadata(), bag.attachments()
    data.tap_report = _tap_report_from_bag(metadata, attachments) or _tap_report_topic(bag, topics)
    if not data.tap_report:
        data.tap_report = computed_tap_report(scenario, data.taps, data.density_kgpm3, data.bulk_packing_fraction,
                                              mass)
        data.tap_report_computed = True
    prov: Dict[str, Any] = {"bag": str(bag.path)}
    for name, rec in metadata.items():
        for key, value in rec.items():
            if key == "engine_version" or (key.endswith("version") and "engine" in name.lower()):
                prov.setdefault("engine_version", value)
            elif key in ("hostname", "host"):
                prov.setdefault("host", value)
            elif key == "run_id":
                prov.setdefault("run_id", value)
            elif key in ("started_at_utc", "date_utc"):
                prov.setdefault("date_utc", f"{value} (recording started)")
    info = (bag.path / "metadata.yaml") if bag.path.is_dir() else None
    if info is not None and info.is_file():
        try:
            start = yaml.safe_load(info.read_text())["rosbag2_bagfile_information"]["starting_time"]
            ns = int(start["nanoseconds_since_epoch"])
            prov["date_utc"] = dt.datetime.fromtimestamp(ns / 1e9, dt.timezone.utc).strftime(
                "%Y-%m-%d %H:%M:%S UTC") + " (bag start)"
        except (KeyError, TypeError, ValueError, yaml.YAMLError):
            pass
    prov.setdefault("date_utc", dt.datetime.fromtimestamp(bag.files[0].stat().st_mtime, dt.timezone.utc)
                    .strftime("%Y-%m-%d %H:%M:%S UTC") + " (bag file written)")
    if bag.truncated:
        prov["note"] = "read up to the last complete record of " + ", ".join(map(str, bag.truncated))
    data.provenance = prov
    return data


def load_run(path) -> RunData:
    p = pathlib.Path(path)
    if p.is_dir() and (p / "report.json").is_file():
        return load_run_dir(p)
    if (p.is_dir() and (any(p.glob("*.mcap")) or (p / "metadata.yaml").is_file())) or p.suffix == ".mcap":
        return load_bag(p)
    if not p.exists():
        raise RunDataError(f"{p}: no such run directory or bag")
    raise RunDataError(f"{p}: neither a run directory (report.json) nor a bag (metadata.yaml / .mcap)")
