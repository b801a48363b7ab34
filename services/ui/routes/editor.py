"""What the page's mission item editor needs from the language and from geodesy.

The editor's rows are derived from the language's own argument layout (`shared.language.tokens`),
so a field, its unit (from its name's suffix) and its choices are defined once; the editor's
map drag asks for the geodesic between two points on the same WGS-84 ellipsoid the planner uses.
"""

from __future__ import annotations

from typing import Annotated

from fastapi import APIRouter, Query
from pydantic import BaseModel, Field

from services.planner.geometry import GEOD
from shared.language.tokens import LAYOUT, WORDS

from ..api import TranslateBody

router = APIRouter(prefix="/api", tags=["editor"])

UNITS = {"_deg": "°", "_mps": "m/s", "_m": "m"}  # a field's name carries its unit
LABELS = {"z_mode": "z-mode", "z_m": "depth/altitude", "lat_deg": "latitude", "lon_deg": "longitude"}
# what a row inserted by the operator starts as; a start or end is put where the mission is then
TEMPLATES = {"S": "[S: 0, 0]", "E": "[E: 0, 0]", "Mv": "[Mv: 0, 10, 1, n, n]", "Tr": "[Tr: left, 10, 50, n, n]",
             "Az": "[Az: d, 5]", "Cr": "[Cr: 1, 10, cw, n, n]", "Sp": "[Sp: 2, 20, cw, n, n]"}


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


class Editor(BaseModel):
    commands: list[EditorCommand]
    text_max_chars: int = Field(description="the longest mission text a translation takes")


class Geodesic(BaseModel):
    bearing_deg: float = Field(description="initial bearing from the first point, 0 ≤ b < 360")
    distance_m: float


def _field(name: str, kind: str) -> EditorField:
    unit = next((u for suffix, u in UNITS.items() if name.endswith(suffix)), "")
    label = LABELS.get(name) or next((name[: -len(s)] for s in UNITS if name.endswith(s)), name).replace("_", " ")
    return EditorField(name=name, label=label, kind=kind, unit=unit, choices=list(WORDS.get(kind, ())))


def _text_max() -> int:
    return next(m.max_length for m in TranslateBody.model_fields["text"].metadata if hasattr(m, "max_length"))


@router.get("/editor", response_model=Editor)
def editor() -> Editor:
    return Editor(commands=[EditorCommand(symbol=s, fields=[_field(n, k) for n, k in layout], template=TEMPLATES[s])
                            for s, layout in LAYOUT.items()], text_max_chars=_text_max())


Lat = Annotated[float, Query(ge=-90, le=90)]
Lon = Annotated[float, Query(ge=-180, le=180)]


@router.get("/geodesic", response_model=Geodesic)
def geodesic(from_lat: Lat, from_lon: Lon, to_lat: Lat, to_lon: Lon) -> Geodesic:
    """The geodesic from one point to another: where dragging a move's end point puts it."""
    az, _, dist = GEOD.inv(from_lon, from_lat, to_lon, to_lat)
    bearing = az % 360.0
    return Geodesic(bearing_deg=0.0 if bearing >= 360.0 else bearing, distance_m=dist)  # -1e-15 % 360 is 360.0
