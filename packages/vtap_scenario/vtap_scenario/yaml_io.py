"""Reading and writing scenario YAML, with the two traps of plain yaml.safe_load closed.

1. YAML 1.1 (PyYAML) reads `1e-3` as the *string* "1e-3" (it wants `1.0e-3`); scenarios are full of such numbers,
   so this loader reads every decimal/exponent form as a float.
2. A repeated key silently wins over the first; here it is an error naming the key and the line.
"""
from __future__ import annotations

import re
from typing import Any

import yaml

from vtap_scenario.errors import ScenarioError

_FLOAT = re.compile(r"""^[-+]?(?:
    (?:[0-9][0-9_]*)\.[0-9_]*(?:[eE][-+]?[0-9]+)?
  | \.[0-9_]+(?:[eE][-+]?[0-9]+)?
  | [0-9][0-9_]*[eE][-+]?[0-9]+
  | \.(?:inf|Inf|INF) | \.(?:nan|NaN|NAN)
)$""", re.X)


class _Loader(yaml.SafeLoader):
    pass


# Replace the float resolver (the first character decides which resolvers are tried).
_Loader.yaml_implicit_resolvers = {k: [(tag, rx) for tag, rx in v if tag != "tag:yaml.org,2002:float"]
                                   for k, v in yaml.SafeLoader.yaml_implicit_resolvers.items()}
_Loader.add_implicit_resolver("tag:yaml.org,2002:float", _FLOAT, list("-+0123456789."))


def _construct_mapping(loader: _Loader, node: yaml.MappingNode, deep: bool = False) -> dict:
    loader.flatten_mapping(node)
    out: dict = {}
    for key_node, value_node in node.value:
        key = loader.construct_object(key_node, deep=True)
        if not isinstance(key, str):
            raise ScenarioError(f"<line {key_node.start_mark.line + 1}>", key, "string keys (field names)")
        if key in out:
            raise ScenarioError(key, loader.construct_object(value_node, deep=True),
                                "each key once per mapping",
                                f"repeated key on line {key_node.start_mark.line + 1}")
        out[key] = loader.construct_object(value_node, deep=True)
    return out


_Loader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _construct_mapping)


def parse_yaml(text: str) -> Any:
    """YAML text to plain Python data; a syntax error becomes a ScenarioError naming the line."""
    try:
        return yaml.load(text, Loader=_Loader)  # noqa: S506 (a SafeLoader subclass)
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark
        where = f"<line {mark.line + 1}, column {mark.column + 1}>" if mark else "<yaml>"
        raise ScenarioError(where, text.splitlines()[mark.line] if mark and mark.line < len(text.splitlines())
                            else None, "valid YAML", str(exc.problem)) from None
    except yaml.YAMLError as exc:
        raise ScenarioError("<yaml>", None, "valid YAML", str(exc)) from None


class _Dumper(yaml.SafeDumper):
    pass


def _represent_float(dumper: yaml.SafeDumper, value: float) -> yaml.ScalarNode:
    # repr is the shortest text that reads back to the same float; give its mantissa a dot (1.0e-05, not 1e-05)
    # so that a plain yaml.safe_load elsewhere (YAML 1.1) also reads it as a number.
    text = repr(value)
    if "inf" in text or "nan" in text:
        return yaml.SafeDumper.represent_float(dumper, value)
    mantissa, e, exponent = text.partition("e")
    if e and "." not in mantissa:
        text = f"{mantissa}.0e{exponent}"
    return dumper.represent_scalar("tag:yaml.org,2002:float", text)


def _represent_none(dumper: yaml.SafeDumper, _: None) -> yaml.ScalarNode:
    return dumper.represent_scalar("tag:yaml.org,2002:null", "null")


def _represent_list(dumper: yaml.SafeDumper, value: list) -> yaml.SequenceNode:
    # Lists of numbers (schedules, diameters) read best on one line; anything nested stays in block style.
    flow = all(not isinstance(v, (list, dict)) for v in value)
    return dumper.represent_sequence("tag:yaml.org,2002:seq", value, flow_style=flow)


_Dumper.add_representer(float, _represent_float)
_Dumper.add_representer(type(None), _represent_none)
_Dumper.add_representer(list, _represent_list)


def dump_yaml(data: Any) -> str:
    """Plain data to block-style YAML in the given key order."""
    return yaml.dump(data, Dumper=_Dumper, sort_keys=False, default_flow_style=False, allow_unicode=True, width=100)
