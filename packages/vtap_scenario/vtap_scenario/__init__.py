"""vtap scenarios: the validated, documented YAML schema of one experiment (SI units), and the tap-machine presets.

    load(path_or_text) -> Scenario          validate a file or text; ScenarioError names the bad field
    load_file(path), load_text(text)        the same, unambiguous (for the LoadScenario service)
    Scenario.to_yaml()                      the normal form (every default filled); load(s.to_yaml()) == s
    resolve_profile(name, ...) -> TapProfile  a preset or custom cam cycle, validated (vtap_tapper moves it)
    load_hourglass(path_or_text) -> HourglassScenario   the hourglass kind (a top-level `hourglass:` section)

No engine and no ROS here: the nodes, the CLI and the tests all read scenarios through this package.
"""
from vtap_scenario.errors import FieldError, ScenarioError
from vtap_scenario.hourglass import HourglassScenario, is_hourglass_mapping, load_hourglass
from vtap_scenario.psd_schema import Psd
from vtap_scenario.scenario import Scenario, from_mapping, load, load_file, load_psd, load_text, parse_fill
from vtap_scenario.sections import (Container, Fill, FillColumn, FillStages, Material, Measurement, Outputs, Settle,
                                    Tap, TimeStep)
from vtap_scenario.tap_profile import PRESETS, PROFILE_NAMES, TapProfile, resolve_profile

__all__ = ["FieldError", "ScenarioError", "HourglassScenario", "is_hourglass_mapping", "load_hourglass",
           "Psd", "Scenario", "from_mapping", "load", "load_file", "load_psd",
           "load_text", "parse_fill", "Container", "Fill", "FillColumn", "FillStages", "Material", "Measurement",
           "Outputs", "Settle", "Tap", "TimeStep", "PRESETS", "PROFILE_NAMES", "TapProfile", "resolve_profile"]
