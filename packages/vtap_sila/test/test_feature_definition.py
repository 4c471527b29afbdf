"""The feature definition loads (sila2 validates it against the SiLA schema) and the generated copy is current."""
import pathlib

SOURCE = pathlib.Path(__file__).resolve().parent.parent / "feature" / "TappedDensityTester.sila.xml"


def _canonical(path: pathlib.Path) -> str:
    import xml.etree.ElementTree as ET

    return ET.canonicalize(from_file=str(path), strip_text=True)


def test_the_generated_feature_is_the_committed_definition():
    from vtap_sila.generated import tappeddensitytester

    generated = pathlib.Path(tappeddensitytester.__file__).parent / "TappedDensityTester.sila.xml"
    # the generator rewrites the file (attribute order, the XML declaration): compare the canonical forms
    assert _canonical(generated) == _canonical(SOURCE), (
        "regenerate packages/vtap_sila/vtap_sila/generated (see packages/vtap_sila/README.md)")


def test_the_feature_has_the_commands_properties_and_errors_of_a_tester():
    from sila2.framework import Feature

    feature = Feature(str(SOURCE))
    assert feature.fully_qualified_identifier == "org.vtap/instruments/TappedDensityTester/v1"
    run = feature._observable_commands["RunTapTest"]
    assert [p._identifier for p in run.parameters] == ["Scenario", "MethodPreset", "TapSchedule"]
    assert {r._identifier for r in run.responses} >= {"TotalTaps", "SampleMass", "InitialVolume", "FinalVolume",
                                                        "BulkDensity", "TappedDensity", "HausnerRatio",
                                                        "CompressibilityIndex"}
    assert [r._identifier for r in run.intermediate_responses] == ["Reading"]
    assert "CancelTapTest" in feature._unobservable_commands
    assert "TesterState" in feature._observable_properties and "LastReport" in feature._unobservable_properties
    assert {"TestCancelled", "TesterBusy", "InvalidScenario"} <= set(feature.defined_execution_errors)


def test_the_method_presets_of_the_definition_are_the_ones_the_server_accepts():
    import xml.etree.ElementTree as ET

    from vtap_sila.tap_test_request import METHOD_PRESETS

    ns = {"s": "http://www.sila-standard.org"}
    root = ET.parse(SOURCE).getroot()
    parameter = next(p for p in root.iterfind(".//s:Parameter", ns) if p.findtext("s:Identifier", None, ns) ==
                     "MethodPreset")
    assert tuple(v.text for v in parameter.iterfind(".//s:Set/s:Value", ns)) == METHOD_PRESETS
