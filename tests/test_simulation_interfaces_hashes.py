"""The built simulation_interfaces equals upstream's where it matters to other tools: the RIHS01 type hashes.

The expected hashes are the ones upstream's own generated code publishes (rosidl_generator_c's
`*__description.c` files of a build of ros-simulation/simulation_interfaces, found in public repositories), for
every type vtap serves and every message they use. A type hash covers names, field names, field types and default
values (not comments, not constants), so equal hashes mean a peer built against upstream talks to vtap unchanged.
The three served types for which no published hash was found (SetSimulationState, GetSimulatorFeatures,
SimulateSteps) are built only from the verified messages; their field lists are checked instead."""
import json
import pathlib
import sys

import pytest

SHARE = pathlib.Path(sys.prefix) / "share" / "simulation_interfaces"

PUBLISHED = {
    "msg/Result": "cf43a306adff3337a0a47143d8f5689933bc70a30478f13b077dc1fe3bc5ad17",
    "msg/SimulationState": "bb9f87ccdd98fba113052a512d9801e84ce732d0a2b3c2b0cb281828de36e415",
    "msg/SimulatorFeatures": "8b101c8529bc0ea3dcf056078254768f39832b9ef0adaf93bd5cea96c0de3305",
    "srv/StepSimulation": "913fe0653690ce6bf8f09f316e6a626747012e9fca31e26719910d417aa8565c",
    "srv/StepSimulation_Request": "cda33f6887815f3dce0f90e61fd8efd39bda13ae264ddede15c33fbad890630e",
    "srv/StepSimulation_Response": "5b4acf2d0ce7c3fc125d0bef2acb9b5a81377e80db6b696b81beeffb9824fb5c",
    "srv/StepSimulation_Event": "1796fda54ba381a56d32c10784cabf78e14d6c8a1912a515a47d6597ad431d90",
    "srv/ResetSimulation": "4ce285d7ff9b8ac70dcc95161f32bf54c05a6f4b13427990e41ab40c36c39646",
    "srv/GetSimulationState": "3362dcebee4b1afebbf9c4beee5c79c1455385aded62092a892d61fde8644f30",
    "srv/GetSimulationState_Request": "c6d65bc5c0a95ca2886bc57f146f803e01722c84ddb5acd5f32a4417f55eecfb",
    "srv/GetSimulationState_Response": "dc80ce852a5ab04c2b23cdd47910cee1bcc46e0f1931cac85825e6916b15517f",
    "srv/GetSimulationState_Event": "34cdb4f06989af235d3403650bae196550a928870b69740899fadc922899748f",
}


def built_hashes() -> dict:
    hashes = {}
    for path in SHARE.glob("*/*.json"):
        for entry in json.loads(path.read_text())["type_hashes"]:
            hashes[entry["type_name"].removeprefix("simulation_interfaces/")] = entry["hash_string"]
    return hashes


@pytest.mark.parametrize("type_name", sorted(PUBLISHED))
def test_type_hash_equals_upstreams(type_name):
    assert built_hashes().get(type_name) == f"RIHS01_{PUBLISHED[type_name]}"


def test_the_package_is_complete():
    names = {p.stem for p in SHARE.glob("*/*.idl")}
    served = {"GetSimulatorFeatures", "GetSimulationState", "SetSimulationState", "StepSimulation",
              "ResetSimulation", "SimulateSteps"}
    others = {"Bounds", "EntityCategory", "EntityFilters", "EntityInfo", "EntityState", "NamedPose", "Resource",
              "Result", "SimulationState", "SimulatorFeatures", "SpawnEntity", "SpawnResult", "Spawnable",
              "TagsFilter", "WorldResource", "DeleteEntity", "GetAvailableWorlds", "GetCurrentWorld", "GetEntities",
              "GetEntitiesStates", "GetEntityBounds", "GetEntityInfo", "GetEntityState", "GetNamedPoseBounds",
              "GetNamedPoses", "GetSpawnables", "LoadWorld", "SetEntityInfo", "SetEntityState", "SpawnEntities",
              "UnloadWorld"}
    assert served | others <= names


def test_field_lists_of_the_served_types_without_a_published_hash():
    from simulation_interfaces.action import SimulateSteps
    from simulation_interfaces.srv import GetSimulatorFeatures, SetSimulationState

    assert SetSimulationState.Request.get_fields_and_field_types() == {"state": "simulation_interfaces/SimulationState"}
    assert SetSimulationState.Response.get_fields_and_field_types() == {"result": "simulation_interfaces/Result"}
    assert (SetSimulationState.Response.ALREADY_IN_TARGET_STATE, SetSimulationState.Response.STATE_TRANSITION_ERROR,
            SetSimulationState.Response.INCORRECT_TRANSITION) == (101, 102, 103)
    assert GetSimulatorFeatures.Request.get_fields_and_field_types() == {}
    assert GetSimulatorFeatures.Response.get_fields_and_field_types() == {
        "features": "simulation_interfaces/SimulatorFeatures"}
    assert SimulateSteps.Goal.get_fields_and_field_types() == {"steps": "uint64"}
    assert SimulateSteps.Result.get_fields_and_field_types() == {"result": "simulation_interfaces/Result"}
    assert SimulateSteps.Feedback.get_fields_and_field_types() == {"completed_steps": "uint64",
                                                                   "remaining_steps": "uint64"}
