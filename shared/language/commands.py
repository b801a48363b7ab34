"""The seven W2W commands and the mission, as pydantic models.

The models hold what the token form can say (types, enumerations, the z-mode/z pairing);
whether the values make a sensible mission (ranges, structure) is `validate`'s job, so a
mission with, say, latitude 95 can still be parsed, shown and reported on.
"""

from __future__ import annotations

import math
from typing import Annotated, Literal, Union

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
    def _all_finite(self):
        for name, value in self:
            if isinstance(value, float):
                _finite(value, name)
        return self


class _WithZ(_Command):
    """A command that may change depth or altitude from itself on."""

    z_mode: ZMode = "n"
    z_m: float | None = None

    @model_validator(mode="after")
    def _z_pairs_with_mode(self):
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

COMMAND_TYPES: dict[str, type[_Command]] = {
    cls.model_fields["kind"].default: cls
    for cls in (Start, End, Move, Track, Adjust, Circle, Spiral)
}


class Mission(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid")

    commands: tuple[Command, ...] = Field(min_length=1)

    def __str__(self) -> str:  # the canonical token form
        from .tokens import print_mission

        return print_mission(self)
