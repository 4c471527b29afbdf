"""RunTapTest's parameters checked and turned into what the ROS interfaces take: LoadScenario's request, RunTaps' goal.

No ROS and no SiLA here (the errors are plain ValueErrors naming the parameter; the feature maps them to its
defined execution errors), so the rules are testable on their own.
"""
from __future__ import annotations

import pathlib
from dataclasses import dataclass
from typing import List, Sequence

import vtap_scenario
from vtap_scenario import PRESETS

SCENARIO_METHOD = "scenario"  # MethodPreset: keep the scenario's own tap section
METHOD_PRESETS = (SCENARIO_METHOD, *PRESETS)


class InvalidScenarioError(ValueError):
    """The Scenario parameter names no readable file or is not a valid scenario."""


class InvalidScheduleError(ValueError):
    """The TapSchedule parameter is not strictly ascending positive counts."""


@dataclass(frozen=True)
class TapTestRequest:
    scenario: vtap_scenario.Scenario
    scenario_path: str        # for LoadScenario: the file, or "" when the YAML text is given
    scenario_yaml: str        # for LoadScenario: the text, or "" when a file is given
    method: str               # preset name, or SCENARIO_METHOD
    tap_schedule: List[int]   # empty = the scenario's


def parse_request(scenario: str, method_preset: str, tap_schedule: Sequence[int]) -> TapTestRequest:
    """Check the three parameters; raises InvalidScenarioError / InvalidScheduleError / ValueError (method)."""
    if method_preset not in METHOD_PRESETS:
        raise ValueError(f"MethodPreset: {method_preset!r} is not one of {', '.join(METHOD_PRESETS)}")
    schedule = [int(n) for n in tap_schedule]
    if any(n < 1 for n in schedule) or any(b <= a for a, b in zip(schedule, schedule[1:], strict=False)):
        raise InvalidScheduleError(f"TapSchedule: {schedule} must be tap counts >= 1, strictly ascending "
                                   "(e.g. [10, 500, 1250]), or empty for the scenario's schedule")
    if "\n" in scenario:
        try:
            parsed = vtap_scenario.load_text(scenario)
        except ValueError as exc:
            raise InvalidScenarioError(f"Scenario (YAML text): {exc}") from exc
        return TapTestRequest(parsed, "", scenario, method_preset, schedule)
    path = pathlib.Path(scenario).expanduser()
    if not path.is_file():
        raise InvalidScenarioError(f"Scenario: {scenario!r} is no scenario file on the tester's machine (give a path "
                                   "to a YAML file, or the YAML text itself)")
    try:
        parsed = vtap_scenario.load_file(str(path))
    except ValueError as exc:
        raise InvalidScenarioError(f"Scenario ({path}): {exc}") from exc
    return TapTestRequest(parsed, str(path.resolve()), "", method_preset, schedule)


def tap_goal(request: TapTestRequest):
    """The RunTaps goal: the scenario's tap program, with the method preset and the schedule given instead."""
    from vtap_bringup.commands.run import _goal_from_scenario

    goal = _goal_from_scenario(request.scenario)
    if request.method != SCENARIO_METHOD:
        # the preset's own drop, rate and cam cycle: 0 / "" keep the preset's values (RunTaps.action)
        goal.profile = request.method
        goal.amplitude_m = goal.frequency_hz = goal.lift_fraction = goal.impact_duration_s = 0.0
        goal.lift_shape = ""
    if request.tap_schedule:
        goal.tap_schedule = list(request.tap_schedule)
        if goal.max_taps:  # a cap below the new schedule's end would refuse it; 0 = no cap stays
            goal.max_taps = max(int(goal.max_taps), request.tap_schedule[-1])
    return goal
