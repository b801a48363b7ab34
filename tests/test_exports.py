"""Every export read back with an independent parser (json, xml.etree, csv, the .waypoints
columns) and compared with the plan; files read back into tokens (``w2w import``) and written
again: .plan -> tokens -> .plan, GeoJSON -> tokens, .waypoints -> tokens; clear refusals."""

import csv
import io
import json
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest
from pyproj import Geod

from services.planner.exports import FORMATS, format_of, import_file
from services.planner.exports.csv_export import to_csv
from services.planner.exports.geojson import from_geojson, to_geojson
from services.planner.exports.kml import to_kml
from services.planner.exports.qgc import from_qgc_plan, read_qgc_plan, to_qgc_plan
from services.planner.exports.waypoints import from_waypoints, to_waypoints
from services.planner.mission_items import NotW2W, home_item, mission_items
from services.planner.pipeline import plan_and_check
from shared.language import parse_mission, print_mission
from tests.conftest import PAPER_1, PAPER_2

KML = "{http://www.opengis.net/kml/2.2}"
GX = "{http://www.google.com/kml/ext/2.2}"
DATA = Path(__file__).parent / "data"
GEOD = Geod(ellps="WGS84")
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


@pytest.mark.parametrize("tokens", [PAPER_1, MIXED])
def test_waypoints_file_is_what_the_uploader_sends(tokens):
    """Mission Planner's QGC WPL 110, read here by splitting its columns: line 0 is home."""
    mission, plan = planned(tokens)
    lines = to_waypoints(mission, plan).splitlines()
    assert lines[0] == "QGC WPL 110"
    sent = [home_item(plan), *mission_items(mission, plan)]
    rows = [ln.split("\t") for ln in lines[1:]]
    assert len(rows) == len(sent)
    for seq, (row, it) in enumerate(zip(rows, sent)):
        assert len(row) == 12 and int(row[0]) == seq and int(row[1]) == (seq == 0) and row[11] == "1"
        assert (int(row[2]), int(row[3])) == (it.frame, it.command)
        assert [float(v) for v in row[4:8]] == pytest.approx(list(it.params), abs=1e-6)
        assert float(row[8]) == pytest.approx(it.lat, abs=5e-7) and float(row[9]) == pytest.approx(it.lon, abs=5e-7)
        assert float(row[10]) == pytest.approx(it.alt, abs=5e-7)


# -- files back into tokens ------------------------------------------------------------------

def same_items(a: list[dict], b: list[dict], tolerance_m: float):
    """Two .plan item lists alike: commands, frames, QGC altitude keys, params (a null param,
    'as it is', reads as 0) and positions within tolerance."""
    assert len(a) == len(b)
    for x, y in zip(a, b):
        assert (x["command"], x["frame"], x.get("AltitudeMode")) == (y["command"], y["frame"], y.get("AltitudeMode"))
        px = [0 if v is None else v for v in x["params"]]
        py = [0 if v is None else v for v in y["params"]]
        assert px[:4] == py[:4] and px[6] == pytest.approx(py[6], abs=1e-9)
        if x["command"] != 178:
            assert GEOD.inv(px[5], px[4], py[5], py[4])[2] <= tolerance_m


@pytest.mark.parametrize("tokens", [PAPER_1, PAPER_2, MIXED])
def test_plan_to_tokens_to_plan(tokens):
    mission, plan = planned(tokens)
    first = to_qgc_plan(mission, plan)
    back = from_qgc_plan(first)
    again = to_qgc_plan(back, plan_and_check(back))
    same_items(json.loads(first)["mission"]["items"], json.loads(again)["mission"]["items"], 0.02)
    assert print_mission(back).startswith(print_mission(parse_mission(tokens)).split("]")[0])  # the same start
    third = from_qgc_plan(again)  # and no error adds up from one round to the next
    same_items(json.loads(again)["mission"]["items"],
               json.loads(to_qgc_plan(third, plan_and_check(third)))["mission"]["items"], 0.02)


def test_a_plan_written_by_qgroundcontrol_to_tokens_and_back():
    """Shaped as QGroundControl saves an ArduSub mission: AltitudeMode, null yaw and AMSL keys."""
    text = (DATA / "qgc_ardusub.plan").read_text()
    mission = from_qgc_plan(text)
    assert print_mission(mission) == ("[S: 38.7969, -75.1538] [Mv: 180, 200, 1, d, 5] [Mv: 90, 300, 1.5, n, n] "
                                      "[Mv: 45, 150, 1.5, a, 3] [E: 38.7971347, -75.1491259]")
    again = json.loads(to_qgc_plan(mission, plan_and_check(mission)))["mission"]["items"]
    same_items(json.loads(text)["mission"]["items"], again, 0.02)


def test_geojson_to_tokens():
    for tokens in (PAPER_1, MIXED):
        mission, plan = planned(tokens)
        assert from_geojson(to_geojson(mission, plan)) == mission  # this export: its own tokens
    line = {"type": "Feature", "properties": {}, "geometry": {"type": "LineString", "coordinates": [
        [-75.1538, 38.7969], [-75.1538, 38.7951], [-75.1515, 38.7951]]}}
    mission = from_geojson(json.dumps(line))
    assert print_mission(mission).startswith("[S: 38.7969, -75.1538] [Mv: 180, 199.8")
    assert [(c.lat_deg, c.lon_deg) for c in (mission.commands[0], mission.commands[-1])] == [
        (38.7969, -75.1538), (38.7951, -75.1515)]
    vertices = [(w.lat, w.lon) for w in plan_and_check(mission).waypoints]
    for (lat, lon), (vlon, vlat) in zip(vertices, line["geometry"]["coordinates"]):
        assert GEOD.inv(lon, lat, vlon, vlat)[2] < 0.02


