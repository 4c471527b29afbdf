"""`vtap run scenarios/<name>.yaml`: a whole tap test through the public ROS interfaces, then the report.

load scenario -> pour (the bulk reading) -> RunTaps with the scenario's program (a progress bar of taps and
density) -> report JSON + readable summary in --out (default runs/<name>-<time>/). Starts the node set itself
(supervised, separate processes) unless it is already running (or --no-start). A pour-only scenario
(tap.schedule: []) ends after the pour: report.json and summary.txt hold the bulk reading, no plots.

Records by default: the recorder of the node set writes the bag <out>/<run id>/ (rosbag2 layout, MCAP; run id =
the name of the output directory) from the loaded scenario to the end of the tap program, with the normalised
scenario, its file, the engine version, the nodes' parameters and the final TapReport in it. --no-record turns it
off.
"""
from __future__ import annotations

import argparse
import json
import pathlib
import sys
import time
from typing import Any, Dict

from vtap_bringup.commands import Command

STATUS_SUCCEEDED = 4


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("scenario", help="scenario YAML (e.g. scenarios/default.yaml)")
    parser.add_argument("--out", default=None, help="report directory (default runs/<name>-<yyyymmdd-hhmmss>)")
    parser.add_argument("--no-start", action="store_true", help="use a running node set, never start one")
    parser.add_argument("--quiet", action="store_true", help="no progress bar")
    parser.add_argument("--no-record", action="store_true", help="do not record the run into a bag")
    parser.add_argument("--bridge", action="store_true",
                        help="when starting the node set, also start the Foxglove WebSocket bridge "
                             "(ws://127.0.0.1:8765, see `vtap bridge`)")


def _goal_from_scenario(scenario) -> Any:
    from vtap_interfaces.action import RunTaps

    t = scenario.tap
    return RunTaps.Goal(profile=t.profile, tap_schedule=list(t.schedule), amplitude_m=float(t.amplitude_m),
                        frequency_hz=float(t.frequency_hz), lift_shape=t.lift_shape or "",
                        lift_fraction=float(t.lift_fraction or 0.0),
                        impact_duration_s=float(t.impact_duration_s or 0.0), extension_taps=int(t.extension_taps),
                        extension_tolerance_percent=float(t.extension_tolerance_percent), max_taps=int(t.max_taps),
                        rest_before_reading_s=float(t.rest_before_reading_s))


def report_dict(scenario, load_response, pour_result, taps_result, wall_s: float) -> Dict[str, Any]:
    r = taps_result.report
    m = pour_result.metrics
    return {
        "format": "vtap-report", "version": 1, "scenario": scenario.name,
        "scenario_yaml": load_response.normalised_yaml,
        "pour": {"success": pour_result.success, "message": pour_result.message,
                 "particle_count": m.particle_count, "total_mass_kg": m.total_mass_kg,
                 "bed_height_m": m.bed_height_m, "bulk_volume_m3": pour_result.bulk_volume_m3,
                 "bulk_density_kgpm3": pour_result.bulk_density_kgpm3,
                 "bulk_packing_fraction": m.bulk_packing_fraction, "sim_time_s": m.header.stamp.sec
                 + m.header.stamp.nanosec * 1e-9},
        "taps": {"success": taps_result.success, "message": taps_result.message,
                 "tap_index": list(taps_result.tap_index),
                 "apparent_density_kgpm3": list(taps_result.apparent_density_kgpm3),
                 "packing_fraction": list(taps_result.packing_fraction),
                 "bed_height_m": list(taps_result.bed_height_m)},
        "report": {"method": r.method, "drop_height_m": r.drop_height_m,
                   "set_speed_taps_per_min": r.set_speed_taps_per_min, "total_taps": r.total_taps,
                   "sample_mass_kg": r.sample_mass_kg, "initial_volume_m3": r.initial_volume_m3,
                   "final_volume_m3": r.final_volume_m3, "bulk_density_kgpm3": r.bulk_density_kgpm3,
                   "tapped_density_kgpm3": r.tapped_density_kgpm3, "hausner_ratio": r.hausner_ratio,
                   "compressibility_index_percent": r.compressibility_index_percent,
                   "flowability_class": r.flowability_class, "reading_taps": list(r.reading_taps),
                   "reading_volumes_m3": list(r.reading_volumes_m3),
                   "bulk_packing_fraction": r.bulk_packing_fraction,
                   "tapped_packing_fraction": r.tapped_packing_fraction},
        "wall_time_s": wall_s,
    }


