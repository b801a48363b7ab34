"""What the page's mission item editor needs from the language and from geodesy.

The editor's rows come from the language's command registry (`shared.language.COMMANDS`): each
command's fields in token order with their kind, label, unit and choices, and a new row's values
(each field's example); the map drag asks for the geodesic between two points on the same WGS-84
ellipsoid the planner uses.
"""

from __future__ import annotations

from typing import Annotated

from fastapi import APIRouter, Query
from pydantic import BaseModel, Field

from services.planner.geometry import GEOD
from shared.language import COMMANDS, FIELDS, print_command
from shared.language.commands import WORDS

from ..api import TranslateBody
from ..deps import Viewer

router = APIRouter(prefix="/api", tags=["editor"])


class EditorField(BaseModel):
    name: str
    label: str
    kind: str = Field(description="number, side, direction, zmode, zmode_da or z (a number, or n when z-mode is n)")
    unit: str = ""
    choices: list[str] = Field(default_factory=list)


class EditorCommand(BaseModel):
    symbol: str
    fields: list[EditorField]
    template: str
    starts: bool = Field(description="the mission's first command")
    ends: bool = Field(description="the mission's last command")
    position: bool = Field(description="a position (latitude, longitude): a new one is put where the mission is")
    leg: bool = Field(description="a leg on a bearing for a distance: its end point can be dragged on the map")


class Editor(BaseModel):
    commands: list[EditorCommand]
    text_max_chars: int = Field(description="the longest mission text a translation takes")


class Geodesic(BaseModel):
    bearing_deg: float = Field(description="initial bearing from the first point, 0 ≤ b < 360")
    distance_m: float


def _text_max() -> int:
    return next(m.max_length for m in TranslateBody.model_fields["text"].metadata if hasattr(m, "max_length"))


@router.get("/editor", response_model=Editor)
def editor(_user: Viewer) -> Editor:
    """Each command's fields as the item editor shows them, and a new row's tokens."""
    return Editor(commands=[EditorCommand(symbol=symbol, template=print_command(spec.example()), starts=spec.starts,
                                          ends=spec.ends, position=spec.position, leg=spec.sets_leg, fields=[
        EditorField(name=name, label=FIELDS[name].label, kind=kind, unit=FIELDS[name].unit, choices=list(WORDS.get(kind, ())))
        for name, kind in spec.layout]) for symbol, spec in COMMANDS.items()], text_max_chars=_text_max())


Lat = Annotated[float, Query(ge=-90, le=90)]
Lon = Annotated[float, Query(ge=-180, le=180)]


@router.get("/geodesic", response_model=Geodesic)
def geodesic(_user: Viewer, from_lat: Lat, from_lon: Lon, to_lat: Lat, to_lon: Lon) -> Geodesic:
    """The geodesic from one point to another: where dragging a move's end point puts it."""
    az, _, dist = GEOD.inv(from_lon, from_lat, to_lon, to_lat)
    bearing = az % 360.0
    return Geodesic(bearing_deg=0.0 if bearing >= 360.0 else bearing, distance_m=dist)  # -1e-15 % 360 is 360.0
