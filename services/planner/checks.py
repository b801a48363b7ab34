"""Pre-upload checks (§4 of the contract): language rules, vehicle limits, geofence.

Errors block upload, warnings are shown. Each check has a stable code; the message names the
command (1-based, with its tokens) and the offending value.
"""

from __future__ import annotations

from typing import Iterator

from pyproj import Geod

from shared.language import Mission, format_number, spec_of
from shared.language.validate import Issue, Level, issue
from shared.plan import Plan

from .geofence import Geofence
from .geometry import command_paths
from .profile import VehicleProfile

_GEOD = Geod(ellps="WGS84")


def _fmt(v: float) -> str:
    return format_number(round(v, 3))


def _vehicle(mission: Mission, p: VehicleProfile) -> Iterator[Issue]:
    for i, c in enumerate(mission.commands):
        z_mode, z = getattr(c, "z_mode", "n"), getattr(c, "z_m", None)
        if z_mode == "d" and z is not None and z > p.max_depth_m:
            yield issue(Level.ERROR, "VEHICLE_MAX_DEPTH", i, c,
                        f"depth {_fmt(z)} m exceeds the vehicle's maximum depth {_fmt(p.max_depth_m)} m")
        if z_mode == "a" and z is not None and 0 <= z < p.min_altitude_m:
            yield issue(Level.ERROR, "VEHICLE_MIN_ALTITUDE", i, c,
                        f"altitude {_fmt(z)} m is below the vehicle's minimum altitude {_fmt(p.min_altitude_m)} m")
        # checked by field, not by command: whatever command has a speed, a leg, a radius or a
        # spacing is held to the vehicle's limits on it
        speed, leg = getattr(c, "speed_mps", None), getattr(c, "distance_m", None)
        if speed is not None and speed > p.max_speed_mps:
            yield issue(Level.ERROR, "VEHICLE_MAX_SPEED", i, c,
                        f"speed {_fmt(speed)} m/s exceeds the maximum {_fmt(p.max_speed_mps)} m/s")
        if speed is not None and 0 < speed < p.min_speed_mps:
            yield issue(Level.ERROR, "VEHICLE_MIN_SPEED", i, c,
                        f"speed {_fmt(speed)} m/s is below the minimum {_fmt(p.min_speed_mps)} m/s")
        if leg is not None and leg > p.max_leg_m:
            yield issue(Level.ERROR, "VEHICLE_MAX_LEG", i, c,
                        f"leg of {_fmt(leg)} m exceeds the maximum leg {_fmt(p.max_leg_m)} m")
        if 0 < getattr(c, "radius_m", 0.0) < p.min_turn_radius_m:
            yield issue(Level.ERROR, "VEHICLE_TURN_RADIUS", i, c,
                        f"radius {_fmt(c.radius_m)} m is tighter than the minimum turning radius "
                        f"{_fmt(p.min_turn_radius_m)} m")
        if 0 < getattr(c, "spacing_m", 0.0) < 2 * p.min_turn_radius_m:
            yield issue(Level.WARNING, "VEHICLE_TRACK_TURN", i, c,
                        f"spacing {_fmt(c.spacing_m)} m is less than twice the minimum turning radius "
                        f"({_fmt(2 * p.min_turn_radius_m)} m): the vehicle will overshoot each turn")


def _end(mission: Mission, plan: Plan, p: VehicleProfile) -> Iterator[Issue]:
    last = len(mission.commands) - 1
    end = mission.commands[last]
    previous, end_at = (plan.position_after(last - 1), plan.position_after(last)) if last >= 1 else (None, None)
    if not spec_of(end).ends or previous is None or end_at is None:
        return
    (lat0, lon0), (lat1, lon1) = previous, end_at
    before = [w for w in plan.waypoints if w.command < last]
    if before:  # the vehicle leaves from its last waypoint, which after a circle is the exit point
        lat0, lon0 = before[-1].lat, before[-1].lon
    _, _, gap = _GEOD.inv(lon0, lat0, lon1, lat1)
    if gap > p.end_far_m:
        yield issue(Level.WARNING, "END_FAR", last, end,
                    f"the end is {_fmt(gap)} m from the last planned position (more than {_fmt(p.end_far_m)} m)")
    if gap > p.max_leg_m:
        yield issue(Level.ERROR, "VEHICLE_MAX_LEG", last, end,
                    f"transit of {_fmt(gap)} m to the end exceeds the maximum leg {_fmt(p.max_leg_m)} m")


def _endurance(plan: Plan, p: VehicleProfile) -> Iterator[Issue]:
    usable = p.usable_endurance_s
    if plan.stats.duration_s > usable:
        yield issue(Level.ERROR, "VEHICLE_ENDURANCE", None, None,
                    f"estimated duration {_fmt(plan.stats.duration_s / 3600)} h exceeds the endurance "
                    f"{_fmt(p.endurance_s / 3600)} h less {_fmt(p.endurance_reserve * 100)} % reserve "
                    f"({_fmt(usable / 3600)} h)")


def _geofence(mission: Mission, plan: Plan, fence: Geofence) -> Iterator[Issue]:
    """Every command's path (the leg into it and its own legs) must stay inside the area."""
    for index, points in enumerate(command_paths(mission, plan)):
        if not points:
            continue
        out = fence.excursion([w.lat for w in points], [w.lon for w in points])
        if out is not None:
            yield issue(Level.ERROR, "GEOFENCE_OUTSIDE", index, mission.commands[index],
                        f"its path goes {_fmt(out.outside_m)} m outside the operating area "
                        f"(farthest at {out.lat:.6f}, {out.lon:.6f}; {_fmt(out.length_outside_m)} m of it outside)")


def run_checks(mission: Mission, plan: Plan, profile: VehicleProfile,
               geofence: Geofence | None = None) -> list[Issue]:
    """All checks: the plan's language issues first, then vehicle, end, endurance, geofence."""
    found = list(plan.checks)
    found += _vehicle(mission, profile)
    found += _end(mission, plan, profile)
    found += _endurance(plan, profile)
    if geofence is not None:
        found += _geofence(mission, plan, geofence)
    return found
