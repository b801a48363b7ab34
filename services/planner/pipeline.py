"""Tokens in, checked plan out: the one function every caller of the planner uses."""

from __future__ import annotations

from shared.language import Mission, parse_mission
from shared.plan import Plan

from .checks import run_checks
from .geofence import Geofence
from .geometry import plan_mission
from .profile import VehicleProfile, load_profile


def plan_and_check(mission: Mission | str, profile: VehicleProfile | None = None,
                   geofence: Geofence | None = None) -> Plan:
    """Plan a mission (or its token string) and attach every check. Raises ParseError on bad tokens."""
    if isinstance(mission, str):
        mission = parse_mission(mission)
    plan = plan_mission(mission)
    checks = run_checks(mission, plan, profile or load_profile(), geofence)
    return plan.model_copy(update={"checks": tuple(checks)})
