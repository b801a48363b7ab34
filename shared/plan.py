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


class Plan(BaseModel):
    """A planned mission. ``positions[i]`` is the planner's position after command i (the
    centre for circles and spirals), or None where the command could not be placed."""

    model_config = ConfigDict(frozen=True)

    tokens: str
    waypoints: tuple[Waypoint, ...]
    positions: tuple[tuple[float, float] | None, ...]
    stats: PlanStats
    checks: tuple[Issue, ...] = ()

    @property
    def has_errors(self) -> bool:
        return any(c.level == "error" for c in self.checks)
