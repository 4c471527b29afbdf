"""Fast DDS profile for the services a vtap node serves: its responses wait for the client's side of discovery.

rmw_fastrtps drops a response when the server has not yet matched the client's response reader 100 ms after the
request (the two directions of a service are discovered separately; a loaded machine can take longer). The profile
file next to this module gives the response writers 2 s instead (its comment says why that much). A node applies it
before rclpy.init; a profiles file the user names in FASTRTPS_DEFAULT_PROFILES_FILE is left alone (theirs should
carry a "service" data_writer profile of its own), and so is another RMW.
"""
from __future__ import annotations

import os
import pathlib
from typing import Optional

PROFILE_FILE = pathlib.Path(__file__).with_name("fastdds_service_profile.xml")
PROFILES_ENV = "FASTRTPS_DEFAULT_PROFILES_FILE"  # the name Fast DDS 2.x (Jazzy's) reads


def use_service_profile() -> Optional[str]:
    """Point Fast DDS at PROFILE_FILE for this process and its children, unless the user chose a profiles file or
    an RMW other than Fast DDS. Returns the profiles file Fast DDS will read (None: none, or another RMW)."""
    rmw = os.environ.get("RMW_IMPLEMENTATION", "rmw_fastrtps_cpp")
    if not rmw.startswith("rmw_fastrtps"):
        return None
    if os.environ.get(PROFILES_ENV):
        return os.environ[PROFILES_ENV]
    os.environ[PROFILES_ENV] = str(PROFILE_FILE)
    return str(PROFILE_FILE)
