"""Small helpers shared by the recorder and the player: ROS messages as plain data, parameter descriptors."""
from __future__ import annotations

from typing import Any

from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor, ParameterType


def message_to_data(msg: Any) -> Any:
    """A ROS message as dicts/lists/numbers/strings (for YAML), recursively."""
    if hasattr(msg, "get_fields_and_field_types"):
        return {name: message_to_data(getattr(msg, name)) for name in msg.get_fields_and_field_types()}
    if isinstance(msg, (bytes, bytearray)):
        return list(msg)
    if isinstance(msg, (list, tuple)) or type(msg).__name__ in ("ndarray", "array"):
        return [message_to_data(v) for v in msg]
    if hasattr(msg, "item") and not isinstance(msg, (str, int, float, bool)):
        return msg.item()
    return msg


def float_param(description: str, lo: float, hi: float, read_only: bool = False) -> ParameterDescriptor:
    return ParameterDescriptor(type=ParameterType.PARAMETER_DOUBLE, description=description, read_only=read_only,
                               floating_point_range=[FloatingPointRange(from_value=lo, to_value=hi)])


def int_param(description: str, lo: int, hi: int, read_only: bool = False) -> ParameterDescriptor:
    return ParameterDescriptor(type=ParameterType.PARAMETER_INTEGER, description=description, read_only=read_only,
                               integer_range=[IntegerRange(from_value=lo, to_value=hi, step=1)])


def string_param(description: str, read_only: bool = False) -> ParameterDescriptor:
    return ParameterDescriptor(type=ParameterType.PARAMETER_STRING, description=description, read_only=read_only)


def strings_param(description: str, read_only: bool = False) -> ParameterDescriptor:
    return ParameterDescriptor(type=ParameterType.PARAMETER_STRING_ARRAY, description=description,
                               read_only=read_only)


def bool_param(description: str, read_only: bool = False) -> ParameterDescriptor:
    return ParameterDescriptor(type=ParameterType.PARAMETER_BOOL, description=description, read_only=read_only)
