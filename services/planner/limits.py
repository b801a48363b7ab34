"""How big a mission is, worked out in closed form before any waypoint is made, and the limits
that keep planning bounded.

The geometry samples arcs finely (chords within 0.5 m) and lays track lines one by one, so the
work of planning grows with the numbers in the tokens: a track spaced 1e-300 m apart, or a
spiral of radius 1e300 m, would never finish. Everything here is arithmetic on the command's
own values (no geodesy, no loops over waypoints), so sizing any mission costs microseconds, and
the planner only starts placing waypoints once it knows how many there will be.

Counts are computed in floating point and compared before they become integers: a count can be
1e302 or infinite, and ``math.ceil`` of that would raise instead of saying "too many".
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import singledispatch

from shared.language import (DEFAULT_SPEED_MPS, Adjust, Circle, Command, End, Mission, Move, Spiral, Start, Track,
                             format_number, spec_of)
from shared.language.validate import Issue, Level, issue

DEFAULT_MAX_WAYPOINTS = 20_000
# Above this radius a chord's sagitta bound (0.5 m) is below what a double can tell from 1 in
# ``1 - allowed / radius``: the arc step would round to zero. Every radius limit stays far below.
RADIUS_CEILING_M = 1e6


@dataclass(frozen=True)
class PlanLimits:
    """What the planner agrees to place. The hard caps hold for any vehicle; `from_profile`
    tightens them with the vehicle's own limits."""

    max_waypoints: int = DEFAULT_MAX_WAYPOINTS
    max_turns: float = 1_000.0
    max_radius_m: float = 100_000.0
    # half the Earth's circumference: any further is shorter the other way round
    max_distance_m: float = 20_000_000.0
    max_spacing_m: float = 100_000.0
    max_extent_m: float = 100_000.0
    # slower than this a leg's duration can overflow to infinity (5e-324 m/s); no vehicle creeps so
    min_speed_mps: float = 0.01
    # no water is deeper (Challenger Deep is about 10.9 km), nor a seabed further below a vehicle
    max_z_m: float = 11_000.0

    def __post_init__(self) -> None:
        if not 1 <= self.max_waypoints <= 10_000_000:
            raise ValueError(f"max_waypoints must be 1..10,000,000, not {self.max_waypoints}")
        if not 0 < self.max_radius_m <= RADIUS_CEILING_M:
            raise ValueError(f"max_radius_m must be in (0, {RADIUS_CEILING_M:g}] m, not {self.max_radius_m}")
        for name in ("max_turns", "max_distance_m", "max_spacing_m", "max_extent_m", "min_speed_mps", "max_z_m"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0):
                raise ValueError(f"{name} must be a finite number above 0, not {value}")

    @classmethod
    def from_profile(cls, profile, max_waypoints: int = DEFAULT_MAX_WAYPOINTS) -> "PlanLimits":
        """Hard caps tightened by the vehicle: a circle or spiral is entered from its centre and
        a track's step between lines is a leg, so neither may be longer than its longest leg."""
        hard = cls(max_waypoints=max_waypoints)
        return cls(max_waypoints=max_waypoints, max_turns=hard.max_turns,
                   max_radius_m=min(hard.max_radius_m, profile.max_leg_m), max_distance_m=hard.max_distance_m,
                   max_spacing_m=min(hard.max_spacing_m, profile.max_leg_m), max_extent_m=hard.max_extent_m,
                   min_speed_mps=hard.min_speed_mps, max_z_m=hard.max_z_m)


@dataclass(frozen=True)
class Size:
    """One command's or the mission's size: waypoints (an upper bound for spirals), path length
    and duration at the planned speeds. Floats, so that an absurd count stays representable."""

    waypoints: float = 0.0
    path_length_m: float = 0.0
    duration_s: float = 0.0

    def __add__(self, other: "Size") -> "Size":
        return Size(self.waypoints + other.waypoints, self.path_length_m + other.path_length_m,
                    self.duration_s + other.duration_s)


