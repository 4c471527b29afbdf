"""RunTapTest's parameters: the rules, and the RunTaps goal they make (no ROS, no SiLA server)."""
import pathlib

import pytest

from vtap_sila.tap_test_request import (InvalidScenarioError, InvalidScheduleError, METHOD_PRESETS, parse_request,
                                        tap_goal)

SCENARIOS = pathlib.Path(__file__).resolve().parents[3] / "scenarios"


def test_a_path_loads_the_file_and_the_scenario_method_keeps_its_program():
    request = parse_request(str(SCENARIOS / "tiny.yaml"), "scenario", [])
    assert request.scenario_path.endswith("tiny.yaml") and request.scenario_yaml == ""
    goal = tap_goal(request)
    assert goal.profile == "custom" and list(goal.tap_schedule) == [2, 4]
    assert goal.amplitude_m == pytest.approx(1e-3) and goal.frequency_hz == pytest.approx(10.0)


def test_yaml_text_a_preset_and_a_schedule_replace_the_scenarios():
    text = (SCENARIOS / "tiny.yaml").read_text()
    request = parse_request(text, "usp616_method1_high_drop", [3, 10])
    assert request.scenario_path == "" and request.scenario_yaml == text
    goal = tap_goal(request)
    assert goal.profile == "usp616_method1_high_drop"
    assert (goal.amplitude_m, goal.frequency_hz, goal.lift_shape) == (0.0, 0.0, "")  # the preset's own
    assert list(goal.tap_schedule) == [3, 10] and goal.max_taps == 10  # tiny caps at 6: raised to the schedule


@pytest.mark.parametrize("schedule", [[4, 2], [2, 2], [0, 3]])
def test_a_schedule_that_is_not_strictly_ascending_positive_is_refused(schedule):
    with pytest.raises(InvalidScheduleError, match="TapSchedule"):
        parse_request(str(SCENARIOS / "tiny.yaml"), "scenario", schedule)


def test_a_missing_file_and_an_invalid_scenario_name_the_parameter():
    with pytest.raises(InvalidScenarioError, match="Scenario: '/no/such.yaml' is no scenario file"):
        parse_request("/no/such.yaml", "scenario", [])
    with pytest.raises(InvalidScenarioError, match=r"Scenario \(YAML text\)"):
        parse_request("name: x\nseed: -1\n", "scenario", [])


def test_the_presets_are_the_tappers():
    from vtap_scenario import PRESETS

    assert METHOD_PRESETS == ("scenario", *PRESETS)
    with pytest.raises(ValueError, match="MethodPreset"):
        parse_request(str(SCENARIOS / "tiny.yaml"), "fast", [])
