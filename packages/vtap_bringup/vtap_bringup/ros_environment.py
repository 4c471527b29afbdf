"""Make a venv-installed ROS 2 usable without sourcing a setup script.

The ROS wheels and vtap_interfaces are installed into the venv prefix, so the ament index lives there too.
AMENT_PREFIX_PATH is unset on a fresh shell and ament_index lookups then raise; default it to the venv prefix.
"""
import os
import sys


def ensure_ament_prefix_path() -> None:
    """Add this interpreter's prefix to AMENT_PREFIX_PATH if it is missing (child processes inherit it)."""
    current = [p for p in os.environ.get("AMENT_PREFIX_PATH", "").split(os.pathsep) if p]
    if sys.prefix not in current:
        os.environ["AMENT_PREFIX_PATH"] = os.pathsep.join([sys.prefix, *current])
