"""QGroundControl ``.plan`` for ArduSub: mission version 2, firmwareType 3, vehicleType 12.

Depth is negative altitude in frame 3 (GLOBAL_RELATIVE_ALT); altitude above the seabed goes
in frame 10 (GLOBAL_TERRAIN_ALT). Circles become LOITER_TURNS at their centre with the radius
signed by direction (positive clockwise); tracks and spirals are sampled waypoints.
"""

from __future__ import annotations

import json

from shared.language import DEFAULT_SPEED_MPS, Mission
from shared.plan import Plan, Waypoint

from .common import z_of

MAV_CMD_NAV_WAYPOINT = 16
MAV_CMD_NAV_LOITER_TURNS = 18
MAV_CMD_DO_CHANGE_SPEED = 178
MAV_FRAME_MISSION = 2
MAV_FRAME_GLOBAL_RELATIVE_ALT = 3
MAV_FRAME_GLOBAL_TERRAIN_ALT = 10
SPEED_TYPE_GROUND = 1
FIRMWARE_ARDUPILOT = 3
VEHICLE_SUBMARINE = 12


def frame_of(w: Waypoint) -> int:
    return MAV_FRAME_GLOBAL_TERRAIN_ALT if w.altitude_m is not None else MAV_FRAME_GLOBAL_RELATIVE_ALT


class _Items:
    def __init__(self) -> None:
        self.items: list[dict] = []
        self.speed = DEFAULT_SPEED_MPS

    def _add(self, command: int, frame: int, params: list) -> None:
        self.items.append({"type": "SimpleItem", "autoContinue": True, "command": command,
                           "doJumpId": len(self.items) + 1, "frame": frame, "params": params})

    def speed_for(self, speed: float) -> None:
        if speed != self.speed:
            self._add(MAV_CMD_DO_CHANGE_SPEED, MAV_FRAME_MISSION, [SPEED_TYPE_GROUND, speed, -1, 0, 0, 0, 0])
            self.speed = speed

    def waypoint(self, w: Waypoint) -> None:
        self.speed_for(w.speed_mps)
        self._add(MAV_CMD_NAV_WAYPOINT, frame_of(w), [0, 0, 0, 0, w.lat, w.lon, z_of(w)])

    def loiter(self, turns: float, radius_m: float, cw: bool, centre: tuple[float, float], w: Waypoint) -> None:
        self.speed_for(w.speed_mps)
        self._add(MAV_CMD_NAV_LOITER_TURNS, frame_of(w),
                  [turns, 0, radius_m if cw else -radius_m, 0, centre[0], centre[1], z_of(w)])


def to_qgc_plan(mission: Mission, plan: Plan) -> str:
    items = _Items()
    by_command: dict[int, list[Waypoint]] = {}
    for w in plan.waypoints:
        by_command.setdefault(w.command, []).append(w)
    for index, c in enumerate(mission.commands):
        points = by_command.get(index, [])
        if not points:
            continue
        if c.kind == "Cr":
            items.waypoint(points[0])  # reach the entry point on the current bearing first
            items.loiter(c.turns, c.radius_m, c.direction == "cw", plan.positions[index], points[0])
        else:
            for w in points:
                items.waypoint(w)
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
            "items": items.items,
        },
        "geoFence": {"version": 2, "circles": [], "polygons": []},
        "rallyPoints": {"version": 2, "points": []},
    }
    return json.dumps(doc, indent=1)
