"""The W2W commands and the mission, as pydantic models, and the command registry.

The models hold what the token form can say (types, enumerations, the z-mode/z pairing);
whether the values make a sensible mission (ranges, structure) is `validate`'s job, so a
mission with, say, latitude 95 can still be parsed, shown and reported on.

`COMMANDS` is the one registry: each command's symbol, its fields in token order (each field's
kind, unit, range and the translator's role words are in `FIELDS`), its place in a mission's
structure and how the page draws it. The parser, printer, validator, planner (which registers a
geometry step and a closed-form size per model class), the exports, the compact target and the
page's legend all read it; `tests/test_command_registry.py` walks every command through them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Annotated, Callable, Literal, Self, Union

from pydantic import BaseModel, ConfigDict, Field, model_validator

ZMode = Literal["d", "a", "n"]
Side = Literal["left", "right"]
Direction = Literal["cw", "ccw"]

DEFAULT_SPEED_MPS = 1.0


def _finite(value: float, name: str) -> float:
    if not math.isfinite(value):
        raise ValueError(f"{name} must be a finite number, got {value!r}")
    return value


class _Command(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid")

    @model_validator(mode="after")
    def _all_finite(self) -> Self:
        for name, value in self:
            if isinstance(value, float):
                _finite(value, name)
        return self


class _WithZ(_Command):
    """A command that may change depth or altitude from itself on."""

    z_mode: ZMode = "n"
    z_m: float | None = None

    @model_validator(mode="after")
    def _z_pairs_with_mode(self) -> Self:
        if self.z_mode == "n" and self.z_m is not None:
            raise ValueError("z_m must be empty when z_mode is 'n'")
        if self.z_mode != "n" and self.z_m is None:
            raise ValueError(f"z_m is required when z_mode is {self.z_mode!r}")
        return self


class Start(_Command):
    kind: Literal["S"] = "S"
    lat_deg: float
    lon_deg: float


class End(_Command):
    kind: Literal["E"] = "E"
    lat_deg: float
    lon_deg: float


class Move(_WithZ):
    kind: Literal["Mv"] = "Mv"
    bearing_deg: float
    distance_m: float
    speed_mps: float = DEFAULT_SPEED_MPS


class Track(_WithZ):
    kind: Literal["Tr"] = "Tr"
    side: Side
    spacing_m: float
    extent_m: float


class Adjust(_Command):
    kind: Literal["Az"] = "Az"
    z_mode: Literal["d", "a"]
    z_m: float


class Circle(_WithZ):
    kind: Literal["Cr"] = "Cr"
    turns: float
    radius_m: float
    direction: Direction = "cw"


class Spiral(_WithZ):
    kind: Literal["Sp"] = "Sp"
    turns: float
    radius_m: float
    direction: Direction = "cw"


Command = Annotated[
    Union[Start, End, Move, Track, Adjust, Circle, Spiral], Field(discriminator="kind")
]

# -- the registry ------------------------------------------------------------------------------

ArgKind = Literal["number", "side", "direction", "zmode", "zmode_da", "z"]
# the words a word argument may be
WORDS: dict[ArgKind, tuple[str, ...]] = {
    "side": ("left", "right"),
    "direction": ("cw", "ccw"),
    "zmode": ("d", "a", "n"),
    "zmode_da": ("d", "a"),
}


@dataclass(frozen=True)
class FieldSpec:
    """One argument of the token form: how it is written, shown, checked and said."""

    name: str  # the model's field
    kind: ArgKind
    label: str  # as messages and the page name it
    unit: str = ""  # "°", "m", "m/s" or none
    # the language's range: (stable code, predicate that must hold, phrase with {v} for the value)
    range: tuple[str, Callable[[float], bool], str] | None = None
    # the translator's compact target: the role words a number of this field is tagged with
    compact_roles: tuple[str, ...] = ()
    example: float | str | None = None  # a valid value, for the legend and the registry's test


# Listed in the translator's role order (the compact vocabulary is built from it: keep it stable).
FIELDS: dict[str, FieldSpec] = {f.name: f for f in (
    FieldSpec("distance_m", "number", "distance", "m", ("RANGE_DISTANCE", lambda v: v > 0,
                                                       "distance {v} m must be greater than 0"), ("dist",), example=100.0),
    FieldSpec("bearing_deg", "number", "bearing", "°", ("RANGE_BEARING", lambda v: 0 <= v < 360,
                                                       "bearing {v}° is outside 0..<360"), ("bear",), example=90.0),
    FieldSpec("speed_mps", "number", "speed", "m/s", ("RANGE_SPEED", lambda v: v > 0,
                                                     "speed {v} m/s must be greater than 0"), ("speed",), example=1.5),
    FieldSpec("z_m", "z", "depth/altitude", "m", ("RANGE_Z", lambda v: v >= 0,
                                                  "depth/altitude {v} m must not be negative"), ("depth", "alt"), example=10.0),
    FieldSpec("spacing_m", "number", "spacing", "m", ("RANGE_SPACING", lambda v: v > 0,
                                                     "spacing {v} m must be greater than 0"), ("spacing",), example=20.0),
    FieldSpec("extent_m", "number", "extent", "m", ("RANGE_EXTENT", lambda v: v > 0,
                                                   "extent {v} m must be greater than 0"), ("extent",), example=100.0),
    FieldSpec("turns", "number", "turns", "", ("RANGE_TURNS", lambda v: v > 0, "turns {v} must be greater than 0"),
              ("turns",), example=2.0),
    FieldSpec("radius_m", "number", "radius", "m", ("RANGE_RADIUS", lambda v: v > 0,
                                                   "radius {v} m must be greater than 0"), ("radius",), example=30.0),
    FieldSpec("lat_deg", "number", "latitude", "°", ("RANGE_LATITUDE", lambda v: -90 <= v <= 90,
                                                    "latitude {v}° is outside -90..90"), example=38.7969),
    FieldSpec("lon_deg", "number", "longitude", "°", ("RANGE_LONGITUDE", lambda v: -180 <= v <= 180,
                                                     "longitude {v}° is outside -180..180"), example=-75.1538),
    FieldSpec("side", "side", "side", example="left"),
    FieldSpec("direction", "direction", "direction", example="ccw"),
    FieldSpec("z_mode", "zmode", "z-mode", example="d"),
)}


@dataclass(frozen=True)
class CommandSpec:
    """Everything the system knows about one command, apart from its model and the planner's
    geometry (registered by model class in `services.planner.geometry` and `.limits`)."""

    model: type[_Command]
    name: str  # as the page and messages name it
    summary: str  # what it does, for the page's legend
    args: tuple[str, ...]  # field names in token order
    color: str  # the page draws its path in this colour …
    icon: str  # … and marks it with this
    aliases: tuple[str, ...] = ()  # other spellings the parser accepts
    starts: bool = False  # the mission's first command, placing the vehicle
    ends: bool = False  # the mission's last command
    sets_leg: bool = False  # sets the line (bearing, length) that a following track repeats
    needs_leg: bool = False  # repeats the line of the move before it
    arc: bool = False  # its waypoints are samples of a curve: the page numbers only its ends
    # fields written otherwise than `FIELDS` says (Adjust's z-mode may not be 'n', so its z is a number)
    overrides: tuple[tuple[str, ArgKind], ...] = ()

    @property
    def symbol(self) -> str:
        symbol: str = self.model.model_fields["kind"].default
        return symbol

    @property
    def layout(self) -> tuple[tuple[str, ArgKind], ...]:
        """(field, argument kind) in token order."""
        return tuple((f, self.arg_kind(f)) for f in self.args)

    def arg_kind(self, name: str) -> ArgKind:
        return dict(self.overrides).get(name, FIELDS[name].kind)

    def example(self) -> _Command:
        """The command with each field's example value."""
        return self.model(**{name: FIELDS[name].example for name in self.args})

    @property
    def position(self) -> bool:
        """Whether it is a position (latitude, longitude) rather than a step from the last."""
        return self.args == ("lat_deg", "lon_deg")

    @property
    def z(self) -> bool:
        """Whether it may change depth or altitude from itself on."""
        return "z_mode" in self.args