def _arc_steps(turns: float, radius_m: float) -> float:
    from .geometry import max_step_rad

    return math.ceil(min(turns * 2 * math.pi / max_step_rad(radius_m), 1e300))


def _spiral_steps(turns: float, radius_m: float) -> float:
    """An upper bound, in closed form, of the steps `geometry._spiral` takes.

    A step at angle phi is ``max_step_rad`` of the radius reached a little further on,
    rho <= R (phi + pi/4) / T, and it never exceeds pi/4. As 2 acos(1 - x) >= 2 sqrt(2x), each step is
    at least g(phi) = min(2 sqrt(2 a T / (R (phi + pi/4))), pi/4); steps shrink as phi grows, so
    each one spans at least 1 of the integral of 1/g, and the count is at most 1 + that
    integral (plus one for rounding), which is piecewise elementary: 4/pi up to where the arc bound takes over, then
    sqrt(R (phi + c) / (8 a T)) whose integral is a 3/2 power."""
    from .geometry import MAX_CHORD_DEVIATION_M, _MIN_STEPS_PER_TURN, _SAGITTA_MARGIN

    a = MAX_CHORD_DEVIATION_M * _SAGITTA_MARGIN
    total = turns * 2 * math.pi
    coarse = 2 * math.pi / _MIN_STEPS_PER_TURN
    c = coarse  # the reach is taken one coarse step ahead
    if radius_m <= a:
        return _arc_steps(turns, radius_m) + 1.0  # every step is the coarse one
    k = math.sqrt(radius_m / (8 * a * total))  # 1/g = k sqrt(phi + c) where the arc bound holds
    if not math.isfinite(k):  # turns so few that the total angle underflows: one step
        return _arc_steps(turns, radius_m) + 1.0
    q = 1 / (coarse * k)
    cross = max(0.0, min(total, q * q - c))  # where k sqrt(phi + c) = 1/coarse (q * q: inf, not OverflowError)
    integral = cross / coarse + (2 / 3) * k * ((total + c) ** 1.5 - (cross + c) ** 1.5)
    # one more for the float sum of the steps, which can fall just short of the total angle
    return min(math.floor(min(integral, 1e300)) + 2.0, _arc_steps(turns, radius_m) + 1.0)


@singledispatch
def command_size(command: Command, last_leg_m: float | None) -> Size:
    """Closed-form size of one command as `geometry` would place it, registered per model
    class. ``last_leg_m`` is the length of the last move placed before it (what a track's
    lines repeat), or None."""
    raise NotImplementedError(f"the planner has no size for {command.kind}: register one with @command_size.register")


@command_size.register(Start)
@command_size.register(End)
@command_size.register(Adjust)
def _one_waypoint(command: Start | End | Adjust, last_leg_m: float | None) -> Size:
    return Size(1.0)


@command_size.register
def _move_size(command: Move, last_leg_m: float | None) -> Size:
    return Size(1.0, command.distance_m, command.distance_m / command.speed_mps)


@command_size.register
def _circle_size(command: Circle, last_leg_m: float | None) -> Size:
    # the vehicle goes out from the centre to the circle, then round it
    path = command.radius_m + 2 * math.pi * command.radius_m * command.turns
    return Size(_arc_steps(command.turns, command.radius_m) + 1.0, path, path / DEFAULT_SPEED_MPS)


@command_size.register
def _spiral_size(command: Spiral, last_leg_m: float | None) -> Size:
    # the length of an Archimedean spiral is at most its mean circumference times the turns
    # plus its radius
    path = math.pi * command.radius_m * command.turns + command.radius_m
    return Size(_spiral_steps(command.turns, command.radius_m) + 1.0, path, path / DEFAULT_SPEED_MPS)


