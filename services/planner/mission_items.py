"""A plan as MAVLink mission items for ArduSub: the one encoding both the ``.plan`` export and
the uploader use.

Depth is negative altitude in the relative-altitude frame (relative to home, which ArduSub
sets at the surface); altitude above the seabed uses the terrain frame. Circles become
LOITER_TURNS at their centre (radius positive clockwise), speed changes become DO_CHANGE_SPEED,
tracks and spirals are their sampled waypoints.
"""

from __future__ import annotations

from dataclasses import dataclass

from shared.language import DEFAULT_SPEED_MPS, Mission
from shared.plan import Plan, Waypoint

MAV_CMD_NAV_WAYPOINT = 16
MAV_CMD_NAV_LOITER_TURNS = 18
MAV_CMD_DO_CHANGE_SPEED = 178
MAV_FRAME_GLOBAL = 0
MAV_FRAME_MISSION = 2
MAV_FRAME_GLOBAL_RELATIVE_ALT = 3
MAV_FRAME_GLOBAL_TERRAIN_ALT = 10
SPEED_TYPE_GROUND = 1


@dataclass(frozen=True)
class MissionItem:
    command: int
    frame: int
    params: tuple[float, float, float, float]
    lat: float
    lon: float
    alt: float


# ArduSub keeps a waypoint's altitude in whole centimetres and reads 0 as "keep the current
# depth" (Sub::do_nav_wp), so a waypoint at the surface or on the seabed is sent 1 cm off it:
# the shallowest depth, the lowest altitude it can be told.
NONZERO_ALT_M = 0.01


def z_of(w: Waypoint) -> float:
    """Depth as a negative number, altitude above the seabed positive (what the maps draw)."""
    if w.depth_m is not None:
        return -w.depth_m
    return w.altitude_m if w.altitude_m is not None else 0.0


def item_alt(w: Waypoint) -> float:
    """``z_of`` as the vehicle must be told it: never 0 (the surface is -1 cm)."""
    z = z_of(w)
    if z == 0:
        return NONZERO_ALT_M if w.altitude_m is not None else -NONZERO_ALT_M
    return z


def frame_of(w: Waypoint) -> int:
    return MAV_FRAME_GLOBAL_TERRAIN_ALT if w.altitude_m is not None else MAV_FRAME_GLOBAL_RELATIVE_ALT


def mission_items(mission: Mission, plan: Plan) -> list[MissionItem]:
    items: list[MissionItem] = []
    speed = DEFAULT_SPEED_MPS

    def speed_for(w: Waypoint) -> None:
        nonlocal speed
        if w.speed_mps != speed:
            items.append(MissionItem(MAV_CMD_DO_CHANGE_SPEED, MAV_FRAME_MISSION,
                                     (SPEED_TYPE_GROUND, w.speed_mps, -1, 0), 0.0, 0.0, 0.0))
            speed = w.speed_mps

    def waypoint(w: Waypoint) -> None:
        speed_for(w)
        items.append(MissionItem(MAV_CMD_NAV_WAYPOINT, frame_of(w), (0, 0, 0, 0), w.lat, w.lon, item_alt(w)))

    by_command: dict[int, list[Waypoint]] = {}
    for w in plan.waypoints:
        by_command.setdefault(w.command, []).append(w)
    for index, c in enumerate(mission.commands):
        points = by_command.get(index, [])
        if not points:
            continue
        if c.kind == "Cr":
            waypoint(points[0])  # reach the entry point on the current bearing first
            lat, lon = plan.position_after(index)
            radius = c.radius_m if c.direction == "cw" else -c.radius_m
            speed_for(points[0])
            items.append(MissionItem(MAV_CMD_NAV_LOITER_TURNS, frame_of(points[0]), (c.turns, 0, radius, 0),
                                     lat, lon, item_alt(points[0])))
        else:
            for w in points:
                waypoint(w)
    return items


def home_item(plan: Plan) -> MissionItem:
    """Item 0, which ArduPilot replaces with its home position: the mission's start."""
    w = plan.waypoints[0]
    return MissionItem(MAV_CMD_NAV_WAYPOINT, MAV_FRAME_GLOBAL, (0, 0, 0, 0), w.lat, w.lon, 0.0)
