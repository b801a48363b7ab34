"""The W2W mission language: typed commands, the canonical token form, semantic validation."""

from .commands import (
    COMMANDS,
    DEFAULT_SPEED_MPS,
    FIELDS,
    Adjust,
    Circle,
    Command,
    CommandSpec,
    End,
    FieldSpec,
    Mission,
    Move,
    Spiral,
    Start,
    Track,
    spec_of,
)
from .errors import NumberFormatError, ParseError, W2WError, first_problem
from .numbers import format_number, round_converted
from .tokens import parse_mission, print_command, print_mission
from .validate import Issue, Level, validate_mission

__all__ = [
    "COMMANDS", "DEFAULT_SPEED_MPS", "FIELDS", "Adjust", "Circle", "Command", "CommandSpec", "End", "FieldSpec", "Issue", "Level", "Mission",
    "Move", "NumberFormatError", "ParseError", "Spiral", "Start", "Track", "W2WError",
    "first_problem", "format_number", "parse_mission", "print_command", "print_mission", "round_converted",
    "spec_of", "validate_mission",
]
