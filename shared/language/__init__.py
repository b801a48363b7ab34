"""The W2W mission language: typed commands, the canonical token form, semantic validation."""

from .commands import (
    DEFAULT_SPEED_MPS,
    Adjust,
    Circle,
    Command,
    End,
    Mission,
    Move,
    Spiral,
    Start,
    Track,
)
from .errors import NumberFormatError, ParseError, W2WError, first_problem
from .numbers import format_number, round_converted
from .tokens import parse_mission, print_command, print_mission
from .validate import Issue, Level, validate_mission

__all__ = [
    "DEFAULT_SPEED_MPS", "Adjust", "Circle", "Command", "End", "Issue", "Level", "Mission",
    "Move", "NumberFormatError", "ParseError", "Spiral", "Start", "Track", "W2WError",
    "first_problem", "format_number", "parse_mission", "print_command", "print_mission", "round_converted",
    "validate_mission",
]
