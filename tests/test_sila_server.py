"""The SiLA 2 server (`vtap sila`) as a real process driving a real node set, used by sila2's own client.

`vtap sila` starts the node set itself (none runs on the test's domain) and serves the TappedDensityTester feature
in plain text on a free loopback port. The client (sila2.client.SilaClient, built from the server's own feature
definitions) runs a test to completion (tiny.yaml; smoke.yaml in the slow suite) with intermediate responses, reads
the report property, cancels a run mid-way (the tester is idle again, and healthy: the next run succeeds), and sees
bad parameters refused by name.
"""
from __future__ import annotations

import pathlib
import socket
import subprocess
import sys
import threading
import time

import pytest

REPO = pathlib.Path(__file__).resolve().parent.parent
VTAP = pathlib.Path(sys.prefix) / "bin" / "vtap"
SMOKE = REPO / "scenarios" / "smoke.yaml"
TINY = REPO / "scenarios" / "tiny.yaml"
REL = 1e-12  # the report's ratios are computed from the same doubles: only rounding separates them


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.fixture(scope="module")
def tester(tmp_path_factory):
    """(SilaClient, server process) of `vtap sila --port N` on 127.0.0.1."""
    from sila2.client import SilaClient

    port = _free_port()
    log_path = tmp_path_factory.mktemp("sila") / "sila.log"
    with open(log_path, "w") as log:
        proc = subprocess.Popen([str(VTAP), "sila", "--port", str(port)], cwd=REPO, stdout=log,
                                stderr=subprocess.STDOUT)
    deadline = time.monotonic() + 90.0
    while "SiLA 2 server on" not in log_path.read_text():
        assert proc.poll() is None, log_path.read_text()
        assert time.monotonic() < deadline, f"the SiLA server did not start: {log_path.read_text()}"
        time.sleep(0.2)
    client = SilaClient("127.0.0.1", port, insecure=True)
    yield client, proc
    if proc.poll() is None:
        proc.send_signal(2)
        try:
            # the server stops gRPC (2 s grace) and then its nodes (each gets 10 s after SIGINT before SIGKILL); the
            # rest is margin for a loaded machine (the log says how long each stage took)
            proc.wait(timeout=45)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()
    assert proc.returncode == 0, log_path.read_text()


class Readings:
    """Collects a running command's intermediate responses (in the subscription's thread)."""

    def __init__(self, instance) -> None:
        self.items = []
        self._lock = threading.Lock()
        self.subscription = instance.subscribe_to_intermediate_responses()
        self.subscription.add_callback(self._add)

    def _add(self, response) -> None:
        with self._lock:
            self.items.append(response.Reading)

    def list(self):
        with self._lock:
            return list(self.items)


def _wait_done(instance, timeout_s: float) -> None:
    deadline = time.monotonic() + timeout_s
    while not instance.done:
        assert time.monotonic() < deadline, f"command not done within {timeout_s} s"
        time.sleep(0.1)


def test_the_server_describes_itself_as_a_tapped_density_tester(tester):
    client, _ = tester
    assert client.SiLAService.ServerType.get() == "TappedDensityTester"
    assert "org.vtap/instruments/TappedDensityTester/v1" in client.SiLAService.ImplementedFeatures.get()
    assert client.TappedDensityTester.TesterState.get() == "Idle"


