"""QGroundControl ``.plan`` for ArduSub: mission version 2, firmwareType 3, vehicleType 12.

The items are `mission_items`, the same ones the uploader sends. Each navigation item also
carries QGroundControl's own altitude keys (``AltitudeMode``, ``Altitude``,
``AMSLAltAboveTerrain``): without them QGroundControl takes every item's altitude as AMSL or
relative by its frame alone, shows seabed-relative items as AMSL and rewrites them to frame 0
when they are edited.
"""

from __future__ import annotations

import json

from shared.language import DEFAULT_SPEED_MPS, Mission
from shared.plan import Plan

from ..mission_items import (MAV_CMD_NAV_LOITER_TURNS, MAV_CMD_NAV_WAYPOINT, MAV_FRAME_GLOBAL,
                             MAV_FRAME_GLOBAL_RELATIVE_ALT, MAV_FRAME_GLOBAL_TERRAIN_ALT, mission_items)

FIRMWARE_ARDUPILOT = 3
VEHICLE_SUBMARINE = 12
# QGroundControlQmlGlobal::AltMode
ALT_MODE_MIXED = 0  # the plan-wide mode when items differ
ALT_MODE_RELATIVE = 1  # MAV_FRAME_GLOBAL_RELATIVE_ALT: here, relative to the surface (depth negative)
ALT_MODE_ABSOLUTE = 2  # MAV_FRAME_GLOBAL (AMSL)
ALT_MODE_TERRAIN_FRAME = 4  # MAV_FRAME_GLOBAL_TERRAIN_ALT: here, above the seabed
ALT_MODE_OF_FRAME = {MAV_FRAME_GLOBAL_RELATIVE_ALT: ALT_MODE_RELATIVE, MAV_FRAME_GLOBAL: ALT_MODE_ABSOLUTE,
                     MAV_FRAME_GLOBAL_TERRAIN_ALT: ALT_MODE_TERRAIN_FRAME}
NAV_COMMANDS = (MAV_CMD_NAV_WAYPOINT, MAV_CMD_NAV_LOITER_TURNS)


def to_qgc_plan(mission: Mission, plan: Plan) -> str:
    items, modes = [], set()
    for i, it in enumerate(mission_items(mission, plan)):
        item = {"type": "SimpleItem", "autoContinue": True, "command": it.command, "doJumpId": i + 1,
                "frame": it.frame, "params": [*it.params, it.lat, it.lon, it.alt]}
        if it.command in NAV_COMMANDS:
            mode = ALT_MODE_OF_FRAME[it.frame]
            modes.add(mode)
            # null is QGroundControl's NaN: an AMSL altitude above terrain applies only to its
            # "calculated above terrain" mode, and the seabed's depth is not known here anyway
            item.update({"AltitudeMode": mode, "Altitude": it.alt, "AMSLAltAboveTerrain": None})
        items.append(item)
    home = [plan.waypoints[0].lat, plan.waypoints[0].lon, 0] if plan.waypoints else [0, 0, 0]
    doc = {
        "fileType": "Plan",
        "version": 1,
        "groundStation": "Word2Wave",
        "mission": {
            "version": 2,
            "firmwareType": FIRMWARE_ARDUPILOT,
            "vehicleType": VEHICLE_SUBMARINE,
            "cruiseSpeed": DEFAULT_SPEED_MPS,
            "hoverSpeed": DEFAULT_SPEED_MPS,
            "globalPlanAltitudeMode": modes.pop() if len(modes) == 1 else ALT_MODE_MIXED,
            "plannedHomePosition": home,
            "items": items,
        },
        "geoFence": {"version": 2, "circles": [], "polygons": []},
        "rallyPoints": {"version": 2, "points": []},
    }
    return json.dumps(doc, indent=1)
