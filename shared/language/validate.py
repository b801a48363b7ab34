"""Semantic rules of the language itself: value ranges and mission structure.

These need no vehicle and no map, so the translator uses them to refuse what it must not
output and the planner's pre-upload checks include them. Codes are stable: tools and
tests key on them, people read the message.
"""

from __future__ import annotations

from enum import Enum
from typing import Callable, Iterator

from pydantic import BaseModel, ConfigDict

from .commands import Command, Mission
from .numbers import format_number
from .tokens import print_command


class Level(str, Enum):
    ERROR = "error"
    WARNING = "warning"


class Issue(BaseModel):
    """One finding about a mission. ``command`` is the 0-based index, or None for the whole."""

    model_config = ConfigDict(frozen=True)

    level: Level
    code: str
    message: str
    command: int | None = None


def describe(index: int, command: Command) -> str:
    return f"command {index + 1} {print_command(command)}"


def issue(level: Level, code: str, index: int | None, command: Command | None, text: str) -> Issue:
    where = describe(index, command) if command is not None and index is not None else "mission"
    return Issue(level=level, code=code, message=f"{where}: {text}", command=index)


# (code, field, predicate that must hold, phrase describing the rule)
_RANGES: tuple[tuple[str, str, Callable[[float], bool], str], ...] = (
    ("RANGE_LATITUDE", "lat_deg", lambda v: -90 <= v <= 90, "latitude {v}° is outside -90..90"),
    ("RANGE_LONGITUDE", "lon_deg", lambda v: -180 <= v <= 180, "longitude {v}° is outside -180..180"),
    ("RANGE_BEARING", "bearing_deg", lambda v: 0 <= v < 360, "bearing {v}° is outside 0..<360"),
    ("RANGE_DISTANCE", "distance_m", lambda v: v > 0, "distance {v} m must be greater than 0"),
    ("RANGE_SPEED", "speed_mps", lambda v: v > 0, "speed {v} m/s must be greater than 0"),
    ("RANGE_SPACING", "spacing_m", lambda v: v > 0, "spacing {v} m must be greater than 0"),
    ("RANGE_EXTENT", "extent_m", lambda v: v > 0, "extent {v} m must be greater than 0"),
    ("RANGE_TURNS", "turns", lambda v: v > 0, "turns {v} must be greater than 0"),
    ("RANGE_RADIUS", "radius_m", lambda v: v > 0, "radius {v} m must be greater than 0"),
    ("RANGE_Z", "z_m", lambda v: v >= 0, "depth/altitude {v} m must not be negative"),
)


def _range_issues(index: int, command: Command) -> Iterator[Issue]:
    for code, field, ok, phrase in _RANGES:
        value = getattr(command, field, None)
        if value is not None and not ok(value):
            yield issue(Level.ERROR, code, index, command, phrase.format(v=format_number(value)))
    spacing, extent = getattr(command, "spacing_m", None), getattr(command, "extent_m", None)
    if spacing is not None and extent is not None and 0 < extent < spacing:
        yield issue(Level.ERROR, "RANGE_SPACING_EXTENT", index, command,
                    f"spacing {format_number(spacing)} m is larger than the extent {format_number(extent)} m")


def _structure_issues(commands: tuple[Command, ...]) -> Iterator[Issue]:
    starts = [i for i, c in enumerate(commands) if c.kind == "S"]
    ends = [i for i, c in enumerate(commands) if c.kind == "E"]
    if not starts:
        yield issue(Level.ERROR, "STRUCTURE_NO_START", None, None, "there is no start [S: …]")
    elif starts[0] != 0:
        yield issue(Level.ERROR, "STRUCTURE_START_NOT_FIRST", starts[0], commands[starts[0]],
                    "the start must be the first command")
    for i in starts[1:]:
        yield issue(Level.ERROR, "STRUCTURE_EXTRA_START", i, commands[i], "a mission has exactly one start")
    if not ends:
        yield issue(Level.ERROR, "STRUCTURE_NO_END", None, None, "there is no end [E: …]")
    elif ends[-1] != len(commands) - 1:
        yield issue(Level.ERROR, "STRUCTURE_END_NOT_LAST", ends[-1], commands[ends[-1]],
                    "the end must be the last command")
    for i in ends[:-1]:
        yield issue(Level.ERROR, "STRUCTURE_EXTRA_END", i, commands[i], "a mission has exactly one end")
    seen_leg = False
    for i, c in enumerate(commands):
        if c.kind == "Mv":
            seen_leg = True
        elif c.kind == "Tr" and not seen_leg:
            yield issue(Level.ERROR, "STRUCTURE_TRACK_WITHOUT_LEG", i, c,
                        "a track needs a preceding move to set its line direction and length")


def validate_mission(mission: Mission) -> list[Issue]:
    """Every language-level error of a mission, in command order, structure last."""
    found: list[Issue] = []
    for i, c in enumerate(mission.commands):
        found.extend(_range_issues(i, c))
    found.extend(_structure_issues(mission.commands))
    return found
