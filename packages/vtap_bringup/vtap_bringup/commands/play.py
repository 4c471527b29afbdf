"""`vtap play <bag>`: republish a recorded bag onto the ROS topics, timed as recorded (rate, offset, loop, pause).

In a terminal the space bar pauses and resumes, q stops; the services vtap/player/pause, resume and toggle_pause
(std_srvs/Trigger) do the same from other nodes.
"""
import argparse
import sys
import threading

from vtap_bringup.commands import Command

RATE_RANGE = (0.01, 1000.0)


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("bag", help="bag directory (metadata.yaml + .mcap) or one .mcap file")
    parser.add_argument("--rate", type=float, default=1.0, help="speed factor, in [0.01, 1000] (default 1)")
    parser.add_argument("--start-offset", type=float, default=0.0, metavar="S",
                        help="start S seconds after the bag's first message (default 0)")
    parser.add_argument("--loop", action="store_true", help="play again and again")
    parser.add_argument("--clock", type=float, default=0.0, metavar="HZ",
                        help="publish the bag's time on /clock at HZ instead of the recorded /clock (default: the "
                             "recorded sim-time /clock is republished)")
    parser.add_argument("--topics", nargs="+", default=None, metavar="REGEX", help="only these topics (regex)")
    parser.add_argument("--exclude", nargs="+", default=None, metavar="REGEX", help="leave these topics out")
    parser.add_argument("--paused", action="store_true", help="start paused (space or vtap/player/resume)")
    parser.add_argument("--delay", type=float, default=0.5, metavar="S",
                        help="wait S seconds for discovery before the first message (default 0.5)")
    parser.add_argument("--wait-for-subscribers", type=float, default=0.0, metavar="S",
                        help="wait up to S seconds until every played topic has a subscriber")


def _check(args: argparse.Namespace) -> str:
    lo, hi = RATE_RANGE
    if not lo <= args.rate <= hi:
        return f"--rate: {args.rate:g} is outside the allowed range [{lo:g}, {hi:g}]"
    if args.start_offset < 0:
        return f"--start-offset: {args.start_offset:g} s is negative (allowed: >= 0, at most the bag's duration)"
    if not 0 <= args.clock <= 10000:
        return f"--clock: {args.clock:g} Hz is outside the allowed range [0, 10000]"
    if not 0 <= args.delay <= 600 or not 0 <= args.wait_for_subscribers <= 600:
        return "--delay/--wait-for-subscribers: allowed range [0, 600] s"
    return ""


def _keyboard(node) -> None:
    import termios
    import tty

    fd = sys.stdin.fileno()
    old = termios.tcgetattr(fd)
    try:
        tty.setcbreak(fd)
        while not node.done.is_set():
            ch = sys.stdin.read(1)
            if ch == " ":
                print("[paused]" if node.toggle_pause() else "[playing]", flush=True)
            elif ch in ("q", "Q", ""):
                node.stop()
                return
    finally:
        termios.tcsetattr(fd, termios.TCSADRAIN, old)


def run(args: argparse.Namespace) -> int:
    problem = _check(args)
    if problem:
        print(f"vtap play: {problem}", file=sys.stderr)
        return 2
    import rclpy
    from rclpy.executors import ExternalShutdownException, MultiThreadedExecutor
    from rclpy.parameter import Parameter

    from vtap_recorder.bag_reader import BagError
    from vtap_recorder.player_node import PlayerNode

    overrides = [Parameter("bag_path", value=str(args.bag)), Parameter("rate", value=float(args.rate)),
                 Parameter("start_offset_s", value=float(args.start_offset)), Parameter("loop", value=args.loop),
                 Parameter("clock_hz", value=float(args.clock)), Parameter("start_paused", value=args.paused),
                 Parameter("delay_s", value=float(args.delay)),
                 Parameter("wait_for_subscribers_s", value=float(args.wait_for_subscribers))]
    if args.topics:
        overrides.append(Parameter("topics", value=list(args.topics)))
    if args.exclude:
        overrides.append(Parameter("exclude_topics", value=list(args.exclude)))
    context = rclpy.Context()
    rclpy.init(context=context)
    node = None
    try:
        node = PlayerNode(context=context, parameter_overrides=overrides)
        executor = MultiThreadedExecutor(num_threads=2, context=context)
        executor.add_node(node)
        print(f"vtap play: {args.bag}: {node.info.message_count} messages, "
              f"{(node.info.end_ns - node.info.start_ns) / 1e9:.3f} s, {len(node._topic_pubs)} topics, rate "
              f"{args.rate:g}" + (" (space: pause/resume, q: quit)" if sys.stdin.isatty() else ""), flush=True)
        if sys.stdin.isatty():
            threading.Thread(target=_keyboard, args=(node,), daemon=True).start()
        node.start()
        while not node.done.is_set():
            executor.spin_once(timeout_sec=0.1)
        print(f"vtap play: published {node.published} messages", flush=True)
        return 0
    except (BagError, ValueError) as exc:
        print(f"vtap play: {exc}", file=sys.stderr)
        return 1
    except (KeyboardInterrupt, ExternalShutdownException):
        return 0
    finally:
        if node is not None:
            node.stop()
            node.destroy_node()
        rclpy.try_shutdown(context=context)


COMMAND = Command("play", "Republish a recorded bag onto the ROS topics (rate, start offset, loop, pause).",
                  add_arguments, run)
