"""Plan exports: GeoJSON, QGroundControl .plan (ArduSub), KML, CSV. Each returns text."""

from __future__ import annotations

from typing import Callable

from shared.language import Mission
from shared.plan import Plan

from .csv_export import to_csv
from .geojson import to_geojson
from .kml import to_kml
from .qgc import to_qgc_plan

EXPORTERS: dict[str, Callable[[Mission, Plan], str]] = {
    "geojson": to_geojson,
    "qgc": to_qgc_plan,
    "kml": to_kml,
    "csv": to_csv,
}
FILE_SUFFIX = {"geojson": ".geojson", "qgc": ".plan", "kml": ".kml", "csv": ".csv", "json": ".json"}

__all__ = ["EXPORTERS", "FILE_SUFFIX", "to_csv", "to_geojson", "to_kml", "to_qgc_plan"]
