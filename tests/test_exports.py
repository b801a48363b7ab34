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
GX = "{http://www.google.com/kml/ext/2.2}"
# depth and altitude, a speed change, a circle entered on its leg's bearing, a spiral, a track
MIXED = ("[S: 38.7969, -75.1538] [Mv: 180, 60, 1.5, d, 5] [Cr: 1, 10, cw, a, 2] [Az: d, 3] "
         "[Sp: 2, 20, ccw, n, n] [Mv: 45, 2000, 2, a, 4] [Mv: 300, 150, 1, n, n] [Cr: 2.5, 30, ccw, n, n] "
         "[Mv: 90, 40, 1, d, 0] [Tr: left, 14, 70, d, 6] [E: 38.7968, -75.1535]")


def planned(tokens):
    mission = parse_mission(tokens)
    return mission, plan_and_check(mission)


def z_of(w):
    return -w.depth_m if w.depth_m is not None else w.altitude_m


def item_alt(w):
    """What the vehicle is told: 0 means 'keep the current depth' to ArduSub, so the surface is -1 cm."""
    z = z_of(w)
    return z if z != 0 else (0.01 if w.altitude_m is not None else -0.01)


def test_geojson():
    for tokens in (PAPER_1, PAPER_2):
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


@pytest.mark.parametrize("tokens", [PAPER_1, PAPER_2, MIXED])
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
    # every non-circle waypoint appears, in order: depth as negative altitude in frame 3
    # (relative to home at the surface), altitude above the seabed in frame 10 (terrain)
    expected = []
    for w in plan.waypoints:
        c = mission.commands[w.command]
        if c.kind == "Cr" and expected and expected[-1][0] == w.command:
            continue  # a circle is its entry waypoint plus one LOITER_TURNS
        expected.append((w.command, w))
    wps = [it for it in nav if it["command"] == 16]
    assert len(wps) == len(expected)
    for it, (_, w) in zip(wps, expected):
        assert it["params"][4:7] == [w.lat, w.lon, item_alt(w)]
        assert it["frame"] == (10 if w.altitude_m is not None else 3)
    # QGroundControl's own altitude keys, so that it shows (and on edit keeps) each item's frame
    for it in nav:
        assert it["AltitudeMode"] == {3: 1, 10: 4}[it["frame"]]  # AltitudeModeRelative, AltitudeModeTerrainFrame
        assert it["Altitude"] == it["params"][6] and it["AMSLAltAboveTerrain"] is None  # null: NaN, as QGC writes
    frames = {it["frame"] for it in nav}
    assert m["globalPlanAltitudeMode"] == ({3: 1, 10: 4}[frames.pop()] if len(frames) == 1 else 0)
    # the start: at the surface, which ArduSub must be told as -1 cm (an altitude of 0 holds the depth)
    assert (wps[0]["frame"], wps[0]["params"][6]) == (3, -0.01)
    assert all(it["params"][6] != 0 for it in nav)


def test_qgc_speed_changes():
    mission, plan = planned("[S: 0, 0] [Mv: 0, 100, 1.5, n, n] [Mv: 0, 100, 1.5, n, n] [Mv: 90, 100, 1, n, n] [E: 0, 0]")
    items = json.loads(to_qgc_plan(mission, plan))["mission"]["items"]
    speeds = [it["params"][1] for it in items if it["command"] == 178]
    assert speeds == [1.5, 1]
    assert all("AltitudeMode" not in it for it in items if it["command"] == 178)


@pytest.mark.parametrize("tokens", [PAPER_1, PAPER_2, MIXED])
def test_kml(tokens):
    mission, plan = planned(tokens)
    root = ET.fromstring(to_kml(mission, plan).encode())
    marks = list(root.iter(f"{KML}Placemark"))
    assert len(marks) == len(mission.commands) + 1
    names = [m.find(f"{KML}name").text for m in marks[:-1]]
    assert names[0].startswith("1 [S:")
    # the path: one line per stretch of one altitude mode; every waypoint on it in order, depth
    # as negative absolute altitude, altitude above the seabed relative to the sea floor
    got = []
    for geom in marks[-1].iter():
        if geom.tag not in (f"{KML}LineString", f"{KML}Point"):
            continue
        mode = geom.find(f"{KML}altitudeMode")
        mode = mode.text if mode is not None else geom.find(f"{GX}altitudeMode").text
        coords = [tuple(map(float, c.split(","))) for c in geom.find(f"{KML}coordinates").text.split()]
        got.append((mode, coords))
    assert all(m in ("absolute", "relativeToSeaFloor") for m, _ in got)
    for (_, before), (_, after) in zip(got, got[1:]):
        assert after[0][:2] == before[-1][:2]  # a stretch starts where the one before it ended, at its own z
    flat = [(m, c) for n, (m, coords) in enumerate(got) for c in (coords[1:] if n else coords)]
    assert flat == [("relativeToSeaFloor" if w.altitude_m is not None else "absolute", (w.lon, w.lat, z_of(w)))
                    for w in plan.waypoints]


def test_kml_seabed_relative_points_are_not_absolute():
    mission, plan = planned("[S: 38.8, -75.1] [Mv: 90, 100, 1, a, 3] [E: 38.8, -75.0988]")
    text = to_kml(mission, plan)
    root = ET.fromstring(text.encode())
    path = list(root.iter(f"{KML}Placemark"))[-1]
    modes = [e.text for e in path.iter() if e.tag.endswith("altitudeMode")]
    assert modes == ["absolute", "relativeToSeaFloor"] and 'xmlns:gx="http://www.google.com/kml/ext/2.2"' in text
    sea_floor = next(e for e in path.iter(f"{KML}LineString") if e.find(f"{GX}altitudeMode") is not None)
    assert [c.split(",")[2] for c in sea_floor.find(f"{KML}coordinates").text.split()] == ["3.0", "3.0", "3.0"]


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
