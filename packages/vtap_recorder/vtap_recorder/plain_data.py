"""ROS messages as plain data (dicts, lists, numbers, strings), for the YAML the recorder writes."""
from __future__ import annotations

from typing import Any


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
