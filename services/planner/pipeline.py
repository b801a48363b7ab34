"""Tokens in, checked plan out: the one function every caller of the planner uses."""

from __future__ import annotations

from shared.language import Mission, parse_mission
from shared.plan import Plan

from .checks import run_checks
from .geofence import Geofence
from .geometry import plan_mission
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
    return plan.model_copy(update={"checks": tuple(checks)})
