"""How much of the bare engine's step rate the simulation node keeps while publishing (issue 7's last target:
>= 90 %), both measured side by side in one run.

    python -m vtap_bringup.bench_ros_overhead [--scenario scenarios/default.yaml] [--taps 1] [--rounds 2]
                                              [--batch-steps 200,50,1000] [--threads 1] [-o build/bench-ros]

The phase (vtap_bringup.ros_bench.tap_phase): the scenario's fill poured and settled once, without ROS, then
`--taps` taps of its profile from that bed. Alternating rounds (A B A B: the machine is noisy, medians are kept):
  A  bare:  the same World (Experiment.from_checkpoint, as the node builds it) stepped through the taps in a fresh
            process without ROS (python -m vtap_bringup.ros_bench.bare_run);
  B  node:  the real vtap_sim process (checkout params: particles 0.05 s, metrics 0.05 s, clock 1 ms of sim time,
            diagnostics 1 s of wall time, unless the scenario's outputs section sets the first two), driven by
            load_checkpoint and the tapper's PlateTrajectory chunks, with a subscriber process consuming the
            particle cloud and the metrics raw, as the recorder does.
The node's rate is sim time advanced per wall second on /clock as the subscriber receives it, divided by dt (the
primary figure); the node's own steps_per_s on /diagnostics is printed next to it. Own ROS domain, localhost only.
Writes results.json and bench_ros_overhead.png to the output directory; prints progress, then the table.
"""
from __future__ import annotations

import argparse
import json
import os
import pathlib
import statistics
import sys
import time
from typing import Any, Dict, List, Optional

from vtap_bringup.progress import StatusProgress
from vtap_bringup.ros_environment import isolate_ros

DEFAULT_SCENARIO = "scenarios/default.yaml"
DEFAULT_OUTPUT = "build/bench-ros"
PHASE_FILE = "phase.json"


def _batch_list(text: str) -> List[int]:
    try:
        values = [int(v) for v in text.split(",") if v.strip()]
    except ValueError:
        raise argparse.ArgumentTypeError(f"--batch-steps {text!r}: a comma-separated list of integers") from None
    if not values or any(not 1 <= v <= 100000 for v in values):
        raise argparse.ArgumentTypeError(f"--batch-steps {text!r}: integers in [1, 100000] (the node's range)")
    return values


def _positive_int(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        value = 0
    if value < 1:
        raise argparse.ArgumentTypeError(f"{text!r}: an integer >= 1")
    return value


def _node_param(text: str) -> tuple:
    name, sep, value = text.partition(":=")
    if not sep or not name or not value:
        raise argparse.ArgumentTypeError(f"--node-param {text!r}: NAME:=VALUE")
    if name in ("threads", "batch_steps", "scenario_path"):
        raise argparse.ArgumentTypeError(f"--node-param {name}: set by the benchmark (use --threads / --batch-steps "
                                         "/ --scenario)")
    return name, value


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="python -m vtap_bringup.bench_ros_overhead",
                                description=__doc__.split("\n\n")[0], formatter_class=argparse.RawTextHelpFormatter)
    p.add_argument("--scenario", default=DEFAULT_SCENARIO, help=f"tap-test scenario (default {DEFAULT_SCENARIO})")
    p.add_argument("--taps", type=_positive_int, default=1, help="taps stepped per run (default 1)")
    p.add_argument("--rounds", type=_positive_int, default=2, help="A B rounds; medians over them (default 2)")
    p.add_argument("--batch-steps", type=_batch_list, default=[200],
                   help="node batch_steps values, comma-separated; each is a B run per round (default 200, the "
                        "node's default)")
    p.add_argument("--threads", type=int, default=1, help="engine threads on both sides (default 1, the node's)")
    p.add_argument("--particles-period-s", type=float, default=None,
                   help="override the scenario's outputs.particle_publish_period_s")
    p.add_argument("--metrics-period-s", type=float, default=None,
                   help="override the scenario's outputs.metrics_period_s")
    p.add_argument("--node-param", action="append", default=[], type=_node_param, metavar="NAME:=VALUE",
                   help="another vtap_sim parameter for the node runs (repeatable), e.g. clock_publish_period_s:=0.01")
    p.add_argument("--domain-id", type=int, default=None, help="ROS domain (default: a quiet random one)")
    p.add_argument("-o", "--output-dir", default=DEFAULT_OUTPUT, help=f"results (default {DEFAULT_OUTPUT})")
    p.add_argument("--timeout-s", type=float, default=900.0, help="wall time one node run may take (default 900)")
    return p


