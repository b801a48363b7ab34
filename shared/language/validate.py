"""Semantic rules of the language itself: value ranges and mission structure.

These need no vehicle and no map, so the translator uses them to refuse what it must not
output and the planner's pre-upload checks include them. Codes are stable: tools and
tests key on them, people read the message.
"""

from __future__ import annotations

from enum import Enum
from typing import Iterator

from pydantic import BaseModel, ConfigDict

from .commands import FIELDS, Command, Mission, spec_of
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


def _range_issues(index: int, command: Command) -> Iterator[Issue]:
    for name in spec_of(command).args:  # in token order
        rule, value = FIELDS[name].range, getattr(command, name)
        if rule is not None and value is not None and not rule[1](value):
            yield issue(Level.ERROR, rule[0], index, command, rule[2].format(v=format_number(value)))
    spacing, extent = getattr(command, "spacing_m", None), getattr(command, "extent_m", None)
    if spacing is not None and extent is not None and 0 < extent < spacing:
        yield issue(Level.ERROR, "RANGE_SPACING_EXTENT", index, command,
                    f"spacing {format_number(spacing)} m is larger than the extent {format_number(extent)} m")


def _structure_issues(commands: tuple[Command, ...]) -> Iterator[Issue]:
    starts = [i for i, c in enumerate(commands) if spec_of(c).starts]
    ends = [i for i, c in enumerate(commands) if spec_of(c).ends]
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
        if spec_of(c).sets_leg:
            seen_leg = True
        elif spec_of(c).needs_leg and not seen_leg:
            yield issue(Level.ERROR, "STRUCTURE_TRACK_WITHOUT_LEG", i, c,
                        "a track needs a preceding move to set its line direction and length")


def validate_mission(mission: Mission) -> list[Issue]:
    """Every language-level error of a mission, in command order, structure last."""
    found: list[Issue] = []
    for i, c in enumerate(mission.commands):
        found.extend(_range_issues(i, c))
    found.extend(_structure_issues(mission.commands))
    return found