def summary_text(d: Dict[str, Any]) -> str:
    r, p = d["report"], d["pour"]
    lines = [f"vtap tapped-density test: {d['scenario']}",
             f"  method                 {r['method']} ({r['drop_height_m'] * 1e3:.1f} mm drop, "
             f"{r['set_speed_taps_per_min']:.0f} taps/min)",
             f"  sample                 {p['particle_count']} grains, {r['sample_mass_kg'] * 1e3:.3f} g",
             f"  pour                   {p['message']}",
             f"  bulk volume V0         {r['initial_volume_m3'] * 1e6:.4f} mL",
             f"  tapped volume Vf       {r['final_volume_m3'] * 1e6:.4f} mL after {r['total_taps']} taps",
             f"  bulk density           {r['bulk_density_kgpm3'] / 1000:.4f} g/mL",
             f"  tapped density         {r['tapped_density_kgpm3'] / 1000:.4f} g/mL",
             f"  Hausner ratio          {r['hausner_ratio']:.4f}",
             f"  Carr index             {r['compressibility_index_percent']:.2f} %",
             f"  flow character         {r['flowability_class']} (USP <1174>)",
             f"  packing fraction       {r['bulk_packing_fraction']:.4f} -> {r['tapped_packing_fraction']:.4f} "
             "(bulk region, exact)",
             "  readings               " + ", ".join(f"{t} taps: {v * 1e6:.4f} mL" for t, v in
                                                      zip(r["reading_taps"], r["reading_volumes_m3"], strict=True)),
             f"  program                {d['taps']['message']}",
             f"  wall time              {d['wall_time_s']:.1f} s"]
    return "\n".join(lines) + "\n"


def _write_pour_only(out: pathlib.Path, scenario, loaded, poured, wall_s: float, recording: bool) -> int:
    """A pour-only scenario (tap.schedule: []): the bulk reading is the result; no tap curve, so no plots."""
    m = poured.metrics
    report = {"format": "vtap-report", "version": 1, "scenario": scenario.name,
              "scenario_yaml": loaded.normalised_yaml, "pour_only": True,
              "pour": {"success": poured.success, "message": poured.message, "particle_count": m.particle_count,
                       "total_mass_kg": m.total_mass_kg, "bed_height_m": m.bed_height_m,
                       "bulk_volume_m3": poured.bulk_volume_m3, "bulk_density_kgpm3": poured.bulk_density_kgpm3,
                       "apparent_packing_fraction": m.apparent_packing_fraction,
                       "bulk_packing_fraction": m.bulk_packing_fraction},
              "wall_time_s": wall_s}
    if recording:
        report["bag"] = str((out / out.name).resolve())
    out.mkdir(parents=True, exist_ok=True)
    (out / "report.json").write_text(json.dumps(report, indent=2) + "\n", encoding="utf-8")
    text = (f"vtap pour-only test: {scenario.name}\n"
            f"  sample                 {m.particle_count} grains, {m.total_mass_kg * 1e3:.3f} g\n"
            f"  pour                   {poured.message}\n"
            f"  bulk volume V0         {poured.bulk_volume_m3 * 1e6:.4f} mL\n"
            f"  bulk density           {poured.bulk_density_kgpm3 / 1000:.4f} g/mL\n"
            f"  packing fraction       {m.apparent_packing_fraction:.4f} apparent, {m.bulk_packing_fraction:.4f} "
            "bulk region (exact)\n"
            f"  wall time              {wall_s:.1f} s\n")
    (out / "summary.txt").write_text(text, encoding="utf-8")
    print(text + f"report: {out / 'report.json'} (pour only: no tap curve, no plots)", flush=True)
    return 0


def _write_report(out: pathlib.Path) -> int:
    """`vtap report` on the finished run: plots + report.md/html in <out>/report (vtap_report)."""
    from vtap_report.report_builder import write_report

    try:
        files = write_report(out)
    except (ValueError, OSError) as exc:
        print(f"vtap run: the report failed: {exc}", file=sys.stderr)
        return 1
    print(f"plots and summary: {files.out_dir / 'report.html'} ({len(files.files)} files)", flush=True)
    return 0


def _start_recording(client, args, out: pathlib.Path, loaded, scenario) -> bool:
    """Ask the node set's recorder for the bag <out>/<run id>; False (with a note) when there is none."""
    if not client.recorder_present(timeout_s=10.0):
        print("vtap run: no recorder in the running node set (vtap up --no-record?): not recording",
              file=sys.stderr, flush=True)
        return False
    path = pathlib.Path(args.scenario).resolve()
    started = client.start_recording(bag_name=out.name, output_dir=str(out.resolve()),
                                     scenario_yaml=loaded.normalised_yaml, scenario_path=str(path),
                                     metadata={"run_id": out.name, "scenario": scenario.name,
                                               "command": " ".join(sys.argv), "output_dir": str(out.resolve())})
    if not started.success:
        raise ClientErrorForRecording(f"recorder refused the bag: {started.message}")
    print(f"vtap run: recording into {started.bag_path}", flush=True)
    return True


