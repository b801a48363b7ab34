"""A plan as MAVLink mission items for ArduSub: the one encoding the uploader and the ``.plan``
and ``.waypoints`` exports use, and its inverse, items back into W2W commands where they map.

Depth is negative altitude in the relative-altitude frame (relative to home, which ArduSub
sets at the surface); altitude above the seabed uses the terrain frame. Circles become
LOITER_TURNS at their centre (radius positive clockwise), speed changes become DO_CHANGE_SPEED,
tracks and spirals are their sampled waypoints.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import singledispatch

from pyproj import Geod

from shared.errors import W2WError
from shared.language import (DEFAULT_SPEED_MPS, Adjust, Circle, Command, End, Mission, Move, Start, format_number,
                             spec_of)
from shared.plan import Plan, Waypoint

MAV_CMD_NAV_WAYPOINT = 16
MAV_CMD_NAV_LOITER_TURNS = 18
MAV_CMD_DO_CHANGE_SPEED = 178
MAV_FRAME_GLOBAL = 0
MAV_FRAME_MISSION = 2
MAV_FRAME_GLOBAL_RELATIVE_ALT = 3
MAV_FRAME_GLOBAL_TERRAIN_ALT = 10
SPEED_TYPE_GROUND = 1
# A frame and its _INT twin mean the same thing
SAME_FRAME = {0: 0, 5: 0, 3: 3, 6: 3, 10: 10, 11: 10, 2: 2}
COMMAND_NAMES = {MAV_CMD_NAV_WAYPOINT: "NAV_WAYPOINT", MAV_CMD_NAV_LOITER_TURNS: "NAV_LOITER_TURNS",
                 MAV_CMD_DO_CHANGE_SPEED: "DO_CHANGE_SPEED", 17: "NAV_LOITER_UNLIM", 19: "NAV_LOITER_TIME",
                 20: "NAV_RETURN_TO_LAUNCH", 21: "NAV_LAND", 22: "NAV_TAKEOFF", 82: "NAV_SPLINE_WAYPOINT",
                 177: "DO_JUMP", 183: "DO_SET_SERVO", 201: "DO_SET_ROI"}
GEOD = Geod(ellps="WGS84")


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


class _Items:
    """Mission items as they are written, with a speed change wherever the speed changes."""

    def __init__(self) -> None:
        self.items: list[MissionItem] = []
        self.speed = DEFAULT_SPEED_MPS

    def speed_for(self, w: Waypoint) -> None:
        if w.speed_mps != self.speed:
            self.items.append(MissionItem(MAV_CMD_DO_CHANGE_SPEED, MAV_FRAME_MISSION,
                                          (SPEED_TYPE_GROUND, w.speed_mps, -1, 0), 0.0, 0.0, 0.0))
            self.speed = w.speed_mps

    def waypoint(self, w: Waypoint) -> None:
        self.speed_for(w)
        self.items.append(MissionItem(MAV_CMD_NAV_WAYPOINT, frame_of(w), (0, 0, 0, 0), w.lat, w.lon, item_alt(w)))


@singledispatch
def command_items(c: Command, index: int, points: list[Waypoint], plan: Plan, out: _Items) -> None:
    """A command's items, registered per model class where they are not its waypoints flown one by one."""
    for w in points:
        out.waypoint(w)


@command_items.register
def _circle_items(c: Circle, index: int, points: list[Waypoint], plan: Plan, out: _Items) -> None:
    out.waypoint(points[0])  # reach the entry point on the current bearing first
    lat, lon = plan.position_after(index)
    radius = c.radius_m if c.direction == "cw" else -c.radius_m
    out.speed_for(points[0])
    out.items.append(MissionItem(MAV_CMD_NAV_LOITER_TURNS, frame_of(points[0]), (c.turns, 0, radius, 0),
                                 lat, lon, item_alt(points[0])))


def commanded_items(mission: Mission, plan: Plan) -> list[tuple[MissionItem, int]]:
    """The mission items after home, each with the 0-based index of the W2W command it flies
    (what the vehicle service reports progress by)."""
    out = _Items()
    by_command: dict[int, list[Waypoint]] = {}
    for w in plan.waypoints:
        by_command.setdefault(w.command, []).append(w)
    pairs: list[tuple[MissionItem, int]] = []
    for index, c in enumerate(mission.commands):
        points = by_command.get(index, [])
        if points:
            before = len(out.items)
            command_items(c, index, points, plan, out)
            pairs += [(item, index) for item in out.items[before:]]
    return pairs


def mission_items(mission: Mission, plan: Plan) -> list[MissionItem]:
    return [item for item, _ in commanded_items(mission, plan)]


def home_item(plan: Plan) -> MissionItem:
    """Item 0, which ArduPilot replaces with its home position: the mission's start."""
    w = plan.waypoints[0]
    return MissionItem(MAV_CMD_NAV_WAYPOINT, MAV_FRAME_GLOBAL, (0, 0, 0, 0), w.lat, w.lon, 0.0)


# -- items back into commands ----------------------------------------------------------------

# Positions read back within this of where the commands put them; a leg's bearing and distance
# are written with the fewest decimals that keep to half of it.
IMPORT_TOLERANCE_M = 0.02


