"""The TappedDensityTester feature, implemented by driving the vtap node set through its public ROS interfaces.

Exactly what an external orchestrator would do (vtap_bringup.experiment_client): LoadScenario, the Pour action
(the bulk reading), the RunTaps action (a reading after every tap, the TapReport at the end). Nothing here touches
the engine or the nodes' insides, so the same server would drive a real tester that offered these interfaces.

One test at a time (TesterBusy otherwise). CancelTapTest cancels the running goal: a pour stops where the grains
are, a tap program after the taps already commanded; RunTapTest then ends with TestCancelled and the state is Idle.
"""
from __future__ import annotations

import threading
from typing import Callable, Optional

from sila2.server import MetadataDict, ObservableCommandInstanceWithIntermediateResponses

from vtap_sila.generated.tappeddensitytester import (CancelTapTest_Responses, InvalidScenario, InvalidTapSchedule,
                                                     NoReportYet, NoTestRunning, RunTapTest_IntermediateResponses,
                                                     RunTapTest_Responses, TappedDensityTesterBase, TestCancelled,
                                                     TesterBusy, TestFailed)
from vtap_sila.tap_test_request import InvalidScenarioError, InvalidScheduleError, parse_request, tap_goal

IDLE, LOADING, POURING, TAPPING, CANCELLING = "Idle", "Loading", "Pouring", "Tapping", "Cancelling"
STATUS_SUCCEEDED, STATUS_CANCELED = 4, 5  # action_msgs/GoalStatus


def _reading(tap_index: int, taps_planned: int, density: float, packing: float, height_m: float,
             sim_time_s: float) -> RunTapTest_IntermediateResponses:
    return RunTapTest_IntermediateResponses(Reading={
        "TapIndex": int(tap_index), "TapsPlanned": int(taps_planned), "ApparentDensity": float(density),
        "PackingFraction": float(packing), "BedHeight": float(height_m), "SimTime": float(sim_time_s)})


class TappedDensityTester(TappedDensityTesterBase):
    """SiLA side of the tester; `client_factory()` gives a connected vtap_bringup ExperimentClient."""

    def __init__(self, parent_server, client_factory: Callable[[], object]) -> None:
        super().__init__(parent_server=parent_server)
        self._client_factory = client_factory
        self._client = None
        self._lock = threading.Lock()
        self._cancel = threading.Event()
        self._running = False
        self._last_report: Optional[dict] = None
        self.update_TesterState(IDLE)

    # ---- lifecycle (sila2 calls these when the server starts and stops) ----------------------------------------
    def start(self) -> None:
        self._client = self._client_factory()
        super().start()

    def stop(self) -> None:
        super().stop()
        if self._client is not None:
            self._client.close()
            self._client = None

    # ---- properties ---------------------------------------------------------------------------------------------
    def get_LastReport(self, *, metadata: MetadataDict):
        if self._last_report is None:
            raise NoReportYet()
        return self._last_report

    # ---- commands -----------------------------------------------------------------------------------------------
    def CancelTapTest(self, *, metadata: MetadataDict) -> CancelTapTest_Responses:
        with self._lock:
            if not self._running:
                raise NoTestRunning()
            self._cancel.set()
        self.update_TesterState(CANCELLING)
        return CancelTapTest_Responses()

    def RunTapTest(self, Scenario: str, MethodPreset: str, TapSchedule, *, metadata: MetadataDict,
                   instance: ObservableCommandInstanceWithIntermediateResponses) -> RunTapTest_Responses:
        try:
            request = parse_request(Scenario, MethodPreset, TapSchedule)
        except InvalidScheduleError as exc:
            raise InvalidTapSchedule(str(exc)) from exc
        except (InvalidScenarioError, ValueError) as exc:
            raise InvalidScenario(str(exc)) from exc
        with self._lock:
            if self._running:
                raise TesterBusy()
            self._running = True
            self._cancel.clear()
        instance.begin_execution()
        try:
            return self._run(request, instance)
        finally:
            with self._lock:
                self._running = False
                self._cancel.clear()
            self.update_TesterState(IDLE)

    def _state(self, state: str) -> None:
        if not self._cancel.is_set():
            self.update_TesterState(state)

    def _run(self, request, instance) -> RunTapTest_Responses:
        from vtap_bringup.experiment_client import ClientError
        from vtap_bringup.supervisor import NodeExited

        client = self._client
        try:
            self._state(LOADING)
            loaded = client.load_scenario(path=request.scenario_path, yaml_text=request.scenario_yaml)
            if not loaded.accepted:
                raise InvalidScenario(f"the tester refused the scenario: {loaded.message}")
            if self._cancel.is_set():
                raise TestCancelled("cancelled before the pour")
            self._state(POURING)
            status, poured = client.pour(cancel=self._cancel)
            if status == STATUS_CANCELED or self._cancel.is_set():
                raise TestCancelled(f"cancelled while pouring: {poured.message}")
            if status != STATUS_SUCCEEDED or not poured.success or poured.metrics.particle_count == 0:
                raise TestFailed(f"pour failed: {poured.message}")
            goal = tap_goal(request)
            self._state(TAPPING)  # RunTaps' feedback starts with tap 0: the bed read before the first tap

            def on_feedback(fb) -> None:
                instance.send_intermediate_response(_reading(fb.tap_index, fb.taps_planned, fb.apparent_density_kgpm3,
                                                             fb.packing_fraction, fb.bed_height_m, fb.sim_time_s))
                if fb.taps_planned:
                    instance.progress = min(1.0, fb.tap_index / fb.taps_planned)

            status, tapped = client.run_taps(goal, on_feedback=on_feedback, cancel=self._cancel)
            if status == STATUS_CANCELED or self._cancel.is_set():
                raise TestCancelled(f"cancelled while tapping: {tapped.message}")
            if status != STATUS_SUCCEEDED or not tapped.success:
                raise TestFailed(f"tap program failed: {tapped.message}")
        except (ClientError, NodeExited) as exc:
            raise TestFailed(str(exc)) from exc
        r = tapped.report
        report = {"Method": r.method, "TotalTaps": int(r.total_taps), "SampleMass": r.sample_mass_kg,
                  "InitialVolume": r.initial_volume_m3, "FinalVolume": r.final_volume_m3,
                  "BulkDensity": r.bulk_density_kgpm3, "TappedDensity": r.tapped_density_kgpm3,
                  "HausnerRatio": r.hausner_ratio, "CompressibilityIndex": r.compressibility_index_percent,
                  "FlowCharacter": r.flowability_class}
        self._last_report = report
        instance.progress = 1.0
        return RunTapTest_Responses(**report)
