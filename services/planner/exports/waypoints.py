"""Mission Planner's ``.waypoints`` (QGC WPL 110), written and read by pymavlink's own `mavwp`.

Line 0 is the home position (the start, at the surface: ArduPilot replaces it with its own), then
the `mission_items`, exactly what the uploader sends. mavwp writes coordinates with six
decimals (11 cm of latitude at most).
"""

from __future__ import annotations

import tempfile
from pathlib import Path

from pymavlink import mavwp
from pymavlink.dialects.v20 import ardupilotmega as mav

from shared.language import Mission
from shared.plan import Plan

from ..mavlink2 import speak_mavlink2
from ..mission_items import MissionItem, NotW2W, home_item, mission_from_items, mission_items


def to_waypoints(mission: Mission, plan: Plan) -> str:
    speak_mavlink2()  # MISSION_ITEM of MAVLink 2
    loader = mavwp.MAVWPLoader()
    items = [home_item(plan), *mission_items(mission, plan)] if plan.waypoints else []
    for seq, it in enumerate(items):
        loader.add(mav.MAVLink_mission_item_message(0, 0, seq, it.frame, it.command, int(seq == 0), 1, *it.params,
                                                    it.lat, it.lon, it.alt, mav.MAV_MISSION_TYPE_MISSION))
    with tempfile.TemporaryDirectory() as folder:  # mavwp writes to a file name only
        path = Path(folder) / "mission.waypoints"
        loader.save(str(path))
        return path.read_text()


def read_waypoints(text: str) -> list[MissionItem]:
    """The mission items of a ``.waypoints`` file, home (line 0) left out."""
    speak_mavlink2()
    loader = mavwp.MAVWPLoader()
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "mission.waypoints"
        path.write_text(text)
        try:
            loader.load(str(path))
        except (mavwp.MAVWPError, ValueError) as exc:
            raise NotW2W(f"not a QGC WPL 110 waypoint file: {exc}") from None
    return [MissionItem(w.command, w.frame, (w.param1, w.param2, w.param3, w.param4), w.x, w.y, w.z)
            for w in (loader.wp(i) for i in range(1, loader.count()))]


# Six decimals of a degree put each position up to 7 cm off (half a step of latitude and of
# longitude at once), so two positions of one point can read up to 15 cm apart.
WAYPOINTS_TOLERANCE_M = 0.15


def from_waypoints(text: str) -> Mission:
    return mission_from_items(read_waypoints(text), tolerance_m=WAYPOINTS_TOLERANCE_M)