class NotW2W(W2WError):
    """A mission whose items the W2W language cannot say; the message names the item and why."""


def _name(command: int) -> str:
    return COMMAND_NAMES.get(command, f"MAV_CMD {command}")


def _z(it: MissionItem, where: str) -> tuple[str, float]:
    """(z-mode, z m) of a navigation item: frame 3 is relative to home at the surface, frame 10
    to the seabed; within NONZERO_ALT_M of either is on it."""
    frame = SAME_FRAME.get(it.frame, it.frame)
    if math.isnan(it.alt):
        raise NotW2W(f"{where}: no altitude (NaN: 'keep the current one')")
    if frame == MAV_FRAME_GLOBAL_RELATIVE_ALT:
        if it.alt > NONZERO_ALT_M:
            raise NotW2W(f"{where}: {format_number(it.alt)} m above the surface (frame 3, relative to home)")
        return "d", 0.0 if it.alt >= -NONZERO_ALT_M else round(-it.alt, 3)
    if frame == MAV_FRAME_GLOBAL_TERRAIN_ALT:
        if it.alt < -NONZERO_ALT_M:
            raise NotW2W(f"{where}: {format_number(it.alt)} m is below the seabed (frame 10, above terrain)")
        return "a", 0.0 if it.alt <= NONZERO_ALT_M else round(it.alt, 3)
    if frame == MAV_FRAME_GLOBAL:
        raise NotW2W(f"{where}: an altitude above mean sea level (frame 0) is neither a depth below the surface "
                     "nor an altitude above the seabed")
    raise NotW2W(f"{where}: frame {it.frame} gives no depth or altitude W2W can say")


def _fewest_decimals(value: float, error, tolerance: float) -> float:
    """``value`` rounded to the fewest decimals whose ``error`` stays within ``tolerance``."""
    for decimals in range(0, 10):
        if error(round(value, decimals)) <= tolerance:
            return round(value, decimals)
    return value


def _turn_deg(a: float, b: float) -> float:
    return (b - a + 180.0) % 360.0 - 180.0


def _leg(lat0: float, lon0: float, lat1: float, lon1: float, tolerance_m: float) -> tuple[float, float]:
    """(bearing °, distance m) of the geodesic, rounded to what keeps its end within tolerance."""
    az, _, dist = GEOD.inv(lon0, lat0, lon1, lat1)
    half = tolerance_m / 2
    bearing = _fewest_decimals(az % 360.0, lambda b: abs(math.radians(_turn_deg(az, b))) * dist, half) % 360.0
    return bearing, _fewest_decimals(dist, lambda d: abs(d - dist), half)


def _apart_m(lat0: float, lon0: float, lat1: float, lon1: float) -> float:
    return GEOD.inv(lon0, lat0, lon1, lat1)[2]


@dataclass
class _Reading:
    """Where the planner stands while items are read back: what the next command starts from."""

    lat: float
    lon: float
    bearing_deg: float = 0.0
    z: tuple[str, float] = ("d", 0.0)  # a W2W mission starts at the surface
    speed_mps: float = DEFAULT_SPEED_MPS

    def z_fields(self, new: tuple[str, float]) -> dict:
        return {"z_mode": "n", "z_m": None} if new == self.z else {"z_mode": new[0], "z_m": new[1]}

    def entry_problem(self, it: MissionItem, circle: MissionItem, tolerance_m: float) -> str | None:
        """Why ``it`` is not the entry of this circle around here (None when it is): a W2W circle
        is entered at its radius on the bearing of the leg before it, at the circle's z."""
        az, _, dist = GEOD.inv(self.lon, self.lat, it.lon, it.lat)
        radius = abs(circle.params[2])
        if abs(dist - radius) > tolerance_m:
            return (f"{format_number(round(dist, 2))} m from the centre of the circle that follows, not at its "
                    f"radius {format_number(radius)} m")
        if abs(math.radians(_turn_deg(self.bearing_deg, az))) * radius > tolerance_m:
            return (f"the circle that follows is entered on bearing {format_number(round(az % 360, 1))}° from its "
                    f"centre, the leg before it arrives on {format_number(round(self.bearing_deg, 1))}°")
        return None


