"""GeoJSON FeatureCollection: one feature per command (per-command map layers) and the whole path."""

from __future__ import annotations

import json

from shared.language import Mission, parse_mission
from shared.messages import Draft, DraftMap
from shared.plan import Plan

from ..geometry import command_paths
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


def draft_map(draft: Draft) -> DraftMap:
    """The draft's plan for Foxglove's Map panel (``foxglove.GeoJSON``): this export, as a message."""
    if draft.plan is None:
        return DraftMap(geojson=json.dumps({"type": "FeatureCollection", "features": []}))
    return DraftMap(geojson=to_geojson(parse_mission(draft.tokens), draft.plan))
