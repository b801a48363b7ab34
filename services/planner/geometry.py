"""Commands to waypoints on the WGS-84 ellipsoid, per §3 of the language contract.

Every position is found with forward geodesics (pyproj ``Geod``); there is no flat-earth
shortcut anywhere, so long legs and high latitudes stay right.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import singledispatch

import numpy as np
from pyproj import Geod

from shared.language import (DEFAULT_SPEED_MPS, Adjust, Circle, Command, End, Mission, Move, Spiral, Start, Track,
                             print_mission, spec_of, validate_mission)
from shared.language.validate import Issue
from shared.plan import BoundingBox, Leg, Plan, PlanStats, Position, Waypoint

from .limits import PlanLimits, limit_issues

GEOD = Geod(ellps="WGS84")
MAX_CHORD_DEVIATION_M = 0.5
# Keep a little margin under the 0.5 m bound: the sagitta formula is exact on a plane circle,
# a geodesic circle of a few hundred metres differs from it by far less than this.
_SAGITTA_MARGIN = 0.95
_MIN_STEPS_PER_TURN = 8


def max_step_rad(radius_m: float) -> float:
    """Largest angle between samples of an arc of this radius that keeps chords within bound."""
    allowed = MAX_CHORD_DEVIATION_M * _SAGITTA_MARGIN
    if radius_m <= allowed:
        return 2 * math.pi / _MIN_STEPS_PER_TURN
    return min(2 * math.acos(1 - allowed / radius_m), 2 * math.pi / _MIN_STEPS_PER_TURN)


@dataclass
class _State:
    lat: float | None = None
    lon: float | None = None
    bearing_deg: float = 0.0
    last_leg_m: float | None = None
    z_mode: str = "d"
    z_m: float = 0.0
    waypoints: list[Waypoint] = field(default_factory=list)

    def apply_z(self, command) -> None:
        if getattr(command, "z_mode", "n") != "n":
            self.z_mode, self.z_m = command.z_mode, command.z_m

    def add(self, lats, lons, speed_mps: float, index: int) -> None:
        depth = self.z_m if self.z_mode == "d" else None
        alt = self.z_m if self.z_mode == "a" else None
        for lat, lon in zip(np.atleast_1d(lats), np.atleast_1d(lons)):
            self.waypoints.append(Waypoint(lat=float(lat), lon=float(lon), depth_m=depth,
                                           altitude_m=alt, speed_mps=speed_mps, command=index))


def _forward(lat: float, lon: float, az_deg, dist_m):
    az = np.asarray(az_deg, dtype=float)
    dist = np.broadcast_to(np.asarray(dist_m, dtype=float), az.shape)
    lons, lats, _ = GEOD.fwd(np.full(az.shape, lon), np.full(az.shape, lat), az, dist)
    return lats, lons


@singledispatch
def place(c: Command, state: _State, index: int) -> None:
    """Each command's geometry step, registered per model class: where it puts the vehicle and
    which waypoints it adds. Called only once a start has placed the vehicle."""
    raise NotImplementedError(f"the planner has no geometry for {c.kind}: register one with @place.register")


@place.register
def _start(c: Start, state: _State, index: int) -> None:
    state.lat, state.lon = c.lat_deg, c.lon_deg
    state.z_mode, state.z_m = "d", 0.0
    state.add(c.lat_deg, c.lon_deg, DEFAULT_SPEED_MPS, index)


@place.register
def _end(c: End, state: _State, index: int) -> None:
    state.lat, state.lon = c.lat_deg, c.lon_deg
    state.add(c.lat_deg, c.lon_deg, DEFAULT_SPEED_MPS, index)


@place.register
def _move(c: Move, state: _State, index: int) -> None:
    state.apply_z(c)
    lats, lons = _forward(state.lat, state.lon, [c.bearing_deg], c.distance_m)
    state.lat, state.lon = float(lats[0]), float(lons[0])
    state.bearing_deg, state.last_leg_m = c.bearing_deg % 360.0, c.distance_m
    state.add(lats, lons, c.speed_mps, index)


@place.register
def _adjust(c: Adjust, state: _State, index: int) -> None:
    state.apply_z(c)
    state.add(state.lat, state.lon, DEFAULT_SPEED_MPS, index)


@place.register
def _circle(c: Circle, state: _State, index: int) -> None:
    state.apply_z(c)
    steps = max(1, math.ceil(c.turns * 2 * math.pi / max_step_rad(c.radius_m)))
    sign = 1.0 if c.direction == "cw" else -1.0
    az = state.bearing_deg + sign * np.linspace(0.0, 360.0 * c.turns, steps + 1)
    lats, lons = _forward(state.lat, state.lon, az, c.radius_m)
    state.add(lats, lons, DEFAULT_SPEED_MPS, index)


@place.register
def _spiral(c: Spiral, state: _State, index: int) -> None:
    state.apply_z(c)
    total = 2 * math.pi * c.turns
    phis = [0.0]
    while phis[-1] < total:
        # The arc is flattest at its outer end, so size each step by the radius it reaches.
        reach = c.radius_m * min(phis[-1] + 2 * math.pi / _MIN_STEPS_PER_TURN, total) / total
        phis.append(min(total, phis[-1] + max_step_rad(reach)))
    phi = np.array(phis)
    sign = 1.0 if c.direction == "cw" else -1.0
    lats, lons = _forward(state.lat, state.lon, state.bearing_deg + sign * np.degrees(phi),
                          c.radius_m * phi / total)
    state.add(lats, lons, DEFAULT_SPEED_MPS, index)


@place.register
def _track(c: Track, state: _State, index: int) -> None:
    if state.last_leg_m is None:
        return
    state.apply_z(c)
    lines = math.floor(c.extent_m / c.spacing_m + 0.5)
    shift_az = state.bearing_deg + (-90.0 if c.side == "left" else 90.0)
    line_az = state.bearing_deg
    lat, lon = state.lat, state.lon
    points: list[tuple[float, float]] = []
    # Each line starts where the last one ended, so this walk is sequential; pyproj's scalar
    # call costs about 1 µs against 40 µs for a one-element array, which keeps a track at the
    # waypoint limit well inside the planner's time budget.
    for _ in range(lines):
        lon, lat, _ = GEOD.fwd(lon, lat, shift_az, c.spacing_m)
        points.append((lat, lon))
        line_az = (line_az + 180.0) % 360.0
        lon, lat, _ = GEOD.fwd(lon, lat, line_az, state.last_leg_m)
        points.append((lat, lon))
    if points:
        lats, lons = zip(*points)
        state.add(lats, lons, DEFAULT_SPEED_MPS, index)
    state.lat, state.lon, state.bearing_deg = float(lat), float(lon), line_az


def _step(state: _State, c: Command, index: int) -> None:
    if state.lat is None and not spec_of(c).starts:
        return  # nothing can be placed before a valid start; the checks say why
    place(c, state, index)


def _segments(waypoints) -> tuple[np.ndarray, np.ndarray]:
    """Length (geodesic, m) and duration (s) of each leg between consecutive waypoints; a leg
    is flown at its end waypoint's speed, and a change of depth within one z-mode lengthens it."""
    if len(waypoints) < 2:
        return np.zeros(0), np.zeros(0)
    lats = np.array([w.lat for w in waypoints])
    lons = np.array([w.lon for w in waypoints])
    _, _, seg = GEOD.inv(lons[:-1], lats[:-1], lons[1:], lats[1:])
    seg = np.atleast_1d(seg)
    z = np.array([w.depth_m if w.depth_m is not None else w.altitude_m for w in waypoints], dtype=float)
    same_mode = np.array([(a.depth_m is None) == (b.depth_m is None)
                          for a, b in zip(waypoints[:-1], waypoints[1:])], dtype=bool)
    dz = np.where(same_mode, np.abs(np.diff(z)), 0.0)
    speeds = np.array([w.speed_mps for w in waypoints[1:]])
    with np.errstate(divide="ignore", invalid="ignore"):
        durations = np.where(speeds > 0, np.hypot(seg, dz) / speeds, 0.0)
    return seg, durations