def _load() -> Dict[str, float]:
    one, five, _ = os.getloadavg()
    return {"load_1min": one, "load_5min": five}


def _scenario(args: argparse.Namespace):
    import vtap_scenario
    from vtap_scenario.variants import with_changes

    scenario = vtap_scenario.load_file(args.scenario)
    if scenario.pour_only:
        raise vtap_scenario.FieldError("tap.schedule", [], "a tap program (the benchmark taps the poured bed)")
    changes: Dict[str, Any] = {}
    if args.particles_period_s is not None:
        changes["outputs.particle_publish_period_s"] = args.particles_period_s
    if args.metrics_period_s is not None:
        changes["outputs.metrics_period_s"] = args.metrics_period_s
    return with_changes(scenario, scenario.name, changes) if changes else scenario


def _paired_ratios(runs: List[Dict[str, Any]], batch: int, key: str, invert: bool = False) -> List[float]:
    """node / bare of `key` within each round (the two runs minutes apart, not the whole series apart)."""
    out = []
    for r in {run["round"] for run in runs}:
        bare = next(x[key] for x in runs if x["round"] == r and x["side"] == "bare")
        node = next(x[key] for x in runs if x["round"] == r and x["side"] == "node" and x["batch_steps"] == batch)
        out.append(bare / node if invert else node / bare)
    return out


def summarise(runs: List[Dict[str, Any]], batches: List[int]) -> Dict[str, Any]:
    """Medians per side (and per batch_steps for the node), the ratios (of the medians, and the median of the
    per-round ratios), the node's own engine time share, the subscriber's message rates."""
    bare = [r["steps_per_s"] for r in runs if r["side"] == "bare"]
    bare_cpu = statistics.median(r["cpu_us_per_step"] for r in runs if r["side"] == "bare")
    out: Dict[str, Any] = {"bare_steps_per_s_median": statistics.median(bare), "bare_cpu_us_per_step_median": bare_cpu,
                           "node": {}}
    for b in batches:
        mine = [r for r in runs if r["side"] == "node" and r["batch_steps"] == b]
        diag = [r["diagnostics_steps_per_s_median"] for r in mine if r["diagnostics_steps_per_s_median"] is not None]
        node = statistics.median(r["steps_per_s"] for r in mine)
        physics_cpu = statistics.median(r["cpu_us_per_step"] for r in mine)
        all_cpu = statistics.median(r["node_all_threads_cpu_us_per_step"] for r in mine)
        shares = [r["engine_time_share_median"] for r in mine if r.get("engine_time_share_median") is not None]
        paired = _paired_ratios(runs, b, "steps_per_s")
        out["node"][str(b)] = {
            "paired_ratios": paired,
            "paired_ratio_median": statistics.median(paired),
            "engine_time_share_median": statistics.median(shares) if shares else None,
            "paired_cpu_ratios_physics_thread": _paired_ratios(runs, b, "cpu_us_per_step", invert=True),
            "physics_thread_cpu_us_per_step_median": physics_cpu,
            "all_threads_cpu_us_per_step_median": all_cpu,
            "listener_cpu_us_per_step_median": statistics.median(r["listener_cpu_us_per_step"] for r in mine),
            "cpu_ratio_physics_thread": bare_cpu / physics_cpu,
            "cpu_ratio_all_threads": bare_cpu / all_cpu,
            "steps_per_s_median": node,
            "ratio": node / out["bare_steps_per_s_median"],
            "diagnostics_steps_per_s_median": statistics.median(diag) if diag else None,
            "particles_messages_per_s_median": statistics.median(r["particles_messages_per_s"] for r in mine),
            "metrics_messages_per_s_median": statistics.median(r["metrics_messages_per_s"] for r in mine),
            "clock_changes_per_s_median": statistics.median(r["clock_changes_per_s"] for r in mine),
        }
    return out


