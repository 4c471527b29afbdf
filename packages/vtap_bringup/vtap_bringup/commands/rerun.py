"""`vtap rerun <bag>`: a recorded experiment -> a rerun recording (.rrd), optionally shown in the viewer.

Headless by default (writes the .rrd, default <bag>.rrd beside the bag); --spawn also opens the native viewer
(needs a display), --serve-web serves it to a browser until Ctrl-C. See packages/vtap_report/README.md.
"""
from __future__ import annotations

import argparse
import pathlib
import sys

from vtap_bringup.commands import Command


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("bag", help="rosbag2 bag directory (metadata.yaml + .mcap) or a single .mcap file")
    parser.add_argument("-o", "--output", default=None, help="the .rrd to write (default: <bag>.rrd)")
    view = parser.add_mutually_exclusive_group()
    view.add_argument("--spawn", action="store_true", help="also open the rerun viewer (needs a display)")
    view.add_argument("--serve-web", action="store_true", help="also serve the web viewer (http://localhost:9090)")
    parser.add_argument("--color", "--colour", dest="colour", choices=("species", "speed", "mobility"),
                        default="species", help="grain colours (mobility: moved > --mobility-fraction x radius "
                                                "relative to the container since the previous frame)")
    parser.add_argument("--cylinder-diameter-m", type=float, default=None,
                        help="container diameter [m] when the bag has no scenario")
    parser.add_argument("--cylinder-height-m", type=float, default=None,
                        help="container height [m] when the bag has no scenario")
    parser.add_argument("--speed-max-mps", type=float, default=None,
                        help="top of the speed colour scale [m/s] (default: the largest max_speed_mps recorded)")
    parser.add_argument("--mobility-fraction", type=float, default=0.05,
                        help="mobile = displacement since the previous frame > this x radius [1]")


def run(args: argparse.Namespace) -> int:
    from vtap_report.bag_reader import BagError
    from vtap_report.rerun_export import RerunOptions, ViewerUnavailable, convert

    bag = pathlib.Path(args.bag)
    default = bag.with_suffix(".rrd") if bag.suffix == ".mcap" else bag.parent / f"{bag.name}.rrd"
    out = pathlib.Path(args.output) if args.output else default
    if args.mobility_fraction <= 0:
        print("vtap rerun: --mobility-fraction must be > 0", file=sys.stderr)
        return 2
    options = RerunOptions(colour=args.colour, cylinder_diameter_m=args.cylinder_diameter_m,
                           cylinder_height_m=args.cylinder_height_m, speed_max_mps=args.speed_max_mps,
                           mobility_fraction=args.mobility_fraction)
    try:
        stats = convert(bag, out, options, spawn=args.spawn, serve_web=args.serve_web)
    except (BagError, ValueError, ViewerUnavailable) as exc:
        print(f"vtap rerun: {exc}", file=sys.stderr)
        return 1
    counts = ", ".join(f"{n} {t.rsplit('/', 1)[-1]}" for t, n in sorted(stats.messages.items()))
    print(f"vtap rerun: {out} ({counts}; {stats.particle_frames} particle frames, {stats.taps} taps, "
          f"{'container ' + format(stats.container.diameter_m, 'g') + ' m' if stats.container else 'no container'}"
          f"; {stats.wall_s:.2f} s)")
    if stats.container is None:
        print("vtap rerun: the bag has no scenario with container dimensions; pass --cylinder-diameter-m and "
              "--cylinder-height-m to draw the container", file=sys.stderr)
    if args.serve_web:
        import time

        print("vtap rerun: web viewer at http://localhost:9090 (Ctrl-C to stop)", flush=True)
        try:
            while True:
                time.sleep(1.0)
        except KeyboardInterrupt:
            pass
    return 0


COMMAND = Command("rerun", "Turn a recorded bag into a rerun recording (.rrd), optionally in the viewer.",
                  add_arguments, run)
