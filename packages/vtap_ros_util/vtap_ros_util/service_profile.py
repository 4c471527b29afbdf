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


def nodes_profiles_file() -> Optional[str]:
    """The profiles file Fast DDS will read in a vtap node started from this environment: the user's
    (FASTRTPS_DEFAULT_PROFILES_FILE), else PROFILE_FILE; None for an RMW other than Fast DDS."""
    rmw = os.environ.get("RMW_IMPLEMENTATION", "rmw_fastrtps_cpp")
    if not rmw.startswith("rmw_fastrtps"):
        return None
    return os.environ.get(PROFILES_ENV) or str(PROFILE_FILE)


def use_service_profile() -> Optional[str]:
    """Point Fast DDS at nodes_profiles_file() for this process and its children (a no-op when the user named a
    file, or for another RMW). Returns that file (None: another RMW)."""
    chosen = nodes_profiles_file()
    if chosen is not None:
        os.environ[PROFILES_ENV] = chosen
    return chosen