def _print_table(summary: Dict[str, Any], runs: List[Dict[str, Any]], head: str) -> None:
    print(head)
    print(f"{'run':>3} {'side':<5} {'batch':>6} {'steps':>8} {'wall s':>7} {'steps/s':>9} {'diag st/s':>9} "
          f"{'cloud/s':>7} {'metr/s':>6} {'cpu us/st':>9} {'all thr':>7} {'subscr':>6} {'load1':>5}")
    for i, r in enumerate(runs, 1):
        node = r["side"] == "node"
        diag = r.get("diagnostics_steps_per_s_median")
        print(f"{i:>3} {r['side']:<5} {r['batch_steps'] if node else '-':>6} {r['steps']:>8} {r['wall_s']:>7.2f} "
              f"{r['steps_per_s']:>9.1f} {(f'{diag:.1f}' if diag else '-'):>9} "
              f"{(format(r['particles_messages_per_s'], '.2f') if node else '-'):>7} "
              f"{(format(r['metrics_messages_per_s'], '.2f') if node else '-'):>6} {r['cpu_us_per_step']:>9.2f} "
              f"{(format(r['node_all_threads_cpu_us_per_step'], '.2f') if node else '-'):>7} "
              f"{(format(r['listener_cpu_us_per_step'], '.2f') if node else '-'):>6} {r['load_1min']:>5.2f}")
    print("(cpu us/st: CPU microseconds per step of the bare process / of the node's physics thread; all thr: all the "
          "node's threads; subscr: the subscriber process)")
    bare = summary["bare_steps_per_s_median"]
    print(f"bare engine: median {bare:.1f} steps/s")
    for b, n in summary["node"].items():
        diag = n["diagnostics_steps_per_s_median"]
        share = n["engine_time_share_median"]
        print(f"node batch_steps {b}: node / bare within each round {', '.join(f'{x:.1%}' for x in n['paired_ratios'])}"
              f" -> median {n['paired_ratio_median']:.1%}; the node's engine time share (/diagnostics) "
              f"{f'{share:.1%}' if share is not None else '- (runs shorter than 3 s)'}")
        print(f"node batch_steps {b}: median {n['steps_per_s_median']:.1f} steps/s (from /clock; /diagnostics "
              f"{f'{diag:.1f}' if diag else '-'}) = {n['ratio']:.1%} of bare; subscriber received "
              f"{n['particles_messages_per_s_median']:.2f} clouds/s, {n['metrics_messages_per_s_median']:.2f} "
              f"metrics/s, {n['clock_changes_per_s_median']:.1f} clock ticks/s")
        print(f"  CPU per step: bare {summary['bare_cpu_us_per_step_median']:.2f} us, node physics thread "
              f"{n['physics_thread_cpu_us_per_step_median']:.2f} us ({n['cpu_ratio_physics_thread']:.1%}), all node "
              f"threads {n['all_threads_cpu_us_per_step_median']:.2f} us ({n['cpu_ratio_all_threads']:.1%}), "
              f"subscriber {n['listener_cpu_us_per_step_median']:.2f} us")


def _one_run(args: argparse.Namespace, phase, out: pathlib.Path, side: str, batch: Optional[int]) -> Dict[str, Any]:
    """One measured run of a side, each in fresh processes: its row of results (with the load average before it)."""
    from vtap_bringup.ros_bench.bare_run import run_bare_subprocess
    from vtap_bringup.ros_bench.node_run import run_node

    load = _load()
    if side == "bare":
        r = run_bare_subprocess(out / PHASE_FILE, args.threads)
        return {"side": side, "batch_steps": None, "steps": r.steps, "wall_s": r.wall_s,
                "steps_per_s": r.steps_per_s, "cpu_us_per_step": 1e6 * r.cpu_s / r.steps, **load}
    n = run_node(phase, args.threads, batch, out / "logs", timeout_s=args.timeout_s, parameters=dict(args.node_param))
    f = n.figures
    # the node's CPU snapshots span the whole phase (first command to the end), the listener's the window
    return {"side": side, "batch_steps": batch, "steps": f["window_steps"], "wall_s": f["window_wall_s"],
            "steps_per_s": n.steps_per_s, "cpu_us_per_step": 1e6 * f["node_physics_thread_cpu_s"] / phase.steps,
            "node_all_threads_cpu_us_per_step": 1e6 * f["node_cpu_s"] / phase.steps,
            "listener_cpu_us_per_step": 1e6 * f["listener_cpu_s"] / max(1, f["window_steps"]), **f, **load}