def mission_from_items(items: list[MissionItem], item: str = "item",
                       tolerance_m: float = IMPORT_TOLERANCE_M) -> Mission:
    """W2W commands that give back these mission items (the inverse of `mission_items`), or
    NotW2W naming the first item that has no W2W meaning. The first waypoint is the start; a
    waypoint is a move from where the planner stands (a circle's centre after a circle); a
    waypoint at the radius of a following LOITER_TURNS around the planner's position, on the
    current bearing, is that circle's entry; the last waypoint is the end. Tracks and spirals
    come back as the moves they are flown as. ``item`` is what the messages call an item;
    ``tolerance_m`` how far apart two positions may be and still be one (the file's precision)."""
    commands: list[Command] = []
    at: _Reading | None = None
    last_nav = max((k for k, it in enumerate(items) if it.command != MAV_CMD_DO_CHANGE_SPEED), default=-1)
    i = 0

    def where(k: int) -> str:
        return f"{item} {k + 1} ({_name(items[k].command)})"

    while i < len(items):
        it = items[i]
        if it.command == MAV_CMD_DO_CHANGE_SPEED:
            if it.params[1] > 0 and at is not None:  # -1 (or 0) leaves the speed as it is
                at.speed_mps = it.params[1]
            i += 1
            continue
        if it.command not in (MAV_CMD_NAV_WAYPOINT, MAV_CMD_NAV_LOITER_TURNS):
            raise NotW2W(f"{where(i)} has no W2W command")
        if (it.lat == 0 and it.lon == 0) or math.isnan(it.lat) or math.isnan(it.lon):
            raise NotW2W(f"{where(i)}: no position (0, 0 or NaN: 'where the vehicle is' to ArduPilot)")
        if it.command == MAV_CMD_NAV_WAYPOINT and not math.isnan(it.params[0]) and it.params[0] != 0:
            raise NotW2W(f"{where(i)}: a hold of {format_number(it.params[0])} s has no W2W command")
        here = _z(it, where(i))
        if at is None:
            if it.command != MAV_CMD_NAV_WAYPOINT:
                raise NotW2W(f"{where(i)}: a W2W mission starts at a waypoint (its start position)")
            at = _Reading(round(it.lat, 7), round(it.lon, 7))
            commands.append(Start(lat_deg=at.lat, lon_deg=at.lon))
            if here != at.z:
                commands.append(Adjust(z_mode=here[0], z_m=here[1]))
                at.z = here
            i += 1
            continue
        following = items[i + 1] if i + 1 < len(items) else None
        k = i if it.command == MAV_CMD_NAV_LOITER_TURNS else None
        if (k is None and following is not None and following.command == MAV_CMD_NAV_LOITER_TURNS
                and _apart_m(at.lat, at.lon, following.lat, following.lon) <= tolerance_m):
            # a waypoint, then a circle around where the planner stands: the circle's entry,
            # which a W2W circle makes itself
            problem = at.entry_problem(it, following, tolerance_m)
            if problem is None and _z(following, where(i + 1)) != here:
                problem = "the circle that follows is at another depth or altitude"
            if problem is not None:
                raise NotW2W(f"{where(i)}: {problem}; a W2W circle is entered at its radius on the bearing of "
                             "the leg before it")
            k = i + 1
        if k is not None:
            circle = items[k]
            off = _apart_m(at.lat, at.lon, circle.lat, circle.lon)
            if off > tolerance_m:
                raise NotW2W(f"{where(k)}: centred {format_number(round(off, 2))} m from where the vehicle is; a W2W "
                             "circle is centred on the vehicle's position (a waypoint at its centre first)")
            turns, radius = circle.params[0], circle.params[2]
            if not turns > 0 or radius == 0 or math.isnan(radius):
                raise NotW2W(f"{where(k)}: {format_number(turns)} turns of radius {format_number(radius)} m")
            if at.speed_mps != DEFAULT_SPEED_MPS:
                raise NotW2W(f"{where(k)}: at {format_number(at.speed_mps)} m/s; W2W circles are flown at "
                             f"{format_number(DEFAULT_SPEED_MPS)} m/s")
            z = _z(circle, where(k))
            commands.append(Circle(turns=turns, radius_m=abs(radius), direction="cw" if radius > 0 else "ccw",
                                   **at.z_fields(z)))
            at.z = z
            if k == last_nav:  # the mission ends circling: it ends where the circle does, at its entry
                lon, lat, _ = GEOD.fwd(at.lon, at.lat, at.bearing_deg, abs(radius))
                commands.append(End(lat_deg=round(lat, 7), lon_deg=round(lon, 7)))
            i = k + 1
            continue
        last = i == last_nav
        if last and at.speed_mps == DEFAULT_SPEED_MPS and here == at.z:
            commands.append(End(lat_deg=round(it.lat, 7), lon_deg=round(it.lon, 7)))
            break
        if _apart_m(at.lat, at.lon, it.lat, it.lon) <= tolerance_m:
            # the same place, at another z or the same (an adjust makes a waypoint either way,
            # so a repeated waypoint, like a spiral's first at its centre, comes back too)
            commands.append(Adjust(z_mode=here[0], z_m=here[1]))
            at.z = here
        else:
            bearing, dist = _leg(at.lat, at.lon, it.lat, it.lon, tolerance_m)
            commands.append(Move(bearing_deg=bearing, distance_m=dist, speed_mps=at.speed_mps, **at.z_fields(here)))
            at.z, at.bearing_deg = here, bearing
            at.lon, at.lat, _ = GEOD.fwd(at.lon, at.lat, bearing, dist)  # where the planner will be: no error adds up
        if last:  # reached at another speed or z than an end is: the end follows it there
            commands.append(End(lat_deg=round(it.lat, 7), lon_deg=round(it.lon, 7)))
        i += 1
    if at is None:
        raise NotW2W("the mission has no waypoint to start from")
    if not spec_of(commands[-1]).ends:
        raise NotW2W("the mission has no waypoint after its start to end at")
    return Mission(commands=tuple(commands))
