"""What a Foxglove layout file asks for: the message paths of its panels and the topics they name.

A message path is `/topic.field.field` (Foxglove's syntax; filters `{...}` and slices `[...]` may follow a field).
Used by the tests to check msgs_config/foxglove/vtap_layout.json against what the bridge advertises, and that every
field it plots exists in the topic's message type.
"""
from __future__ import annotations

import json
import pathlib
import re
from typing import Iterator, List, Tuple, Union

_PATH_KEYS = ("value", "topicPath", "topicToRender", "diffTopicPath")
_TOPIC = re.compile(r"(/[A-Za-z0-9_/~]+)")


def load(path: Union[str, pathlib.Path]) -> dict:
    return json.loads(pathlib.Path(path).read_text(encoding="utf-8"))


def _walk(node) -> Iterator[Tuple[str, object]]:
    if isinstance(node, dict):
        for key, value in node.items():
            yield key, value
            yield from _walk(value)
    elif isinstance(node, list):
        for value in node:
            yield from _walk(value)


def message_paths(layout: dict) -> List[str]:
    """Every message path a panel reads (plots, raw messages, diagnostics), in file order, once each."""
    paths: List[str] = []
    for key, value in _walk(layout.get("configById", {})):
        if key in _PATH_KEYS and isinstance(value, str) and value.startswith("/") and value not in paths:
            paths.append(value)
    return paths


def split_path(path: str) -> Tuple[str, List[str]]:
    """('/topic', ['field', 'field']) of a message path; filters and slices are dropped."""
    match = _TOPIC.match(path)
    if match is None:
        raise ValueError(f"{path!r} is not a message path (/topic.field...)")
    topic = match.group(1)
    rest = re.sub(r"\{[^}]*\}|\[[^\]]*\]", "", path[len(topic):])
    return topic, [f for f in rest.split(".") if f]


def topics(layout: dict) -> List[str]:
    """Every topic the layout names: those of its message paths and those the 3D panels draw."""
    names: List[str] = []
    for path in message_paths(layout):
        topic = split_path(path)[0]
        if topic not in names:
            names.append(topic)
    for panel_id, config in layout.get("configById", {}).items():
        if panel_id.startswith("3D!"):
            for topic in config.get("topics", {}):
                if topic not in names:
                    names.append(topic)
    return names