def test_waypoints_to_tokens():
    mission, plan = planned(MIXED)
    back = from_waypoints(to_waypoints(mission, plan))
    again = [home_item(plan), *mission_items(back, plan_and_check(back))]
    sent = [home_item(plan), *mission_items(mission, plan)]
    assert [(i.command, i.frame, i.params) for i in again] == [(i.command, i.frame, i.params) for i in sent]
    # six decimals of a degree in the file: 11 cm at most
    assert max(GEOD.inv(a.lon, a.lat, b.lon, b.lat)[2] for a, b in zip(sent, again)) < 0.12


def qgc(items: list[dict]) -> str:
    return json.dumps({"fileType": "Plan", "version": 1, "mission": {"version": 2, "items": items}})


def wp(lat, lon, alt=-0.01, frame=3, hold=0, command=16, p3=0):
    return {"type": "SimpleItem", "command": command, "frame": frame, "params": [hold, 0, p3, None, lat, lon, alt]}


EAST_20M = GEOD.fwd(-75.1, 38.801, 90, 20)[0]  # 20 m east of (38.801, -75.1)


@pytest.mark.parametrize("items, fragment", [
    ([wp(38.8, -75.1), {"type": "ComplexItem", "complexItemType": "survey"}],
     "item 2: QGroundControl's survey pattern has no W2W command"),
    ([wp(38.8, -75.1), wp(38.8, -75.1, command=21)], r"item 2 \(NAV_LAND\) has no W2W command"),
    ([wp(38.8, -75.1), wp(38.801, -75.1, hold=5), wp(38.802, -75.1)], "hold of 5 s"),
    ([wp(38.8, -75.1), wp(38.801, -75.1, alt=-20, frame=0)], "above mean sea level"),
    ([wp(38.8, -75.1), wp(38.801, -75.1, alt=3)], "3 m above the surface"),
    ([wp(38.8, -75.1), wp(38.801, -75.1, alt=-2, frame=10)], "below the seabed"),
    ([wp(38.8, -75.1), wp(38.801, -75.1), {**wp(38.801, -75.1, command=18, p3=20), "params": [1, 0, 20, 0, 38.803, -75.1, -0.01]}],
     "centred .* from where the vehicle is"),
    ([wp(38.8, -75.1), wp(38.801, -75.1), wp(38.801, EAST_20M), {**wp(38.801, -75.1), "command": 18,
                                                                  "params": [1, 0, 20, 0, 38.801, -75.1, -0.01]}],
     "item 3 .* entered on bearing 90° from its centre, the leg before it arrives on 0°"),
    ([wp(38.8, -75.1), {**wp(38.8, -75.1), "AltitudeMode": 3}], "calculated above terrain"),
    ([wp(38.8, -75.1), wp(None, None)], "no position"),
    ([wp(38.8, -75.1), wp(38.801, -75.1, alt=None)], "no altitude"),
    ([wp(38.8, -75.1)], "no waypoint after its start"),
])
def test_plans_that_do_not_map_onto_w2w_are_refused_saying_why(items, fragment):
    with pytest.raises(NotW2W, match=fragment):
        from_qgc_plan(qgc(items))


def test_not_a_plan_and_geojson_that_is_no_path():
    with pytest.raises(NotW2W, match="not a QGroundControl plan"):
        read_qgc_plan('{"fileType": "GeoFence"}')
    area = {"type": "Polygon", "coordinates": [[[0, 0], [1, 0], [1, 1], [0, 0]]]}
    with pytest.raises(NotW2W, match="an area, not a path"):
        from_geojson(json.dumps(area))
    deep = {"type": "LineString", "coordinates": [[-75.1, 38.8, -5], [-75.1, 38.81, -5]]}
    with pytest.raises(NotW2W, match="above the WGS 84 ellipsoid, not a depth"):
        from_geojson(json.dumps(deep))
    mission, plan = planned(PAPER_1)
    edited = json.loads(to_geojson(mission, plan))
    edited["features"][-1]["geometry"]["coordinates"][3][1] += 0.001
    with pytest.raises(NotW2W, match="vertex 4 is 1.* m from where its tokens put it"):
        from_geojson(json.dumps(edited))


def test_the_registry_names_each_format_once():
    assert set(FORMATS) == {"geojson", "qgc", "waypoints", "kml", "csv"}
    assert {f.suffix for f in FORMATS.values()} == {".geojson", ".plan", ".waypoints", ".kml", ".csv"}
    assert format_of("m.plan").name == "qgc" and format_of("M.GeoJSON").name == "geojson"
    with pytest.raises(NotW2W, match="cannot tell its format"):
        format_of("m.kml")
    mission, plan = planned(PAPER_2)
    for name in ("geojson", "qgc", "waypoints"):
        f = FORMATS[name]
        assert f.read(f.write(mission, plan)).commands[0] == mission.commands[0]


def test_import_file_picks_the_reader_by_suffix(tmp_path):
    mission, plan = planned(PAPER_2)
    p = tmp_path / "m.plan"
    p.write_text(FORMATS["qgc"].write(mission, plan))
    assert print_mission(import_file(p)) == print_mission(from_qgc_plan(p.read_text()))