def _stop_recording(client) -> None:
    try:
        stopped = client.stop_recording()
        print(f"vtap run: recorder: {stopped.message}", flush=True)
    except Exception as exc:  # noqa: BLE001 -- the report is written already; say what happened to the bag
        print(f"vtap run: stopping the recorder failed: {exc}", file=sys.stderr, flush=True)


class ClientErrorForRecording(RuntimeError):
    """The recorder refused to start the run's bag."""


def run(args: argparse.Namespace) -> int:
    import vtap_scenario

    from vtap_bringup.experiment_client import ClientError, ExperimentClient
    from vtap_bringup.progress import TapProgress
    from vtap_bringup.supervisor import NodeExited, NodeSet
    from vtap_report.run_capture import RunCapture

    try:
        scenario = vtap_scenario.load_file(args.scenario)
    except ValueError as exc:
        print(f"vtap run: {exc}", file=sys.stderr)
        return 2
    stamp = time.strftime("%Y%m%d-%H%M%S")
    out = pathlib.Path(args.out) if args.out else pathlib.Path("runs") / f"{scenario.name}-{stamp}"
    started = time.monotonic()
    nodes = None
    client = None
    recording = False
    try:
        client = ExperimentClient()
        capture = RunCapture(client.node)  # the report's extras: layer profiles, grains before/after, provenance
        if not client.nodes_present(timeout_s=2.0):
            if args.no_start:
                print("vtap run: no node set is running (start one with `vtap up`)", file=sys.stderr)
                return 1
            names = ["sim", "tapper"] + ([] if args.no_record else ["recorder"]) + (["bridge"] if args.bridge else [])
            nodes = NodeSet(names, log_dir=out / "logs").start()
            client._check = nodes.check
            print(f"vtap run: started the node set (logs in {out / 'logs'})", flush=True)
        client.wait_for_nodes(timeout_s=60.0)
        loaded = client.load_scenario(path=str(pathlib.Path(args.scenario).resolve()))
        if not loaded.accepted:
            print(f"vtap run: scenario rejected: {loaded.message}", file=sys.stderr)
            return 1
        print(f"vtap run: {loaded.message}", flush=True)
        if not args.no_record:
            recording = _start_recording(client, args, out, loaded, scenario)
        print("vtap run: pouring ...", flush=True)
        status, poured = client.pour()
        print(f"vtap run: pour: {poured.message}; bulk density {poured.bulk_density_kgpm3 / 1000:.4f} g/mL, "
              f"bed {poured.metrics.bed_height_m * 1e3:.2f} mm", flush=True)
        if poured.metrics.particle_count == 0:
            return 1
        if scenario.pour_only:
            return _write_pour_only(out, scenario, loaded, poured, time.monotonic() - started, recording)
        goal = _goal_from_scenario(scenario)
        # a bar on a terminal, periodic status lines in logs (vtap_bringup.progress)
        with TapProgress(int(scenario.tap.schedule[-1]), disable=args.quiet) as progress:
            def on_feedback(fb) -> None:
                progress.update(fb.tap_index, fb.taps_planned, fb.apparent_density_kgpm3, fb.packing_fraction)
            status, tapped = client.run_taps(goal, on_feedback=on_feedback)
        if status != STATUS_SUCCEEDED or not tapped.success:
            print(f"vtap run: tap program failed: {tapped.message}", file=sys.stderr)
            return 1
        report = report_dict(scenario, loaded, poured, tapped, time.monotonic() - started)
        report.update(capture.to_dict())
        if recording:
            report["bag"] = str((out / out.name).resolve())
        out.mkdir(parents=True, exist_ok=True)
        (out / "report.json").write_text(json.dumps(report, indent=2) + "\n", encoding="utf-8")
        text = summary_text(report)
        (out / "summary.txt").write_text(text, encoding="utf-8")
        print(text + f"report: {out / 'report.json'}, {out / 'summary.txt'}", flush=True)
        return _write_report(out)
    except NodeExited as exc:
        print(f"vtap run: {exc}", file=sys.stderr)
        return 1
    except (ClientError, ClientErrorForRecording) as exc:
        print(f"vtap run: {exc}", file=sys.stderr)
        return 1
    finally:
        if client is not None:
            if recording:
                _stop_recording(client)
            client.close()
        if nodes is not None:
            nodes.stop()


COMMAND = Command("run", "Run a whole tap test (load, pour, taps, report) through the ROS interfaces.",
                  add_arguments, run)
