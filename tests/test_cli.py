"""The command line a newcomer uses first: `vtap --help`, `vtap doctor`, and `make demo`."""
import os
import pathlib
import subprocess
import sys

import pytest

REPO = pathlib.Path(__file__).resolve().parent.parent
VTAP = pathlib.Path(sys.prefix) / "bin" / "vtap"


def test_help_lists_the_subcommands():
    out = subprocess.run([str(VTAP), "--help"], capture_output=True, text=True, timeout=60)
    assert out.returncode == 0, out.stderr
    for command in ("doctor", "run", "up", "node", "bag", "play", "bridge", "sila", "validate", "hourglass", "sweep"):
        assert command in out.stdout


def test_bridge_and_sila_refuse_bad_options_naming_them():
    # refused before anything binds or starts: a non-loopback address without TLS, ports and rates out of range
    for args, words in [(["sila", "--address", "192.0.2.10"], "--address 192.0.2.10 is not a loopback address"),
                        (["sila", "--port", "0"], "--port 0 is out of range"),
                        (["sila", "--cert", "/no/such.pem"], "--cert and --key go together"),
                        (["bridge", "--port", "70000"], "--port 70000 is out of range"),
                        (["bridge", "--max-rate-hz", "0"], "--max-rate-hz 0.0 is out of range")]:
        out = subprocess.run([str(VTAP), *args], capture_output=True, text=True, timeout=60)
        assert out.returncode == 2 and words in out.stderr, (args, out.stderr)


def test_doctor_passes_and_reports_versions():
    out = subprocess.run([str(VTAP), "doctor"], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stdout + out.stderr
    for name in ("python", "ros", "rmw", "vtap_interfaces", "engine", "bridges"):
        line = next(line for line in out.stdout.splitlines() if f" {name} " in line)
        assert line.startswith("ok"), line
    assert "rmw_fastrtps_cpp" in out.stdout
    assert "the nodes' Fast DDS profiles: " in out.stdout  # which file gives the service responses their wait
    assert "CGAL" in out.stdout


def test_doctor_names_a_profiles_file_that_does_not_exist(tmp_path):
    env = dict(os.environ, FASTRTPS_DEFAULT_PROFILES_FILE=str(tmp_path / "lab_profiles.xml"))
    out = subprocess.run([str(VTAP), "doctor"], capture_output=True, text=True, timeout=120, env=env)
    assert out.returncode == 1, out.stdout + out.stderr
    line = next(line for line in out.stdout.splitlines() if " rmw " in line)
    assert line.startswith("FAIL"), line
    assert f"FASTRTPS_DEFAULT_PROFILES_FILE={tmp_path}/lab_profiles.xml: no such file" in line


def _make_demo(*args: str) -> subprocess.CompletedProcess:
    out = subprocess.run(["make", "--no-print-directory", "demo", *args], cwd=REPO, capture_output=True, text=True,
                         timeout=1200)
    assert out.returncode == 0, out.stdout[-3000:] + out.stderr[-3000:]
    assert "Hausner ratio" in out.stdout and "tapped density" in out.stdout
    return out


def test_make_demo_runs_a_tap_test_end_to_end():
    # The README's first command, on the fastest scenario (seconds): setup checked, pour, bulk reading, taps,
    # recording and the tester's report. The default scenario's own run takes minutes: the slow test below.
    out = _make_demo("SCENARIO=scenarios/tiny.yaml")
    assert "tiny" in out.stdout + out.stderr


@pytest.mark.slow
def test_make_demo_runs_the_default_tap_test():
    # The README's first command as a newcomer types it: scenarios/default.yaml, three to five minutes here.
    _make_demo()


def test_bridge_on_a_port_in_use_says_so_and_exits_1():
    import socket

    with socket.socket() as taken:
        taken.bind(("127.0.0.1", 0))
        taken.listen()
        port = taken.getsockname()[1]
        out = subprocess.run([str(VTAP), "bridge", "--port", str(port)], cwd=REPO, capture_output=True, text=True,
                             timeout=60)
    assert out.returncode == 1 and f"port {port}: cannot serve" in out.stderr and "in use" in out.stderr, out.stderr


def test_sila_on_a_port_in_use_says_so_before_starting_anything():
    import socket

    with socket.socket() as taken:
        taken.bind(("127.0.0.1", 0))
        taken.listen()
        port = taken.getsockname()[1]
        out = subprocess.run([str(VTAP), "sila", "--port", str(port)], cwd=REPO, capture_output=True, text=True,
                             timeout=60)
    assert out.returncode == 1 and f"cannot listen on 127.0.0.1:{port}" in out.stderr, out.stderr
    assert "started the node set" not in out.stdout
