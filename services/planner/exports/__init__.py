"""Plan exports, each defined once here: GeoJSON, QGroundControl .plan (ArduSub), Mission Planner
.waypoints, KML, CSV. Each writes text; those that can be read back into W2W commands (where
what they hold maps onto the language) also read; those with a place for it say inside whether
the draft was approved (``marker``). The ``w2w`` command, the planner's export queries (and so
the UI's ``/api/exports`` and the page's buttons) all list from `FORMATS`: a new format is one
entry here and its module.

The registry names its functions rather than importing them: every ``w2w`` command's argument
parser reads it, and the writers bring in pyproj and pymavlink (0.4 s).
"""

from __future__ import annotations

import importlib
from dataclasses import dataclass
from pathlib import Path

from shared.language import Mission
from shared.plan import Plan


@dataclass(frozen=True)
class Format:
    name: str
    label: str  # as the page's button names it
    suffixes: tuple[str, ...]  # the first is the one written
    media_type: str
    writer: str  # "module:function" in this package, (Mission, Plan) -> text
    reader: str | None = None  # "module:function", text -> Mission; raises NotW2W where it does not map
    marker: str | None = None  # "module:function", (text, status dict) -> text that says it; else the name alone

    @property
    def suffix(self) -> str:
        return self.suffixes[0]

    @staticmethod
    def _function(where: str):
        module, name = where.split(":")
        return getattr(importlib.import_module(f"{__name__}.{module}"), name)

    def write(self, mission: Mission, plan: Plan) -> str:
        return self._function(self.writer)(mission, plan)

    def mark(self, text: str, status: dict) -> str:
        """The file ``text`` with the draft's approval ``status`` written into it where the format allows."""
        return text if self.marker is None else self._function(self.marker)(text, status)

    def read(self, text: str) -> Mission:
        if self.reader is None:
            from ..mission_items import NotW2W

            raise NotW2W(f"{self.name} files are not read back")
        return self._function(self.reader)(text)


FORMATS: dict[str, Format] = {f.name: f for f in (
    Format("geojson", "GeoJSON", (".geojson", ".json"), "application/geo+json", "geojson:to_geojson",
           "geojson:from_geojson", "geojson:mark_geojson"),
    Format("qgc", ".plan", (".plan",), "application/json", "qgc:to_qgc_plan", "qgc:from_qgc_plan", "qgc:mark_qgc_plan"),
    Format("waypoints", ".waypoints", (".waypoints", ".txt"), "text/plain", "waypoints:to_waypoints",
           "waypoints:from_waypoints"),
    Format("kml", "KML", (".kml",), "application/vnd.google-earth.kml+xml", "kml:to_kml"),
    Format("csv", "CSV", (".csv",), "text/csv", "csv_export:to_csv"),
)}
READABLE = tuple(name for name, f in FORMATS.items() if f.reader is not None)


def format_of(path: str | Path) -> Format:
    """The readable format a file's name says (NotW2W when it says none)."""
    from ..mission_items import NotW2W

    suffix = Path(path).suffix.lower()
    for name in READABLE:
        if suffix in FORMATS[name].suffixes:
            return FORMATS[name]
    known = ", ".join(s for name in READABLE for s in FORMATS[name].suffixes)
    raise NotW2W(f"{path}: cannot tell its format from {suffix or 'no suffix'!r} (known: {known}); name it with --format")


def import_file(path: str | Path, fmt: str | None = None) -> Mission:
    """The W2W mission a file holds, or NotW2W saying where it does not map onto the language."""
    f = FORMATS[fmt] if fmt else format_of(path)
    return f.read(Path(path).read_text(encoding="utf-8"))


__all__ = ["FORMATS", "Format", "READABLE", "format_of", "import_file"]
