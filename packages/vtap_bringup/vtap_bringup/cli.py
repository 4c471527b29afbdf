"""`vtap`: the project's command line. Each subcommand lives in its own module under vtap_bringup.commands."""
import argparse
import sys
from typing import Callable, List, Optional

from vtap_bringup.commands import (bag, bridge, doctor, hourglass, node, play, report, rerun, run, sila, sweep, up,
                                   validate)
from vtap_bringup.ros_environment import ensure_ament_prefix_path

# (name, help, add_arguments, run) per subcommand; later subcommands register here.
SUBCOMMANDS = [doctor.COMMAND, run.COMMAND, up.COMMAND, node.COMMAND, bag.COMMAND, play.COMMAND, rerun.COMMAND,
               report.COMMAND, bridge.COMMAND, sila.COMMAND, validate.COMMAND, hourglass.COMMAND,
               sweep.COMMAND]


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="vtap",
        description="vtap — a virtual tapped-density tester: DEM engine + ROS 2 nodes.",
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for command in SUBCOMMANDS:
        sp = sub.add_parser(command.name, help=command.help, description=command.help)
        command.add_arguments(sp)
        sp.set_defaults(run=command.run)
    return parser


def main(argv: Optional[List[str]] = None) -> int:
    ensure_ament_prefix_path()
    parser = build_parser()
    args = parser.parse_args(argv)
    if not hasattr(args, "run"):
        parser.print_help()
        return 2
    run: Callable[[argparse.Namespace], int] = args.run
    return run(args)


if __name__ == "__main__":
    sys.exit(main())