def run(args: argparse.Namespace) -> int:
    from vtap_bringup.ros_bench.plot import rates_png
    from vtap_bringup.ros_bench.tap_phase import prepare_tap_phase

    domain = isolate_ros(args.domain_id)
    out = pathlib.Path(args.output_dir)
    out.mkdir(parents=True, exist_ok=True)
    scenario = _scenario(args)
    say = lambda text: print(f"bench-ros: {text}", file=sys.stderr, flush=True)  # noqa: E731
    say(f"ROS domain {domain}; pouring {scenario.name} ({scenario.fill.count or scenario.fill.mass_kg} "
        f"{'grains' if scenario.fill.count else 'kg'}) once, without ROS ...")
    t = time.monotonic()
    phase = prepare_tap_phase(scenario, args.taps, out, threads=args.threads)
    phase.save(out / PHASE_FILE)
    say(f"poured {phase.grains} grains in {time.monotonic() - t:.0f} s; the phase: {phase.taps} taps = "
        f"{phase.end_time_s - phase.start_time_s:.4g} s of sim time = {phase.steps} steps of {phase.dt_s:.4g} s")
    plan = [("bare", None)] + [("node", b) for b in args.batch_steps]
    runs: List[Dict[str, Any]] = []
    total = len(plan) * args.rounds
    with StatusProgress(total, unit="run", desc="bench-ros", prefix="bench-ros", label="run ", period_s=0.0,
                        repeat_s=30.0) as progress:
        for round_index in range(args.rounds):
            for side, batch in plan:
                label = "bare engine" if side == "bare" else f"node, batch_steps {batch}"
                say(f"round {round_index + 1}/{args.rounds}: {label} ...")
                row = _one_run(args, phase, out, side, batch)
                row["round"] = round_index + 1
                runs.append(row)
                progress.update(len(runs), total, f"{label}: {row['steps_per_s']:.1f} steps/s, "
                                f"load {row['load_1min']:.2f}")
    summary = summarise(runs, args.batch_steps)
    o = scenario.outputs
    head = (f"ROS overhead of the simulation node: scenario {scenario.name}, {phase.grains} grains, {phase.taps} taps "
            f"({phase.steps} steps of dt {phase.dt_s:.4g} s), threads {args.threads}, particles every "
            f"{o.particle_publish_period_s:g} s, metrics every {o.metrics_period_s:g} s of sim time, {args.rounds} "
            f"rounds A B" + "".join(f", {k} {v}" for k, v in args.node_param))
    _print_table(summary, runs, head)
    results = {"title": head, "scenario": scenario.name, "scenario_path": str(args.scenario), "grains": phase.grains,
               "taps": phase.taps, "dt_s": phase.dt_s, "phase_steps": phase.steps, "threads": args.threads,
               "particle_publish_period_s": o.particle_publish_period_s, "metrics_period_s": o.metrics_period_s,
               "rounds": args.rounds, "batch_steps": args.batch_steps, "ros_domain_id": domain,
               "node_parameters": dict(args.node_param),
               "runs": runs, "summary": summary}
    (out / "results.json").write_text(json.dumps(results, indent=1), encoding="utf-8")
    png = rates_png(runs, summary, head, out / "bench_ros_overhead.png")
    say(f"wrote {out / 'results.json'} and {png}")
    return 0


def main(argv: Optional[List[str]] = None) -> int:
    args = build_parser().parse_args(argv)
    if args.threads < 0:
        build_parser().error(f"--threads {args.threads}: >= 0 (0 = all cores)")
    return run(args)


if __name__ == "__main__":
    sys.exit(main())