def _stats(waypoints: list[Waypoint]) -> PlanStats:
    if not waypoints:
        return PlanStats(waypoint_count=0, path_length_m=0.0, duration_s=0.0)
    lats = np.array([w.lat for w in waypoints])
    lons = np.array([w.lon for w in waypoints])
    seg, durations = _segments(waypoints)
    depths = [w.depth_m for w in waypoints if w.depth_m is not None]
    alts = [w.altitude_m for w in waypoints if w.altitude_m is not None]
    return PlanStats(
        waypoint_count=len(waypoints),
        path_length_m=float(seg.sum()),
        duration_s=float(durations.sum()),
        depth_range_m=(min(depths), max(depths)) if depths else None,
        altitude_range_m=(min(alts), max(alts)) if alts else None,
        bbox=BoundingBox(min_lat=float(lats.min()), min_lon=float(lons.min()),
                         max_lat=float(lats.max()), max_lon=float(lons.max())),
    )


def plan_mission(mission: Mission, limits: PlanLimits | None = None) -> Plan:
    """Waypoints and statistics for a mission. Commands with language errors are not placed
    (their errors are in ``checks``); everything that can be placed is.

    Before any waypoint is made the mission's size is worked out in closed form
    (`limits.py`): a command beyond the limits is not placed, and a mission that would need
    more waypoints than the limit places nothing. Either way a ``LIMIT_*`` error says why, so
    the work done here is bounded by ``limits.max_waypoints`` whatever the numbers are."""
    limits = limits or PlanLimits()
    issues: list[Issue] = validate_mission(mission)
    unplaceable = {i.command for i in issues if i.code.startswith("RANGE_") and i.command is not None}
    found, refuse_all = limit_issues(mission, limits, unplaceable)
    issues += found
    unplaceable |= {i.command for i in found if i.command is not None}
    if refuse_all:
        return Plan(tokens=print_mission(mission), waypoints=(), positions=(), stats=_stats([]), checks=tuple(issues))
    state = _State()
    positions: list[Position] = []
    for index, command in enumerate(mission.commands):
        if index in unplaceable:
            if spec_of(command).starts:
                state.lat = state.lon = None
        else:
            _step(state, command, index)
        if state.lat is not None:
            positions.append(Position(command=index, lat=state.lat, lon=state.lon))
    return Plan(tokens=print_mission(mission), waypoints=tuple(state.waypoints),
                positions=tuple(positions), stats=_stats(state.waypoints), checks=tuple(issues))


