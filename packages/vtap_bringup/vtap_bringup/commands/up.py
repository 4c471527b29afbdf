"""`vtap up [scenario]`: start the node set (sim, tapper, recorder) as separate, supervised processes.

The recorder idles until a run starts a bag (`vtap run --no-start`, or a vtap/recorder/start call); `--no-record`
leaves it out. `--bridge` adds the Foxglove WebSocket bridge (`vtap bridge`, with msgs_config/params/vtap_bridge.yaml).

A node that exits (a crash, a kill) is reported with its pid and how it ended; the others are then stopped and
`vtap up` exits with 1. Ctrl-C (SIGINT) or SIGTERM stops them all and exits with 0.
"""
import argparse
import sys
import time

from vtap_bringup.commands import Command
from vtap_bringup.supervisor import NodeExited, NodeSet, stop_on_signals


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("scenario", nargs="?", default=None, help="scenario YAML the simulation loads at start")
    parser.add_argument("--no-record", action="store_true", help="do not start the recorder node")
    parser.add_argument("--bridge", action="store_true",
                        help="also start the Foxglove WebSocket bridge (ws://127.0.0.1:8765, see `vtap bridge`)")


def run(args: argparse.Namespace) -> int:
    names = ["sim", "tapper"] + ([] if args.no_record else ["recorder"]) + (["bridge"] if args.bridge else [])
    nodes = NodeSet(names, scenario=args.scenario).start()
    stop = stop_on_signals()
    pids = ", ".join(f"{n.name} (pid {n.proc.pid})" for n in nodes.nodes)
    print(f"vtap up: started {pids}; Ctrl-C stops them", flush=True)
    try:
        while not stop.is_set():
            nodes.check()
            time.sleep(0.2)
    except NodeExited as exc:
        print(f"vtap up: {exc}; stopping the others", file=sys.stderr, flush=True)
        nodes.stop()
        return 1
    nodes.stop()
    print("vtap up: stopped", flush=True)
    return 0


COMMAND = Command("up", "Start the node set (simulation, tapper, recorder) as supervised processes.", add_arguments,
                  run)
