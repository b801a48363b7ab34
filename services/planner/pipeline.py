"""Tokens in, checked plan out: the one function every caller of the planner uses."""

from __future__ import annotations

from shared.language import Mission, parse_mission
from shared.plan import AreaRing, Plan

from .checks import run_checks
from .geofence import Geofence
from .geometry import plan_legs, plan_mission
from .limits import PlanLimits
from .profile import VehicleProfile, load_profile


def plan_and_check(mission: Mission | str, profile: VehicleProfile | None = None,
                   geofence: Geofence | None = None, limits: PlanLimits | None = None) -> Plan:
    """Plan a mission (or its token string) and attach every check. Raises ParseError on bad
    tokens. ``limits`` defaults to the hard caps tightened by the profile (`limits.py`)."""
    if isinstance(mission, str):
        mission = parse_mission(mission)
    profile = profile or load_profile()
    plan = plan_mission(mission, limits or PlanLimits.from_profile(profile))
    checks = run_checks(mission, plan, profile, geofence)
    return plan.model_copy(update={"checks": tuple(checks), **drawing(plan, profile, geofence)})


def drawing(plan: Plan, profile: VehicleProfile, geofence: Geofence | None) -> dict:
    """What a map or profile needs beside the waypoints: per-command legs and times, the vehicle's
    limits and endurance use, the operating area and the home point (the start)."""
    start = plan.positions[0] if plan.positions and plan.positions[0].command == 0 else None
    area = tuple(AreaRing(polygon=n, hole=k > 0, lat=tuple(float(y) for _, y in ring), lon=tuple(float(x) for x, _ in ring))
                 for n, poly in enumerate(geofence.polygons if geofence is not None else ()) for k, ring in enumerate(poly))
    return {"legs": plan_legs(plan), "vehicle": profile.envelope(plan.stats.duration_s), "area": area, "home": start}