def plan_legs(plan: Plan) -> tuple[Leg, ...]:
    """Per placed command: the length and duration of its path (the leg into it and its own
    legs, as `_stats` counts them, so the legs add up to the plan's totals), its speed and the
    time from the start at which it is done."""
    seg, durations = _segments(plan.waypoints)
    per: dict[int, list[float]] = {}
    # leg n runs from waypoint n to n+1 and belongs to the command of its end waypoint
    for n, w in enumerate(plan.waypoints[1:]):
        acc = per.setdefault(w.command, [0.0, 0.0, math.inf])
        acc[0] += float(seg[n])
        acc[1] += float(durations[n])
        acc[2] = min(acc[2], w.speed_mps)
    legs, eta = [], 0.0
    for command in dict.fromkeys(w.command for w in plan.waypoints):  # placed commands, in order
        length, duration, speed = per.get(command, [0.0, 0.0, math.inf])
        eta += duration
        if speed == math.inf:  # a command with no leg of its own (the start): its waypoint's speed
            speed = next(w.speed_mps for w in plan.waypoints if w.command == command)
        legs.append(Leg(command=command, length_m=length, speed_mps=speed, duration_s=duration, eta_s=eta))
    return tuple(legs)


def command_paths(mission: Mission, plan: Plan) -> list[list[Waypoint]]:
    """For each command, the waypoint it starts from (the previous one) and its own waypoints,
    so that a map drawing one command's layer draws the leg it travels."""
    own: list[list[Waypoint]] = [[] for _ in mission.commands]
    for w in plan.waypoints:
        own[w.command].append(w)
    paths: list[list[Waypoint]] = []
    previous: Waypoint | None = None
    for points in own:
        lead = [previous] if previous is not None and points else []
        paths.append(lead + points)
        if points:
            previous = points[-1]
    return paths