@command_size.register
def _track_size(command: Track, last_leg_m: float | None) -> Size:
    if last_leg_m is None:
        return Size()
    lines = math.floor(min(command.extent_m / command.spacing_m + 0.5, 1e300))
    path = lines * (command.spacing_m + last_leg_m)
    return Size(2.0 * lines, path, path / DEFAULT_SPEED_MPS)


def count_text(n: float) -> str:
    """A waypoint count as people read it, however large."""
    return f"{n:,.0f}" if n < 1e15 else f"{n:.3g}"


def _value_issues(index: int, c, limits: PlanLimits) -> list[Issue]:
    checks = (("turns", limits.max_turns, "", "turns", "LIMIT_TURNS"),
              ("radius_m", limits.max_radius_m, " m", "radius", "LIMIT_RADIUS"),
              ("distance_m", limits.max_distance_m, " m", "distance", "LIMIT_DISTANCE"),
              ("spacing_m", limits.max_spacing_m, " m", "spacing", "LIMIT_SPACING"),
              ("extent_m", limits.max_extent_m, " m", "extent", "LIMIT_EXTENT"),
              ("z_m", limits.max_z_m, " m", "depth/altitude", "LIMIT_Z"))
    out = []
    for field, cap, unit, word, code in checks:
        value = getattr(c, field, None)
        if value is not None and value > cap:
            out.append(issue(Level.ERROR, code, index, c,
                             f"{word} {format_number(value)}{unit} is more than the planner's limit "
                             f"{format_number(cap)}{unit}: the command is not placed"))
    speed = getattr(c, "speed_mps", None)
    if speed is not None and 0 < speed < limits.min_speed_mps:  # 0 and below are RANGE_SPEED already
        out.append(issue(Level.ERROR, "LIMIT_SPEED", index, c,
                         f"speed {format_number(speed)} m/s is below the planner's limit "
                         f"{format_number(limits.min_speed_mps)} m/s: the command is not placed"))
    return out


def mission_size(mission: Mission, skip: set[int] = frozenset()) -> tuple[Size, list[Size]]:
    """The size of each command and of the whole mission; commands in ``skip`` are not placed."""
    sizes: list[Size] = []
    last_leg_m: float | None = None
    for i, c in enumerate(mission.commands):
        if i in skip:
            sizes.append(Size())
            continue
        sizes.append(command_size(c, last_leg_m))
        if spec_of(c).sets_leg:
            last_leg_m = c.distance_m
    total = Size()
    for s in sizes:
        total = total + s
    return total, sizes


def limit_issues(mission: Mission, limits: PlanLimits, unplaceable: set[int]) -> tuple[list[Issue], bool]:
    """The ``LIMIT_*`` errors of a mission, and whether it is too big to place at all.

    A value beyond its limit keeps only its own command off the map; a mission whose waypoints
    would exceed ``max_waypoints`` is refused as a whole (placing part of it would show a
    mission that is not the one written)."""
    found: list[Issue] = []
    for i, c in enumerate(mission.commands):
        if i not in unplaceable:
            found += _value_issues(i, c, limits)
    skip = set(unplaceable) | {x.command for x in found}
    total, sizes = mission_size(mission, skip)
    if total.waypoints <= limits.max_waypoints:
        return found, False
    biggest = max(range(len(sizes)), key=lambda i: sizes[i].waypoints)
    found.append(issue(Level.ERROR, "LIMIT_WAYPOINTS", biggest, mission.commands[biggest],
                       f"needs {count_text(sizes[biggest].waypoints)} waypoints, the whole mission "
                       f"{count_text(total.waypoints)}, more than the limit of {count_text(limits.max_waypoints)}: "
                       f"nothing is placed (path about {_length_text(total.path_length_m)}, "
                       f"{_duration_text(total.duration_s)})"))
    return found, True


def _length_text(m: float) -> str:
    return f"{m / 1000:,.1f} km" if m < 1e15 else f"{m:.3g} m"


def _duration_text(s: float) -> str:
    return f"{s / 3600:,.1f} h" if s < 1e15 else f"{s:.3g} s"