COMMANDS: dict[str, CommandSpec] = {s.symbol: s for s in (
    CommandSpec(Start, "start", "start at latitude, longitude", ("lat_deg", "lon_deg"), "#2e7d32", "S", starts=True),
    CommandSpec(End, "end", "end at latitude, longitude", ("lat_deg", "lon_deg"), "#c62828", "E", ends=True),
    CommandSpec(Move, "move", "a leg on a bearing for a distance, at a speed",
                ("bearing_deg", "distance_m", "speed_mps", "z_mode", "z_m"), "#1565c0", "→", sets_leg=True),
    CommandSpec(Track, "track", "lawnmower lines to one side, back and forth along the last leg",
                ("side", "spacing_m", "extent_m", "z_mode", "z_m"), "#8e24aa", "≋", needs_leg=True),
    CommandSpec(Adjust, "adjust", "change depth or altitude where the vehicle is", ("z_mode", "z_m"), "#00796b", "↕",
                overrides=(("z_mode", "zmode_da"), ("z_m", "number"))),
    CommandSpec(Circle, "circle", "turns around where the vehicle is, at a radius",
                ("turns", "radius_m", "direction", "z_mode", "z_m"), "#f9a825", "○", arc=True),
    CommandSpec(Spiral, "spiral", "an outward spiral from where the vehicle is, to a radius",
                ("turns", "radius_m", "direction", "z_mode", "z_m"), "#ef6c00", "@", aliases=("SP",), arc=True),
)}
COMMAND_TYPES: dict[str, type[_Command]] = {symbol: spec.model for symbol, spec in COMMANDS.items()}
SYMBOL_ALIASES: dict[str, str] = {alias: symbol for symbol, spec in COMMANDS.items() for alias in spec.aliases}


def spec_of(command: Command) -> CommandSpec:
    """The registry's entry for a command."""
    return COMMANDS[command.kind]


class Mission(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid")

    commands: tuple[Command, ...] = Field(min_length=1)

    def __str__(self) -> str:  # the canonical token form
        from .tokens import print_mission

        return print_mission(self)
