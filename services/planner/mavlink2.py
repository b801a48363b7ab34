"""pymavlink set to MAVLink 2, when it is used rather than when a module is imported."""

from __future__ import annotations

import os

from pymavlink import mavutil


def speak_mavlink2() -> None:
    """Make pymavlink speak MAVLink 2: its connections and `mavwp` take their messages from its
    global dialect, which it picks by the MAVLINK20 variable (and sets itself on hearing a MAVLink 2
    frame). Called before a connection is opened or a waypoint file is read."""
    os.environ["MAVLINK20"] = "1"
    if mavutil.mavlink.WIRE_PROTOCOL_VERSION != "2.0":
        mavutil.set_dialect(mavutil.current_dialect)
