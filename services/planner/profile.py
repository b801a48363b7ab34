"""Vehicle profile: the limits of one vehicle, read from TOML and refused when nonsensical."""

from __future__ import annotations

import tomllib
from pathlib import Path

from typing import Literal

from pydantic import BaseModel, ConfigDict, Field, ValidationError, model_validator

from shared.errors import W2WError
from shared.language import first_problem
from shared.plan import VehicleEnvelope

DEFAULT_PROFILE_PATH = Path(__file__).with_name("default_vehicle.toml")


class ProfileError(W2WError):
    """A vehicle profile or geofence file that cannot be used."""


class VehicleProfile(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid")

    name: str = "vehicle"
    max_depth_m: float = Field(gt=0)
    min_altitude_m: float = Field(ge=0)
    min_speed_mps: float = Field(gt=0)
    max_speed_mps: float = Field(gt=0)
    min_turn_radius_m: float = Field(ge=0)
    endurance_s: float = Field(gt=0)
    endurance_reserve: float = Field(ge=0, lt=1)
    max_leg_m: float = Field(gt=0)
    end_far_m: float = Field(gt=0)
    abort: Literal["surface", "hold"] = Field(default="surface", description="what an abort tells the vehicle: "
                                               "surface, or hold its position and depth")

    @property
    def usable_endurance_s(self) -> float:
        """The endurance less the reserve the profile keeps in hand."""
        return self.endurance_s * (1 - self.endurance_reserve)

    def envelope(self, duration_s: float) -> VehicleEnvelope:
        """These limits as a plan carries them, with the share of the usable endurance that a
        mission of ``duration_s`` uses."""
        return VehicleEnvelope(name=self.name, max_depth_m=self.max_depth_m, min_altitude_m=self.min_altitude_m,
                               min_speed_mps=self.min_speed_mps, max_speed_mps=self.max_speed_mps,
                               endurance_s=self.endurance_s, usable_endurance_s=self.usable_endurance_s,
                               endurance_used=duration_s / self.usable_endurance_s)

    @model_validator(mode="after")
    def _speeds_ordered(self):
        if self.min_speed_mps > self.max_speed_mps:
            raise ValueError("min_speed_mps is larger than max_speed_mps")
        return self


def read_text(path: Path, what: str) -> str:
    try:
        return path.read_text(encoding="utf-8")
    except OSError as exc:
        raise ProfileError(f"cannot read {what} {path}: {exc.strerror}") from None
    except UnicodeDecodeError:
        raise ProfileError(f"{what} {path} is not UTF-8 text") from None


def load_profile(path: str | Path | None = None) -> VehicleProfile:
    """The profile in ``path``; the shipped NemoSens-class defaults when None."""
    path = Path(path) if path is not None else DEFAULT_PROFILE_PATH
    text = read_text(path, "vehicle profile")
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ProfileError(f"vehicle profile {path} is not valid TOML: {exc}") from None
    try:
        return VehicleProfile.model_validate(data)
    except ValidationError as exc:
        where, what = first_problem(exc)
        raise ProfileError(f"vehicle profile {path}: {where or 'profile'}: {what}") from None