@pytest.mark.parametrize("scenario, method, schedule", [
    (TINY, "scenario", [1, 3]),
    pytest.param(SMOKE, "paper_3mm_4hz", [2, 4], marks=pytest.mark.slow),  # 1.5-4 min here: make test-all
], ids=["tiny", "smoke"])
def test_a_test_runs_to_completion_with_a_reading_per_tap_and_the_report(tester, scenario, method, schedule):
    client, proc = tester
    feature = client.TappedDensityTester
    instance = feature.RunTapTest(Scenario=str(scenario), MethodPreset=method, TapSchedule=schedule)
    readings = Readings(instance)
    _wait_done(instance, 240.0)
    r = instance.get_responses()
    time.sleep(0.5)  # the subscription's last item
    seen = readings.list()
    taps = [x.TapIndex for x in seen]
    print(f"{scenario.stem} via SiLA: {r.TotalTaps} taps, V0 {r.InitialVolume * 1e6:.4f} mL -> "
          f"Vf {r.FinalVolume * 1e6:.4f} mL, Hausner {r.HausnerRatio:.4f}, Carr {r.CompressibilityIndex:.2f} %, "
          f"{len(seen)} readings")
    assert r.Method == (method if method != "scenario" else "custom") and r.TotalTaps >= schedule[-1]
    assert taps == list(range(0, r.TotalTaps + 1)), taps  # tap 0 (the poured bed), then one per tap
    assert all(x.ApparentDensity > 0 and x.BedHeight > 0 and x.TapsPlanned >= x.TapIndex for x in seen), seen
    assert seen[-1].TapsPlanned == r.TotalTaps and seen[-1].SimTime > seen[0].SimTime
    assert seen[-1].ApparentDensity == pytest.approx(r.TappedDensity, rel=1e-9)
    assert r.SampleMass > 0 and r.FinalVolume <= r.InitialVolume
    assert r.BulkDensity == pytest.approx(r.SampleMass / r.InitialVolume, rel=REL)
    assert r.TappedDensity == pytest.approx(r.SampleMass / r.FinalVolume, rel=REL)
    assert r.HausnerRatio == pytest.approx(r.InitialVolume / r.FinalVolume, rel=REL)
    assert r.CompressibilityIndex == pytest.approx(100 * (r.InitialVolume - r.FinalVolume) / r.InitialVolume,
                                                   rel=1e-9)
    assert r.FlowCharacter
    report = feature.LastReport.get()
    assert report.TotalTaps == r.TotalTaps and report.HausnerRatio == r.HausnerRatio
    assert report.TappedDensity == r.TappedDensity and report.Method == r.Method
    assert feature.TesterState.get() == "Idle"
    assert proc.poll() is None


def test_bad_parameters_are_refused_by_name_and_the_server_stays_up(tester):
    from sila2.framework import DefinedExecutionError

    client, proc = tester
    feature = client.TappedDensityTester
    for kwargs, identifier, words in [
        (dict(Scenario=str(TINY), MethodPreset="scenario", TapSchedule=[4, 2]), "InvalidTapSchedule", "TapSchedule"),
        (dict(Scenario="/no/such/scenario.yaml", MethodPreset="scenario", TapSchedule=[]), "InvalidScenario",
         "Scenario"),
        (dict(Scenario="name: x\nseed: -1\n", MethodPreset="scenario", TapSchedule=[]), "InvalidScenario",
         "Scenario"),
    ]:
        instance = feature.RunTapTest(**kwargs)
        _wait_done(instance, 30.0)
        with pytest.raises(DefinedExecutionError) as err:
            instance.get_responses()
        assert err.value.identifier == identifier and words in err.value.message, err.value.message
    with pytest.raises(DefinedExecutionError) as err:
        feature.CancelTapTest()
    assert err.value.identifier == "NoTestRunning"
    assert feature.TesterState.get() == "Idle" and proc.poll() is None


def test_a_cancel_mid_run_leaves_the_tester_idle_and_the_next_run_succeeds(tester):
    from sila2.framework import DefinedExecutionError

    client, proc = tester
    feature = client.TappedDensityTester
    first = feature.RunTapTest(Scenario=str(TINY), MethodPreset="scenario", TapSchedule=[20])
    readings = Readings(first)
    deadline = time.monotonic() + 90.0
    while not any(x.TapIndex >= 1 for x in readings.list()):
        assert not first.done, "the run ended before its first tap"
        assert time.monotonic() < deadline, "no tap within 90 s"
        time.sleep(0.1)
    assert feature.TesterState.get() == "Tapping"
    busy = feature.RunTapTest(Scenario=str(TINY), MethodPreset="scenario", TapSchedule=[])
    _wait_done(busy, 30.0)
    with pytest.raises(DefinedExecutionError) as err:
        busy.get_responses()
    assert err.value.identifier == "TesterBusy"

    feature.CancelTapTest()
    _wait_done(first, 60.0)
    with pytest.raises(DefinedExecutionError) as err:
        first.get_responses()
    assert err.value.identifier == "TestCancelled", err.value.message
    assert max(x.TapIndex for x in readings.list()) < 20, "cancelled before the schedule's end"
    assert feature.TesterState.get() == "Idle"

    second = feature.RunTapTest(Scenario=str(TINY), MethodPreset="scenario", TapSchedule=[])
    _wait_done(second, 120.0)
    result = second.get_responses()
    assert result.TotalTaps >= 4 and result.HausnerRatio >= 1.0
    assert feature.LastReport.get().TotalTaps == result.TotalTaps
    assert feature.TesterState.get() == "Idle" and proc.poll() is None
