"""QGroundControl ``.plan`` for ArduSub: mission version 2, firmwareType 3, vehicleType 12, and
such a plan read back into W2W commands where its items map onto them.

The items are `mission_items`, the same ones the uploader sends. Each navigation item also
carries QGroundControl's own altitude keys (``AltitudeMode``, ``Altitude``,
``AMSLAltAboveTerrain``): without them QGroundControl takes every item's altitude as AMSL or
relative by its frame alone, shows seabed-relative items as AMSL and rewrites them to frame 0
when they are edited.
"""

from __future__ import annotations

import json
import math

from shared.language import DEFAULT_SPEED_MPS, Mission
from shared.plan import Plan

from ..mission_items import (MAV_CMD_NAV_LOITER_TURNS, MAV_CMD_NAV_WAYPOINT, MAV_FRAME_GLOBAL,
                             MAV_FRAME_GLOBAL_RELATIVE_ALT, MAV_FRAME_GLOBAL_TERRAIN_ALT, MissionItem, NotW2W,
                             mission_from_items, mission_items)

FIRMWARE_ARDUPILOT = 3
VEHICLE_SUBMARINE = 12
# QGroundControlQmlGlobal::AltMode
ALT_MODE_MIXED = 0  # the plan-wide mode when items differ
ALT_MODE_RELATIVE = 1  # MAV_FRAME_GLOBAL_RELATIVE_ALT: here, relative to the surface (depth negative)
ALT_MODE_ABSOLUTE = 2  # MAV_FRAME_GLOBAL (AMSL)
ALT_MODE_CALC_ABOVE_TERRAIN = 3  # AMSL worked out by QGroundControl from its terrain data, sent in frame 0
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


def mark_qgc_plan(text: str, status: dict) -> str:
    """The draft's approval status as a ``w2w`` member: QGroundControl ignores members it does not know."""
    doc = json.loads(text)
    doc["w2w"] = status
    return json.dumps(doc, indent=1)


def _number(v, where: str) -> float:
    if v is None:
        return math.nan  # QGroundControl writes NaN ("leave as is") as null
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise NotW2W(f"{where}: {v!r} is not a number")
    return float(v)


def read_qgc_plan(text: str) -> list[MissionItem]:
    """The mission items of a ``.plan`` file (QGroundControl's mission version 2)."""
    try:
        doc = json.loads(text)
    except json.JSONDecodeError as exc:
        raise NotW2W(f"not a QGroundControl plan: not JSON ({exc.msg} at line {exc.lineno})") from None
    mission = doc.get("mission") if isinstance(doc, dict) and doc.get("fileType") == "Plan" else None
    if not isinstance(mission, dict) or not isinstance(mission.get("items"), list):
        raise NotW2W("not a QGroundControl plan: no fileType 'Plan' with a mission and its items")
    if mission.get("version") != 2:
        raise NotW2W(f"QGroundControl mission version {mission.get('version')!r}: version 2 is read")
    items = []
    for n, raw in enumerate(mission["items"], 1):
        where = f"item {n}"
        kind = raw.get("type") if isinstance(raw, dict) else None
        if kind == "ComplexItem":
            raise NotW2W(f"{where}: QGroundControl's {raw.get('complexItemType', 'complex')} pattern has no W2W "
                         "command (W2W's patterns are its tracks, circles and spirals)")
        if kind != "SimpleItem":
            raise NotW2W(f"{where}: an item of type {kind!r}, not a SimpleItem")
        if raw.get("AltitudeMode") == ALT_MODE_CALC_ABOVE_TERRAIN:
            raise NotW2W(f"{where}: QGroundControl's altitude 'calculated above terrain' is sent above mean sea "
                         "level (frame 0); W2W's altitude above the seabed is frame 10 (terrain frame)")
        params = raw.get("params")
        if not isinstance(params, list) or len(params) != 7:
            raise NotW2W(f"{where}: params must be 7 numbers")
        p = [_number(v, where) for v in params]
        command, frame = raw.get("command"), raw.get("frame")
        if not all(isinstance(v, int) and not isinstance(v, bool) for v in (command, frame)):
            raise NotW2W(f"{where}: command and frame must be whole numbers")
        items.append(MissionItem(command, frame, (p[0], p[1], p[2], p[3]), p[4], p[5], p[6]))
    return items


def from_qgc_plan(text: str) -> Mission:
    return mission_from_items(read_qgc_plan(text))
