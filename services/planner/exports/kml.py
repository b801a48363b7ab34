"""KML: a Placemark per command and one for the whole path; depth as negative altitude."""

from __future__ import annotations

import xml.etree.ElementTree as ET

from shared.language import Mission
from shared.plan import Plan

from ..mission_items import z_of
from ..geometry import command_paths
from .common import command_properties

NS = "http://www.opengis.net/kml/2.2"


def _coords(points) -> str:
    return " ".join(f"{w.lon!r},{w.lat!r},{z_of(w)!r}" for w in points)


def _placemark(parent: ET.Element, name: str, points, data: dict) -> None:
    pm = ET.SubElement(parent, "Placemark")
    ET.SubElement(pm, "name").text = name
    ext = ET.SubElement(pm, "ExtendedData")
    for key, value in data.items():
        d = ET.SubElement(ext, "Data", name=key)
        ET.SubElement(d, "value").text = "" if value is None else str(value)
    geom = ET.SubElement(pm, "Point" if len(points) == 1 else "LineString")
    ET.SubElement(geom, "altitudeMode").text = "absolute"
    ET.SubElement(geom, "coordinates").text = _coords(points)


def to_kml(mission: Mission, plan: Plan) -> str:
    root = ET.Element("kml", xmlns=NS)
    doc = ET.SubElement(root, "Document")
    ET.SubElement(doc, "name").text = "Word2Wave mission"
    for index, points in enumerate(command_paths(mission, plan)):
        if points:
            props = command_properties(mission, index)
            _placemark(doc, f"{index + 1} {props['tokens']}", points, props)
    if plan.waypoints:
        _placemark(doc, "path", plan.waypoints, {"role": "path", "tokens": plan.tokens})
    ET.indent(root)
    return '<?xml version="1.0" encoding="UTF-8"?>\n' + ET.tostring(root, encoding="unicode") + "\n"
