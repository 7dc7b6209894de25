"""The DDS transport settings of every escher process: the Fast DDS profile config/fastdds.xml
(deeper shared-memory buffers, so that a subscriber that takes every topic, the bag recorder,
loses nothing when the machine stalls it for a moment; the file says why and how much).

Call `use_escher_profile()` before `rclpy.init()`: Fast DDS reads the profile file named by the
environment when the participant is created. It changes nothing when another RMW is chosen or
the user already names a profile file.
"""
from __future__ import annotations

import os

from escher_core import paths

PROFILE = "fastdds.xml"
PROFILE_VARIABLES = ("FASTRTPS_DEFAULT_PROFILES_FILE", "FASTDDS_DEFAULT_PROFILES_FILE")


def use_escher_profile() -> None:
    """Point Fast DDS at config/fastdds.xml for this process (and the processes it starts)."""
    if os.environ.get("RMW_IMPLEMENTATION", "rmw_fastrtps_cpp") != "rmw_fastrtps_cpp":
        return
    if any(os.environ.get(name) for name in PROFILE_VARIABLES):
        return
    os.environ[PROFILE_VARIABLES[0]] = str(paths.config(PROFILE))
