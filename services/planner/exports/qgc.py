"""QGroundControl ``.plan`` for ArduSub: mission version 2, firmwareType 3, vehicleType 12.

The items are `mission_items`, the same ones the uploader sends.
"""

from __future__ import annotations

import json

from shared.language import DEFAULT_SPEED_MPS, Mission
from shared.plan import Plan

from ..mission_items import mission_items

FIRMWARE_ARDUPILOT = 3
VEHICLE_SUBMARINE = 12


def to_qgc_plan(mission: Mission, plan: Plan) -> str:
    items = [{"type": "SimpleItem", "autoContinue": True, "command": it.command, "doJumpId": i + 1,
              "frame": it.frame, "params": [*it.params, it.lat, it.lon, it.alt]}
             for i, it in enumerate(mission_items(mission, plan))]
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
            "plannedHomePosition": home,
            "items": items,
        },
        "geoFence": {"version": 2, "circles": [], "polygons": []},
        "rallyPoints": {"version": 2, "points": []},
    }
    return json.dumps(doc, indent=1)
