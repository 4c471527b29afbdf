"""`vtap node sim|tapper|recorder|bridge [--ros-args ...]`: one node in this process (default: the checkout params)."""
import argparse
import importlib

from vtap_bringup.commands import Command
from vtap_bringup.supervisor import NODES, die_with_supervisor, node_argv


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("name", choices=sorted(NODES), help="which node")
    parser.add_argument("ros_args", nargs=argparse.REMAINDER,
                        help="--ros-args ... (e.g. --params-file f.yaml, -p name:=value); without --params-file "
                             "msgs_config/params/vtap_<name>.yaml of the checkout is used when found")


def run(args: argparse.Namespace) -> int:
    die_with_supervisor()
    module = importlib.import_module(NODES[args.name][0])
    module.main(args=node_argv(args.name, args.ros_args))
    return 0


COMMAND = Command("node", "Run one vtap node (sim, tapper, recorder or bridge) in the foreground.", add_arguments, run)
