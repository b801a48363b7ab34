"""Operating-area polygon (GeoJSON) and point-in-polygon tests."""

from __future__ import annotations

import json
from pathlib import Path

from .profile import ProfileError, read_text

Ring = list[tuple[float, float]]  # (lon, lat), as GeoJSON writes them
Polygon = list[Ring]  # outer ring first, then holes


class Geofence:
    def __init__(self, polygons: list[Polygon], source: str = "geofence") -> None:
        if not polygons:
            raise ProfileError(f"{source}: no polygon found")
        self.polygons = polygons
        self.source = source

    def contains(self, lat: float, lon: float) -> bool:
        return any(_in_polygon(lon, lat, poly) for poly in self.polygons)


def _in_ring(x: float, y: float, ring: Ring) -> bool:
    inside = False
    n = len(ring)
    for i in range(n):
        x1, y1 = ring[i]
        x2, y2 = ring[(i + 1) % n]
        if (y1 > y) != (y2 > y) and x < (x2 - x1) * (y - y1) / (y2 - y1) + x1:
            inside = not inside
    return inside


def _in_polygon(x: float, y: float, poly: Polygon) -> bool:
    return _in_ring(x, y, poly[0]) and not any(_in_ring(x, y, hole) for hole in poly[1:])


def _ring(raw, source: str) -> Ring:
    try:
        ring = [(float(p[0]), float(p[1])) for p in raw]
    except (TypeError, ValueError, IndexError):
        raise ProfileError(f"{source}: a ring must be a list of [lon, lat] positions") from None
    if len(ring) < 3:
        raise ProfileError(f"{source}: a ring needs at least 3 positions, found {len(ring)}")
    return ring


def _polygons(obj, source: str) -> list[Polygon]:
    if not isinstance(obj, dict):
        raise ProfileError(f"{source}: expected a GeoJSON object")
    kind = obj.get("type")
    if kind == "FeatureCollection":
        return [p for f in obj.get("features") or [] for p in _polygons(f, source)]
    if kind == "Feature":
        return _polygons(obj.get("geometry") or {}, source)
    if kind == "Polygon":
        return [[_ring(r, source) for r in obj.get("coordinates") or []]]
    if kind == "MultiPolygon":
        return [[_ring(r, source) for r in poly] for poly in obj.get("coordinates") or []]
    raise ProfileError(f"{source}: geometry type {kind!r} is not a Polygon or MultiPolygon")


def load_geofence(path: str | Path) -> Geofence:
    path = Path(path)
    try:
        obj = json.loads(read_text(path, "geofence"))
    except json.JSONDecodeError as exc:
        raise ProfileError(f"geofence {path} is not valid JSON: {exc}") from None
    polygons = [p for p in _polygons(obj, str(path)) if p]
    return Geofence(polygons, str(path))
