"""Full message definitions (rosbag2's `ros2msg` schema text) and type hashes from the installed interface files.

rosbag2 stores, per topic type, the type's own `.msg` text followed by every type it depends on, each introduced by
a line of 80 `=` and `MSG: pkg/msg/Type`. The definitions come from the rosidl share folders (`share/<pkg>/msg/*.msg`
in the ament prefixes, here the venv). Types without a `.msg` file of their own -- those rosidl derives from an action
or a service (`pkg/action/RunTaps_FeedbackMessage`, `pkg/srv/Trigger_Request`, ...) -- are written out from the type
description that rosidl installs next to the interface file (`share/<pkg>/action/RunTaps.json`), which lists every
field; that JSON also carries the RIHS01 type hashes (REP 2011), the same the type support reports on the graph.
"""
from __future__ import annotations

import functools
import json
import os
import pathlib
import sys
from dataclasses import dataclass
from typing import Dict, List, Optional, Tuple

SEPARATOR = "=" * 80

# type_description_interfaces/msg/FieldType: base ids, +48 fixed array, +96 bounded sequence, +144 sequence
_PRIMITIVES = {2: "int8", 3: "uint8", 4: "int16", 5: "uint16", 6: "int32", 7: "uint32", 8: "int64", 9: "uint64",
               10: "float32", 11: "float64", 12: "float64", 13: "char", 14: "wchar", 15: "bool", 16: "byte",
               17: "string", 18: "wstring", 19: "string", 20: "wstring", 21: "string", 22: "wstring"}


class DefinitionNotFound(LookupError):
    """No interface file or type description for the type in any ament prefix."""


@dataclass(frozen=True)
class TypeDefinition:
    name: str              # pkg/msg/Type
    text: str              # the full ros2msg schema: own definition + all dependencies
    type_hash: str         # RIHS01_<hex>, "" when unknown


def normalise_type_name(name: str) -> str:
    """'pkg/Type' -> 'pkg/msg/Type'; 'pkg/msg/Type' unchanged."""
    parts = name.split("/")
    if len(parts) == 2:
        return f"{parts[0]}/msg/{parts[1]}"
    if len(parts) == 3:
        return name
    raise ValueError(f"type name {name!r} is not of the form package/msg/Type")


def _prefixes() -> List[pathlib.Path]:
    paths = [p for p in os.environ.get("AMENT_PREFIX_PATH", "").split(os.pathsep) if p]
    if sys.prefix not in paths:
        paths.append(sys.prefix)
    return [pathlib.Path(p) for p in paths]


def _interface_file(package: str, kind: str, stem: str, suffix: str) -> Optional[pathlib.Path]:
    for prefix in _prefixes():
        path = prefix / "share" / package / kind / f"{stem}{suffix}"
        if path.is_file():
            return path
    return None


@functools.lru_cache(maxsize=None)
def _descriptions(package: str, kind: str, stem: str) -> Tuple[Dict[str, dict], Dict[str, str]]:
    """(type name -> type description, type name -> hash) from share/<pkg>/<kind>/<stem>.json."""
    path = _interface_file(package, kind, stem, ".json")
    if path is None:
        return {}, {}
    data = json.loads(path.read_text(encoding="utf-8"))
    msg = data.get("type_description_msg", {})
    descriptions = {d["type_name"]: d for d in [msg.get("type_description", {}), *msg.get(
        "referenced_type_descriptions", [])] if "type_name" in d}
    hashes = {h["type_name"]: h["hash_string"] for h in data.get("type_hashes", [])}
    return descriptions, hashes


def _stem_candidates(kind: str, name: str) -> List[str]:
    """Interface files that may describe the type: its own, then (for derived types) the service/action file."""
    stems = [name]
    if kind in ("srv", "action"):
        for suffix in ("_SendGoal_Request", "_SendGoal_Response", "_SendGoal_Event", "_SendGoal",
                       "_GetResult_Request", "_GetResult_Response", "_GetResult_Event", "_GetResult",
                       "_FeedbackMessage", "_Request", "_Response", "_Event", "_Goal", "_Result", "_Feedback"):
            if name.endswith(suffix):
                stems.append(name[: -len(suffix)])
                break
    return stems


