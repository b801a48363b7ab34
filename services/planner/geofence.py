"""The operating area (GeoJSON Polygon or MultiPolygon) and whether a planned path stays in it.

The area's edges are straight lines in longitude and latitude, as GeoJSON defines them (RFC 7946
§3.1.1); the vehicle's legs are geodesics. Each leg is densified along its geodesic (pyproj) and
shapely tests every piece between the samples, so a leg that leaves the area between two
waypoints inside it is caught, not only a waypoint outside. How far outside a path goes is
measured in metres in an azimuthal equidistant projection centred on the area.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import shapely
from pyproj import Geod, Transformer

from .profile import ProfileError, read_text

GEOD = Geod(ellps="WGS84")
# A geodesic and the straight lon/lat line between its ends part by about L² tan(lat) / 8R: for
# samples 100 m apart under 1 mm below 80° latitude, so testing the straight pieces is exact.
LEG_STEP_M = 100.0
# Resolution of "how far outside": the part of a path outside is sampled this finely.
OUTSIDE_STEP_M = 1.0
# The area's own edges are straight in lon/lat: sample them this finely (about 10 m) before
# projecting, so their projected shape stays straight in lon/lat too.
EDGE_STEP_DEG = 1e-4

Ring = list[tuple[float, float]]  # (lon, lat), as GeoJSON writes them
Polygon = list[Ring]  # outer ring first, then holes


@dataclass(frozen=True)
class Excursion:
    """Where a path leaves the area: its farthest point outside and how much of it is outside."""

    outside_m: float
    lat: float
    lon: float
    length_outside_m: float


def densify(lats, lons, step_m: float = LEG_STEP_M) -> tuple[np.ndarray, np.ndarray]:
    """The polyline through these points with every geodesic leg sampled at most ``step_m`` apart."""
    lats, lons = np.atleast_1d(np.asarray(lats, float)), np.atleast_1d(np.asarray(lons, float))
    if len(lats) < 2:
        return lats, lons
    _, _, dist = GEOD.inv(lons[:-1], lats[:-1], lons[1:], lats[1:])
    out_lat, out_lon = [lats[:1]], [lons[:1]]
    for i, d in enumerate(np.atleast_1d(dist)):
        n = math.ceil(d / step_m) - 1
        if n > 0:
            mid = np.array(GEOD.npts(lons[i], lats[i], lons[i + 1], lats[i + 1], n))
            out_lon.append(mid[:, 0])
            out_lat.append(mid[:, 1])
        out_lat.append(lats[i + 1:i + 2])
        out_lon.append(lons[i + 1:i + 2])
    return np.concatenate(out_lat), np.concatenate(out_lon)


class Geofence:
    def __init__(self, polygons: list[Polygon], source: str = "geofence") -> None:
        if not polygons:
            raise ProfileError(f"{source}: no polygon found")
        shapes = []
        for n, poly in enumerate(polygons, 1):
            shape = shapely.Polygon(poly[0], poly[1:])
            if not shape.is_valid:
                raise ProfileError(f"{source}: polygon {n} is not a valid area ({shapely.is_valid_reason(shape)})")
            shapes.append(shape)
        self.source = source
        self.polygons = polygons  # as read: the draft's content hash and the map's drawing use them
        self.area = shapely.union_all(shapes)
        shapely.prepare(self.area)
        centre = self.area.centroid
        aeqd = f"+proj=aeqd +lat_0={centre.y} +lon_0={centre.x} +datum=WGS84 +units=m"
        self._to_m = Transformer.from_crs("EPSG:4326", aeqd, always_xy=True)
        self._boundary_m = self._metres(shapely.segmentize(self.area.boundary, EDGE_STEP_DEG))

    def _metres(self, geom):
        return shapely.transform(geom, lambda xy: np.column_stack(self._to_m.transform(xy[:, 0], xy[:, 1])))

    def contains(self, lat: float, lon: float) -> bool:
        return bool(self.area.covers(shapely.Point(lon, lat)))

    def excursion(self, lats, lons) -> Excursion | None:
        """None when the path through these points (geodesic legs) stays inside the area."""
        dlat, dlon = densify(lats, lons)
        path = shapely.Point(dlon[0], dlat[0]) if len(dlat) == 1 else shapely.LineString(np.column_stack([dlon, dlat]))
        if self.area.covers(path):
            return None
        outside = self._metres(path.difference(self.area))
        if outside.is_empty:  # only touches the edge, within shapely's precision
            return None
        samples = shapely.get_coordinates(shapely.segmentize(outside, OUTSIDE_STEP_M))
        far = shapely.distance(self._boundary_m, shapely.points(samples))
        i = int(np.argmax(far))
        lon, lat = self._to_m.transform(samples[i, 0], samples[i, 1], direction="INVERSE")
        return Excursion(outside_m=float(far[i]), lat=float(lat), lon=float(lon), length_outside_m=float(outside.length))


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
