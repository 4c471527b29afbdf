"""`vtap demo`: the default experiment, end to end with what exists so far."""
import argparse

from vtap_bringup.commands import Command


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--grains", type=int, default=1500, help="number of grains to pour (default 1500)")
    parser.add_argument("--seed", type=int, default=1, help="random seed (default 1)")


def run(args: argparse.Namespace) -> int:
    from vtap_bringup.small_pour import run_small_pour

    return run_small_pour(grains=args.grains, seed=args.seed)


COMMAND = Command("demo", "Run the default experiment (for now: pour and settle a small bed, report its packing).",
                  add_arguments, run)
