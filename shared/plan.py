"""The shapes a plan is made of: waypoints, statistics, checks. Defined once, used everywhere."""

from __future__ import annotations

from pydantic import BaseModel, ConfigDict, Field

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


class Leg(BaseModel):
    """What one command costs: the path it travels (from the waypoint before it through its
    own), at what speed, how long it takes and when it is done after the start."""

    model_config = ConfigDict(frozen=True)

    command: int
    length_m: float
    speed_mps: float = Field(description="the speed it is flown at (the slowest of its legs)")
    duration_s: float
    eta_s: float = Field(description="time from the start to the end of this command")


class VehicleEnvelope(BaseModel):
    """The vehicle limits a plan was checked against, and how much of its endurance it uses,
    so that a page or tool draws them without reading the vehicle profile itself."""

    model_config = ConfigDict(frozen=True)

    name: str
    max_depth_m: float
    min_altitude_m: float
    min_speed_mps: float
    max_speed_mps: float
    endurance_s: float
    usable_endurance_s: float = Field(description="the endurance less the profile's reserve")
    endurance_used: float = Field(description="the plan's duration as a fraction of the usable endurance")


class AreaRing(BaseModel):
    """One ring of the operating area's polygons: the outline, or a hole in polygon ``polygon``.
    Flat arrays of coordinates, as the Foxglove schema subset allows (no arrays of arrays)."""

    model_config = ConfigDict(frozen=True)

    polygon: int = Field(ge=0)
    hole: bool = False
    lat: tuple[float, ...]
    lon: tuple[float, ...]


class Plan(BaseModel):
    """A planned mission. ``positions`` holds the planner's position after each command that
    could be placed, in command order (`position_after` looks one up). ``legs``, ``vehicle``,
    ``area`` and ``home`` are for drawing; plans saved before they existed read back without them."""

    model_config = ConfigDict(frozen=True)

    tokens: str
    waypoints: tuple[Waypoint, ...]
    positions: tuple[Position, ...]
    stats: PlanStats
    checks: tuple[Issue, ...] = ()
    legs: tuple[Leg, ...] = ()
    vehicle: VehicleEnvelope | None = None
    area: tuple[AreaRing, ...] = Field(default=(), description="the operating area (geofence) checked against")
    home: Position | None = Field(default=None, description="where the vehicle is launched and recovered: the start")

    def position_after(self, command: int) -> tuple[float, float] | None:
        """(lat, lon) after that command, or None where it could not be placed."""
        for p in self.positions:
            if p.command == command:
                return p.lat, p.lon
        return None

    @property
    def has_errors(self) -> bool:
        return any(c.level == "error" for c in self.checks)