def type_description(type_name: str) -> Tuple[dict, str]:
    """(type description dict, RIHS01 hash) of a type, from the JSON rosidl installs; raises DefinitionNotFound."""
    full = normalise_type_name(type_name)
    package, kind, name = full.split("/")
    for stem in _stem_candidates(kind, name):
        descriptions, hashes = _descriptions(package, kind, stem)
        if full in descriptions:
            return descriptions[full], hashes.get(full, "")
    raise DefinitionNotFound(f"no type description for {full} in the ament prefixes "
                             f"({', '.join(str(p) for p in _prefixes())})")


def type_hash(type_name: str) -> str:
    """RIHS01 hash string of a type ('' when no description is installed)."""
    try:
        return type_description(type_name)[1]
    except DefinitionNotFound:
        return ""


def _field_type_text(field_type: dict) -> str:
    type_id = int(field_type["type_id"])
    base, group = type_id % 48, type_id // 48
    if base == 1:  # .msg syntax names nested types pkg/Type (parsers resolve pkg/Type against the MSG: headers)
        nested = field_type["nested_type_name"].split("/")
        element = f"{nested[0]}/{nested[-1]}"
    elif base in _PRIMITIVES:
        element = _PRIMITIVES[base]
        if base in (21, 22) and field_type.get("string_capacity"):
            element += f"<={field_type['string_capacity']}"
    else:
        raise ValueError(f"field type id {type_id} is not supported")
    capacity = field_type.get("capacity", 0)
    return element + {0: "", 1: f"[{capacity}]", 2: f"[<={capacity}]", 3: "[]"}[group]


def _synthesised_text(description: dict) -> str:
    """A .msg text for a type that has no .msg file (derived from an action or a service)."""
    lines = []
    for f in description["fields"]:
        if f["name"] == "structure_needs_at_least_one_member":
            continue
        lines.append(f"{_field_type_text(f['type'])} {f['name']}")
    return "\n".join(lines) + ("\n" if lines else "")


def own_text(type_name: str) -> str:
    """The definition of the type alone: its .msg file's text, or one written from its type description."""
    full = normalise_type_name(type_name)
    package, kind, name = full.split("/")
    if kind == "msg":
        path = _interface_file(package, kind, name, ".msg")
        if path is not None:
            return path.read_text(encoding="utf-8")
    return _synthesised_text(type_description(full)[0])


def _dependencies(type_name: str) -> List[str]:
    """The nested types a type's fields refer to, in field order (from its type description)."""
    description, _ = type_description(type_name)
    deps: List[str] = []
    for f in description["fields"]:
        nested = f["type"].get("nested_type_name", "")
        if nested and nested not in deps:
            deps.append(nested)
    return deps


def _header_name(type_name: str) -> str:
    """The name after `MSG:`: pkg/msg/Type; a type derived from an action or service (no .msg of its own) as
    pkg/Type, the same name its users' fields give it, because readers (rosbags, mcap_ros2) resolve `pkg/Type` in a
    field as `pkg/msg/Type` and would not find `pkg/action/Type`."""
    package, kind, name = type_name.split("/")
    return type_name if kind == "msg" else f"{package}/{name}"


@functools.lru_cache(maxsize=None)
def full_definition(type_name: str) -> TypeDefinition:
    """The type's ros2msg schema as rosbag2 stores it: own text, then each dependency (depth first, once)."""
    root = normalise_type_name(type_name)
    seen = {root}
    parts = [own_text(root)]

    def visit(name: str) -> None:
        for dep in _dependencies(name):
            if dep in seen:
                continue
            seen.add(dep)
            text = own_text(dep)
            parts.append(f"\n{SEPARATOR}\nMSG: {_header_name(dep)}\n{text}")
            visit(dep)

    visit(root)
    return TypeDefinition(name=root, text="".join(parts), type_hash=type_description(root)[1])


def message_class(type_name: str):
    """The generated Python class of a message type ('pkg/msg/Type', 'pkg/action/X_FeedbackMessage', ...)."""
    import importlib

    package, kind, name = normalise_type_name(type_name).split("/")
    module = importlib.import_module(f"{package}.{kind}")
    if hasattr(module, name):
        return getattr(module, name)
    # derived action/service types hang off their interface's class: RunTaps.Impl.FeedbackMessage, Trigger.Request
    for stem in _stem_candidates(kind, name)[1:]:
        parent = getattr(module, stem, None)
        if parent is None:
            continue
        rest = name[len(stem) + 1:]
        for holder in (parent, getattr(parent, "Impl", None)):
            if holder is not None and hasattr(holder, rest):
                return getattr(holder, rest)
    raise DefinitionNotFound(f"no Python class for {type_name} (is its interface package installed?)")
