"""Recorder throughput: a peer publishes ROUNDS rounds at RATE_HZ on vtap's topics (tests/ros_peers/
known_count_publisher.py: PackingMetrics, a PointCloud2 of up to 400 grains = 12.8 kB, action feedback, diagnostics,
/clock), `vtap node recorder` records them; prints published vs recorded per topic, messages/s and MB/s.

    .venv/bin/python scripts/bench_recorder.py [ROUNDS] [RATE_HZ]      (default 3000 rounds at 500 Hz)
Runs on its own ROS_DOMAIN_ID (default 91) with localhost discovery.
"""
import os
import pathlib
import signal
import subprocess
import sys
import tempfile
import time

REPO = pathlib.Path(__file__).resolve().parent.parent
VTAP = pathlib.Path(sys.prefix) / "bin" / "vtap"


def main() -> int:
    rounds = int(sys.argv[1]) if len(sys.argv) > 1 else 3000
    rate = float(sys.argv[2]) if len(sys.argv) > 2 else 500.0
    os.environ.setdefault("ROS_DOMAIN_ID", "91")
    os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
    out = pathlib.Path(tempfile.mkdtemp(prefix="vtap-bench-"))
    rec = subprocess.Popen([str(VTAP), "node", "recorder", "--ros-args", "-p", f"output_dir:={out}", "-p",
                            "bag_name:=bench"], cwd=REPO, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    peer = subprocess.Popen([sys.executable, str(REPO / "tests/ros_peers/known_count_publisher.py"), str(rounds),
                             str(rate)], stdout=subprocess.PIPE, text=True)
    t0 = time.monotonic()
    line = peer.stdout.readline()
    wall = time.monotonic() - t0
    time.sleep(1.0)
    rec.send_signal(signal.SIGINT)
    rec.wait(timeout=60)
    peer.terminate()
    peer.wait()
    published = {k: int(v) for k, v in (kv.split("=") for kv in line.split()[1:])}
    from vtap_recorder import bag_reader

    info = bag_reader.info(out / "bench")
    recorded = {t.name: t.message_count for t in info.topics}
    total = sum(recorded.values())
    payload = sum(len(m.data) for m in bag_reader.read_messages(out / "bench"))
    print(f"{rounds} rounds at {rate:g} Hz in {wall:.1f} s (publishing incl. discovery wait)")
    for topic, n in published.items():
        print(f"  {topic:34s} published {n:6d} recorded {recorded.get(topic, 0):6d}")
    print(f"  {'/clock (best effort)':34s} published {rounds:6d} recorded {recorded.get('/clock', 0):6d}")
    span = (info.end_ns - info.start_ns) / 1e9
    print(f"recorded {total} messages, {payload / 1e6:.1f} MB of CDR in {span:.2f} s of receive time: "
          f"{total / span:.0f} msg/s, {payload / 1e6 / span:.2f} MB/s; bag {info.size_bytes / 1e6:.2f} MB on disk "
          f"({info.chunk_count} zstd chunks) in {out / 'bench'}")
    return 0 if all(recorded.get(t, 0) == n for t, n in published.items()) else 1


if __name__ == "__main__":
    sys.exit(main())
