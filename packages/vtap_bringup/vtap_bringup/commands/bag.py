"""`vtap bag info <bag>` and `vtap bag repair <bag>`: inspect a recorded bag; make a cut-short one readable again."""
import argparse
import sys

from vtap_bringup.commands import Command


def add_arguments(parser: argparse.ArgumentParser) -> None:
    sub = parser.add_subparsers(dest="bag_command", metavar="ACTION", required=True)
    info = sub.add_parser("info", help="summary of a bag: files, duration, topics with types and counts, metadata")
    info.add_argument("bag", help="bag directory (metadata.yaml + .mcap) or one .mcap file")
    info.add_argument("--definitions", action="store_true", help="also print each topic's message definition")
    repair = sub.add_parser("repair", help="rebuild summary/index and metadata.yaml of a bag whose recorder was "
                                           "killed (every complete chunk is kept)")
    repair.add_argument("bag", help="bag directory or .mcap file")
    repair.add_argument("--no-backup", action="store_true", help="do not keep the damaged file as <file>.bak")


def run(args: argparse.Namespace) -> int:
    from vtap_recorder import bag_reader

    try:
        if args.bag_command == "info":
            info = bag_reader.info(args.bag)
            print(bag_reader.format_info(info))
            if args.definitions:
                for t in sorted(info.topics, key=lambda t: t.name):
                    print(f"\n--- {t.name} [{t.type}] {t.type_hash}\n{t.schema_text}")
            return 0
        results = bag_reader.repair(args.bag, backup=not args.no_backup)
        for r in results:
            if r.repaired:
                print(f"{r.file}: repaired: {r.messages} messages from {r.chunks} complete chunks kept, "
                      f"{r.dropped_bytes} bytes of incomplete tail dropped ({r.problem or 'cut'})"
                      + ("" if args.no_backup else f"; the damaged file is {r.file}.bak"))
            else:
                print(f"{r.file}: complete ({r.messages} messages), left as it was")
        if not str(args.bag).endswith(".mcap"):
            print(f"{args.bag}/metadata.yaml rewritten from the files")
        return 0
    except (bag_reader.BagError, OSError) as exc:
        print(f"vtap bag {args.bag_command}: {exc}", file=sys.stderr)
        return 1


COMMAND = Command("bag", "Inspect (info) or repair a recorded bag (rosbag2 layout, MCAP).", add_arguments, run)
