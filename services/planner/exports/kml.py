"""KML: a Placemark per command and one for the whole path.

Depth is negative altitude, ``absolute`` (above sea level: the surface, tides aside); altitude
above the seabed is ``gx:altitudeMode relativeToSeaFloor``. One line has one altitude mode, so a
path that changes between depth and altitude is a MultiGeometry of one line per stretch, each
stretch after the first starting where the previous one ended, at its own z: a leg is flown at
the z of the command that leads it (§3 of the language contract).
"""

from __future__ import annotations

import xml.etree.ElementTree as ET

from shared.language import Mission
from shared.plan import Plan, Waypoint

from ..geometry import command_paths
from ..mission_items import z_of
from .common import command_properties

NS = "http://www.opengis.net/kml/2.2"
GX = "http://www.google.com/kml/ext/2.2"
ET.register_namespace("", NS)
ET.register_namespace("gx", GX)


def _mode(w: Waypoint) -> str:
    return "relativeToSeaFloor" if w.altitude_m is not None else "absolute"


def stretches(points: list[Waypoint]) -> list[tuple[str, list[tuple[float, float, float]]]]:
    """(altitude mode, [(lon, lat, z), ...]) for each run of points in one mode."""
    runs: list[tuple[str, list[tuple[float, float, float]]]] = []
    for w in points:
        mode, here = _mode(w), (w.lon, w.lat, z_of(w))
        if runs and runs[-1][0] == mode:
            runs[-1][1].append(here)
            continue
        lead = [(runs[-1][1][-1][0], runs[-1][1][-1][1], here[2])] if runs else []
        runs.append((mode, lead + [here]))
    return runs


def _geometry(parent: ET.Element, mode: str, coords: list[tuple[float, float, float]]) -> None:
    geom = ET.SubElement(parent, f"{{{NS}}}Point" if len(coords) == 1 else f"{{{NS}}}LineString")
    if mode == "absolute":
        ET.SubElement(geom, f"{{{NS}}}altitudeMode").text = mode
    else:
        ET.SubElement(geom, f"{{{GX}}}altitudeMode").text = mode
    ET.SubElement(geom, f"{{{NS}}}coordinates").text = " ".join(f"{x!r},{y!r},{z!r}" for x, y, z in coords)


def _placemark(parent: ET.Element, name: str, points: list[Waypoint], data: dict) -> None:
    pm = ET.SubElement(parent, f"{{{NS}}}Placemark")
    ET.SubElement(pm, f"{{{NS}}}name").text = name
    ext = ET.SubElement(pm, f"{{{NS}}}ExtendedData")
    for key, value in data.items():
        d = ET.SubElement(ext, f"{{{NS}}}Data", name=key)
        ET.SubElement(d, f"{{{NS}}}value").text = "" if value is None else str(value)
    runs = stretches(points)
    if len(runs) == 1:
        _geometry(pm, *runs[0])
        return
    multi = ET.SubElement(pm, f"{{{NS}}}MultiGeometry")
    for run in runs:
        _geometry(multi, *run)


def to_kml(mission: Mission, plan: Plan) -> str:
    root = ET.Element(f"{{{NS}}}kml")
    doc = ET.SubElement(root, f"{{{NS}}}Document")
    ET.SubElement(doc, f"{{{NS}}}name").text = "Word2Wave mission"
    for index, points in enumerate(command_paths(mission, plan)):
        if points:
            props = command_properties(mission, index)
            _placemark(doc, f"{index + 1} {props['tokens']}", points, props)
    if plan.waypoints:
        _placemark(doc, "path", list(plan.waypoints), {"role": "path", "tokens": plan.tokens})
    ET.indent(root)
    return '<?xml version="1.0" encoding="UTF-8"?>\n' + ET.tostring(root, encoding="unicode") + "\n"
