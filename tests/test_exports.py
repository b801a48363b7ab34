"""Every export read back with an independent parser (json, xml.etree, csv) and compared with the plan."""

import csv
import io
import json
import xml.etree.ElementTree as ET

import pytest

from services.planner.exports import to_csv, to_geojson, to_kml, to_qgc_plan
from services.planner.pipeline import plan_and_check
from shared.language import parse_mission
from tests.conftest import PAPER_1, PAPER_2

KML = "{http://www.opengis.net/kml/2.2}"


def planned(tokens):
    mission = parse_mission(tokens)
    return mission, plan_and_check(mission)


def z_of(w):
    return -w.depth_m if w.depth_m is not None else w.altitude_m


@pytest.mark.parametrize("tokens", [PAPER_1, PAPER_2])
def test_geojson(tokens):
    mission, plan = planned(tokens)
    doc = json.loads(to_geojson(mission, plan))
    assert doc["type"] == "FeatureCollection"
    *per_command, path = doc["features"]
    assert len(per_command) == len(mission.commands)
    assert [f["properties"]["kind"] for f in per_command] == [c.kind for c in mission.commands]
    assert path["properties"]["role"] == "path"
    assert path["geometry"]["coordinates"] == [[w.lon, w.lat] for w in plan.waypoints]
    for i, f in enumerate(per_command):
        own = [w for w in plan.waypoints if w.command == i]
        assert [(p["lat"], p["lon"]) for p in f["properties"]["waypoints"]] == [(w.lat, w.lon) for w in own]
        coords = f["geometry"]["coordinates"]
        tail = coords if f["geometry"]["type"] == "LineString" else [coords]
        assert tail[-len(own):] == [[w.lon, w.lat] for w in own]
        assert f["properties"]["tokens"].startswith(f"[{mission.commands[i].kind}:")


@pytest.mark.parametrize("tokens", [PAPER_1, PAPER_2])
def test_qgc_plan(tokens):
    mission, plan = planned(tokens)
    doc = json.loads(to_qgc_plan(mission, plan))
    m = doc["mission"]
    assert (doc["fileType"], m["version"], m["firmwareType"], m["vehicleType"]) == ("Plan", 2, 3, 12)
    assert m["plannedHomePosition"][:2] == [plan.waypoints[0].lat, plan.waypoints[0].lon]
    items = m["items"]
    assert [it["doJumpId"] for it in items] == list(range(1, len(items) + 1))
    nav = [it for it in items if it["command"] in (16, 18)]
    loiters = [it for it in items if it["command"] == 18]
    circles = [(i, c) for i, c in enumerate(mission.commands) if c.kind == "Cr"]
    assert len(loiters) == len(circles)
    for it, (i, c) in zip(loiters, circles):
        turns, _, radius, _, lat, lon, _ = it["params"]
        assert turns == c.turns and radius == (c.radius_m if c.direction == "cw" else -c.radius_m)
        assert (lat, lon) == plan.position_after(i)
    # every non-circle waypoint appears, in order, with depth as negative altitude in frame 3
    expected = []
    for w in plan.waypoints:
        c = mission.commands[w.command]
        if c.kind == "Cr" and expected and expected[-1][0] == w.command:
            continue  # a circle is its entry waypoint plus one LOITER_TURNS
        expected.append((w.command, w))
    wps = [it for it in nav if it["command"] == 16]
    assert len(wps) == len(expected)
    for it, (_, w) in zip(wps, expected):
        assert it["params"][4:7] == [w.lat, w.lon, z_of(w)]
        assert it["frame"] == (10 if w.altitude_m is not None else 3)


def test_qgc_speed_changes():
    mission, plan = planned("[S: 0, 0] [Mv: 0, 100, 1.5, n, n] [Mv: 0, 100, 1.5, n, n] [Mv: 90, 100, 1, n, n] [E: 0, 0]")
    items = json.loads(to_qgc_plan(mission, plan))["mission"]["items"]
    speeds = [it["params"][1] for it in items if it["command"] == 178]
    assert speeds == [1.5, 1]


@pytest.mark.parametrize("tokens", [PAPER_1, PAPER_2])
def test_kml(tokens):
    mission, plan = planned(tokens)
    root = ET.fromstring(to_kml(mission, plan).encode())
    marks = root.iter(f"{KML}Placemark")
    marks = list(marks)
    assert len(marks) == len(mission.commands) + 1
    path = marks[-1]
    coords = path.find(f".//{KML}coordinates").text.split()
    got = [tuple(map(float, c.split(","))) for c in coords]
    assert got == [(w.lon, w.lat, z_of(w)) for w in plan.waypoints]
    names = [m.find(f"{KML}name").text for m in marks[:-1]]
    assert names[0].startswith("1 [S:")


@pytest.mark.parametrize("tokens", [PAPER_1, PAPER_2])
def test_csv(tokens):
    mission, plan = planned(tokens)
    rows = list(csv.DictReader(io.StringIO(to_csv(mission, plan))))
    assert len(rows) == len(plan.waypoints)
    for row, w in zip(rows, plan.waypoints):
        assert float(row["lat"]) == w.lat and float(row["lon"]) == w.lon
        assert int(row["command"]) == w.command and row["kind"] == mission.commands[w.command].kind
        assert (float(row["depth_m"]) if row["depth_m"] else None) == w.depth_m
        assert (float(row["altitude_m"]) if row["altitude_m"] else None) == w.altitude_m
        assert float(row["speed_mps"]) == w.speed_mps
