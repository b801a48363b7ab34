"""The shapes a plan is made of: waypoints, statistics, checks. Defined once, used everywhere."""

from __future__ import annotations

from pydantic import BaseModel, ConfigDict

from shared.language.validate import Issue


class Waypoint(BaseModel):
    """One point of the planned path; ``command`` is the 0-based index of the command it came from."""

    model_config = ConfigDict(frozen=True)

    lat: float
    lon: float
    depth_m: float | None = None
    altitude_m: float | None = None
    speed_mps: float
    command: int


class BoundingBox(BaseModel):
    model_config = ConfigDict(frozen=True)

    min_lat: float
    min_lon: float
    max_lat: float
    max_lon: float


class PlanStats(BaseModel):
    model_config = ConfigDict(frozen=True)

    waypoint_count: int
    path_length_m: float
    duration_s: float
    depth_range_m: tuple[float, float] | None = None
    altitude_range_m: tuple[float, float] | None = None
    bbox: BoundingBox | None = None


class Position(BaseModel):
    """Where the planner stands after a command: for a circle or spiral, its centre."""

    model_config = ConfigDict(frozen=True)

    command: int
    lat: float
    lon: float


class Plan(BaseModel):
    """A planned mission. ``positions`` holds the planner's position after each command that
    could be placed, in command order (`position_after` looks one up)."""

    model_config = ConfigDict(frozen=True)

    tokens: str
    waypoints: tuple[Waypoint, ...]
    positions: tuple[Position, ...]
    stats: PlanStats
    checks: tuple[Issue, ...] = ()

    def position_after(self, command: int) -> tuple[float, float] | None:
        """(lat, lon) after that command, or None where it could not be placed."""
        for p in self.positions:
            if p.command == command:
                return p.lat, p.lon
        return None

    @property
    def has_errors(self) -> bool:
        return any(c.level == "error" for c in self.checks)
