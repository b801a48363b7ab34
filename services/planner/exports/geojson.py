"""GeoJSON FeatureCollection: one feature per command (per-command map layers) and the whole
path; and GeoJSON read back into W2W commands: this export (its tokens, when its path still
matches them) or a plain line (legs at the surface)."""

from __future__ import annotations

import json

from shared.language import Mission, ParseError, parse_mission
from shared.messages import Draft, DraftMap
from shared.plan import Plan

from ..geometry import GEOD, command_paths, plan_mission
from ..mission_items import (IMPORT_TOLERANCE_M, MAV_CMD_NAV_WAYPOINT, MAV_FRAME_GLOBAL_RELATIVE_ALT, NONZERO_ALT_M,
                             MissionItem, NotW2W, mission_from_items)
from .common import command_properties


def _geometry(points) -> dict | None:
    coords = [[w.lon, w.lat] for w in points]
    if not coords:
        return None
    if len(coords) == 1:
        return {"type": "Point", "coordinates": coords[0]}
    return {"type": "LineString", "coordinates": coords}


def to_geojson(mission: Mission, plan: Plan) -> str:
    features = []
    for index, points in enumerate(command_paths(mission, plan)):
        own = [w for w in points if w.command == index]
        props = command_properties(mission, index)
        props["waypoints"] = [w.model_dump() for w in own]
        features.append({"type": "Feature", "geometry": _geometry(points), "properties": props})
    features.append({
        "type": "Feature",
        "geometry": _geometry(plan.waypoints),
        "properties": {"role": "path", "tokens": plan.tokens, "stats": plan.stats.model_dump()},
    })
    return json.dumps({"type": "FeatureCollection", "features": features}, indent=1)


def mark_geojson(text: str, status: dict) -> str:
    """Every feature says the draft's approval status in its properties."""
    doc = json.loads(text)
    for feature in doc["features"]:
        feature["properties"].update(status)
    return json.dumps(doc, indent=1)


def draft_map(draft: Draft) -> DraftMap:
    """The draft's plan for Foxglove's Map panel (``foxglove.GeoJSON``): this export, as a message."""
    if draft.plan is None:
        return DraftMap(geojson=json.dumps({"type": "FeatureCollection", "features": []}))
    return DraftMap(geojson=to_geojson(parse_mission(draft.tokens), draft.plan))


def _features(obj) -> list[dict]:
    if not isinstance(obj, dict):
        raise NotW2W("not a GeoJSON object")
    if obj.get("type") == "FeatureCollection":
        return [f for f in obj.get("features") or [] if isinstance(f, dict)]
    if obj.get("type") == "Feature":
        return [obj]
    return [{"type": "Feature", "geometry": obj, "properties": {}}]


def _own_export(n: int, feature: dict) -> Mission:
    """This export's path feature: its tokens, if its line is still where they put it."""
    try:
        mission = parse_mission(feature["properties"]["tokens"])
    except ParseError as exc:
        raise NotW2W(f"feature {n} (the W2W path): its tokens do not parse: {exc}") from None
    planned = plan_mission(mission).waypoints
    line = (feature.get("geometry") or {}).get("coordinates") or []
    if len(line) != len(planned):
        raise NotW2W(f"feature {n} (the W2W path): its line has {len(line)} vertices, its tokens make "
                     f"{len(planned)}: it was edited; import the line alone for its shape")
    for j, ((lon, lat, *_), w) in enumerate(zip(line, planned), 1):
        moved = GEOD.inv(lon, lat, w.lon, w.lat)[2]
        if moved > IMPORT_TOLERANCE_M:
            raise NotW2W(f"feature {n} (the W2W path): vertex {j} is {moved:.2f} m from where its tokens put it: "
                         "it was edited; import the line alone for its shape")
    return mission


def from_geojson(text: str) -> Mission:
    """A mission from GeoJSON: this project's export gives back its tokens; otherwise one
    LineString, each vertex a waypoint at the surface (GeoJSON has no depth: its heights are
    above the WGS 84 ellipsoid)."""
    try:
        features = _features(json.loads(text))
    except json.JSONDecodeError as exc:
        raise NotW2W(f"not GeoJSON: not JSON ({exc.msg} at line {exc.lineno})") from None
    for n, f in enumerate(features, 1):
        props = f.get("properties") or {}
        if props.get("role") == "path" and isinstance(props.get("tokens"), str):
            return _own_export(n, f)
    lines = []
    for n, f in enumerate(features, 1):
        kind = (f.get("geometry") or {}).get("type")
        if kind == "LineString":
            lines.append((n, f["geometry"].get("coordinates") or []))
        elif kind in ("Polygon", "MultiPolygon"):
            raise NotW2W(f"feature {n}: a {kind} is an area, not a path (use it as the operating area, --geofence)")
        else:
            raise NotW2W(f"feature {n}: a {kind or 'feature without geometry'} is not a path: W2W imports one "
                         "LineString")
    if len(lines) != 1:
        raise NotW2W(f"{len(lines)} lines: W2W imports one LineString, its path")
    n, coords = lines[0]
    items = []
    for j, position in enumerate(coords, 1):
        if not (isinstance(position, list) and len(position) in (2, 3)
                and all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in position)):
            raise NotW2W(f"feature {n}, vertex {j}: a position is [longitude, latitude]")
        if len(position) == 3 and position[2] != 0:
            raise NotW2W(f"feature {n}, vertex {j}: a GeoJSON height is above the WGS 84 ellipsoid, not a depth; "
                         "the line is imported at the surface (give depths in the tokens)")
        lon, lat = position[:2]
        items.append(MissionItem(MAV_CMD_NAV_WAYPOINT, MAV_FRAME_GLOBAL_RELATIVE_ALT, (0, 0, 0, 0), lat, lon,
                                 -NONZERO_ALT_M))
    if len(items) < 2:
        raise NotW2W(f"feature {n}: a line needs a start and an end")
    return mission_from_items(items, item=f"feature {n}, vertex")
