"""`vtap bridge [--host ADDR] [--port N] [--max-rate-hz F]`: the Foxglove WebSocket bridge in the foreground.

It serves the running experiment's topics (particles, packing metrics, tap reports, diagnostics, /clock, ...) to the
Foxglove app or any client of the Foxglove WebSocket protocol: open ws://127.0.0.1:8765 there and load
msgs_config/foxglove/vtap_layout.json. Loopback only unless --host names another address (nothing authenticates
clients: only on a network you trust). Parameters: msgs_config/params/vtap_bridge.yaml; the options override them.
"""
import argparse
import importlib
import sys

from vtap_bringup.commands import Command
from vtap_bringup.supervisor import NODES, node_argv


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--host", default=None,
                        help="address to listen on (default 127.0.0.1: this machine only); e.g. 0.0.0.0 exposes the "
                             "experiment, unauthenticated, to every network of this machine")
    parser.add_argument("--port", type=int, default=None, help="TCP port (default 8765; 0 = any free port)")
    parser.add_argument("--max-rate-hz", type=float, default=None,
                        help="at most this many particle clouds per second per client (default 5)")
    parser.add_argument("ros_args", nargs=argparse.REMAINDER, help="--ros-args ... passed to the node")


def ros_arguments(args: argparse.Namespace) -> list:
    """The options as -p overrides after the params file (vtap_bringup.supervisor.node_argv puts it first)."""
    overrides = []
    if args.host is not None:
        overrides += ["-p", f"host:={args.host}"]
    if args.port is not None:
        overrides += ["-p", f"port:={args.port}"]
    if args.max_rate_hz is not None:
        overrides += ["-p", f"large_topic_max_rate_hz:={args.max_rate_hz}"]
    extra = list(args.ros_args)
    if "--ros-args" in extra:
        extra.remove("--ros-args")
    return ["--ros-args", *overrides, *extra] if overrides or extra else []


def run(args: argparse.Namespace) -> int:
    if args.port is not None and not 0 <= args.port <= 65535:
        print(f"vtap bridge: --port {args.port} is out of range [0, 65535]", file=sys.stderr)
        return 2
    if args.max_rate_hz is not None and not 0.1 <= args.max_rate_hz <= 100.0:
        print(f"vtap bridge: --max-rate-hz {args.max_rate_hz} is out of range [0.1, 100]", file=sys.stderr)
        return 2
    module = importlib.import_module(NODES["bridge"][0])
    module.main(args=node_argv("bridge", ros_arguments(args)))
    return 0


COMMAND = Command("bridge", "Serve the live experiment to Foxglove dashboards (Foxglove WebSocket protocol).",
                  add_arguments, run)
