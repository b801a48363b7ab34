"""Every check fires on a crafted bad mission and stays quiet on good ones."""

import json
import re

import pytest
from pyproj import Geod

from services.planner.geofence import Geofence, load_geofence
from services.planner.pipeline import plan_and_check
from services.planner.profile import ProfileError, load_profile
from tests.conftest import PAPER_1, PAPER_2

S, E = "[S: 38.8, -75.1]", "[E: 38.8, -75.1]"


def codes(tokens, **kw):
    """The first check of each code."""
    found = {}
    for c in plan_and_check(tokens, **kw).checks:
        found.setdefault(c.code, c)
    return found


@pytest.mark.parametrize("middle, code, level, fragment", [
    ("[Mv: 360, 10, 1, n, n]", "RANGE_BEARING", "error", "bearing 360°"),
    ("[Mv: 90, 0, 1, n, n]", "RANGE_DISTANCE", "error", "distance 0 m"),
    ("[Mv: 90, -10, 1, n, n]", "RANGE_DISTANCE", "error", "distance -10 m"),
    ("[Mv: 90, 10, 0, n, n]", "RANGE_SPEED", "error", "speed 0 m/s"),
    ("[Mv: 90, 10, 1, n, n] [Tr: left, 0, 10, n, n]", "RANGE_SPACING", "error", "spacing 0 m"),
    ("[Mv: 90, 10, 1, n, n] [Tr: left, 10, -1, n, n]", "RANGE_EXTENT", "error", "extent -1 m"),
    ("[Mv: 90, 10, 1, n, n] [Tr: left, 50, 10, n, n]", "RANGE_SPACING_EXTENT", "error", "spacing 50 m is larger"),
    ("[Cr: 0, 10, cw, n, n]", "RANGE_TURNS", "error", "turns 0"),
    ("[Sp: 2, 0, cw, n, n]", "RANGE_RADIUS", "error", "radius 0 m"),
    ("[Az: d, -3]", "RANGE_Z", "error", "-3 m"),
    ("[Tr: left, 10, 100, n, n]", "STRUCTURE_TRACK_WITHOUT_LEG", "error", "preceding move"),
    ("[Az: d, 301]", "VEHICLE_MAX_DEPTH", "error", "depth 301 m exceeds"),
    ("[Mv: 0, 10, 1, a, 0.5]", "VEHICLE_MIN_ALTITUDE", "error", "altitude 0.5 m"),
    ("[Mv: 0, 10, 3, n, n]", "VEHICLE_MAX_SPEED", "error", "speed 3 m/s exceeds"),
    ("[Mv: 0, 10, 0.2, n, n]", "VEHICLE_MIN_SPEED", "error", "speed 0.2 m/s is below"),
    ("[Mv: 0, 6000, 1, n, n]", "VEHICLE_MAX_LEG", "error", "leg of 6000 m"),
    ("[Cr: 1, 3, cw, n, n]", "VEHICLE_TURN_RADIUS", "error", "radius 3 m is tighter"),
    ("[Mv: 0, 100, 1, n, n] [Tr: right, 6, 60, n, n]", "VEHICLE_TRACK_TURN", "warning", "spacing 6 m"),
    ("[Mv: 0, 1000, 1, n, n]", "END_FAR", "warning", "the end is 1000"),
    ("[Cr: 100, 200, cw, n, n]", "VEHICLE_ENDURANCE", "error", "estimated duration"),
])
def test_each_check_fires(middle, code, level, fragment):
    found = codes(f"{S} {middle} {E}")
    assert code in found, found
    c = found[code]
    assert c.level == level and fragment in c.message
    if c.command is not None:
        assert c.message.startswith(f"command {c.command + 1} [")


@pytest.mark.parametrize("tokens, code", [
    ("[S: 91, 0] [E: 0, 0]", "RANGE_LATITUDE"),
    ("[S: 0, -181] [E: 0, 0]", "RANGE_LONGITUDE"),
    ("[Mv: 0, 10, 1, n, n] [E: 0, 0]", "STRUCTURE_NO_START"),
    ("[S: 0, 0] [Mv: 0, 10, 1, n, n]", "STRUCTURE_NO_END"),
    ("[Mv: 0, 10, 1, n, n] [S: 0, 0] [E: 0, 0]", "STRUCTURE_START_NOT_FIRST"),
    ("[S: 0, 0] [E: 0, 0] [Mv: 0, 10, 1, n, n]", "STRUCTURE_END_NOT_LAST"),
    ("[S: 0, 0] [S: 0, 0] [E: 0, 0]", "STRUCTURE_EXTRA_START"),
    ("[S: 0, 0] [E: 0, 0] [E: 0, 0]", "STRUCTURE_EXTRA_END"),
])
def test_structure_and_coordinate_checks(tokens, code):
    assert code in codes(tokens)


def test_end_far_is_configurable(tmp_path):
    text = load_profile().model_dump()
    text["end_far_m"] = 2000.0
    path = tmp_path / "v.toml"
    path.write_text("\n".join(f"{k} = {json.dumps(v)}" for k, v in text.items()))
    assert "END_FAR" not in codes(f"{S} [Mv: 0, 1000, 1, n, n] {E}", profile=load_profile(path))


def test_good_missions_are_quiet():
    assert plan_and_check(PAPER_1).checks == ()
    # the paper's second mission ends 2.6 km from its last leg: only that warning
    assert [c.code for c in plan_and_check(PAPER_2).checks] == ["END_FAR"]
    assert plan_and_check(f"{S} [Az: d, 10] [Mv: 90, 300, 1.5, n, n] [Tr: left, 20, 100, n, n] "
                          f"[Cr: 2, 20, ccw, a, 3] [Sp: 3, 30, cw, d, 6] [E: 38.8, -75.0965]").checks == ()


def _fence(tmp_path, ring, kind="Feature"):
    geom = {"type": "Polygon", "coordinates": [ring]}
    obj = {"type": "Feature", "geometry": geom, "properties": {}} if kind == "Feature" else geom
    path = tmp_path / "fence.geojson"
    path.write_text(json.dumps(obj))
    return load_geofence(path)


def test_geofence(tmp_path):
    box = [[-75.2, 38.7], [-75.0, 38.7], [-75.0, 38.9], [-75.2, 38.9], [-75.2, 38.7]]
    inside = plan_and_check(PAPER_1, geofence=_fence(tmp_path, box))
    assert "GEOFENCE_OUTSIDE" not in {c.code for c in inside.checks}
    tight = [[-75.16, 38.796], [-75.15, 38.796], [-75.15, 38.80], [-75.16, 38.80], [-75.16, 38.796]]
    out = codes(PAPER_1, geofence=_fence(tmp_path, tight, kind="Polygon"))
    assert out["GEOFENCE_OUTSIDE"].level == "error" and out["GEOFENCE_OUTSIDE"].command is not None


GEOD = Geod(ellps="WGS84")
ORIGIN = (38.8, -75.1)  # lat, lon of the local grid's (0, 0)


def at(east_m: float, north_m: float) -> tuple[float, float]:
    """(lon, lat) of a point east and north of ORIGIN, as a GeoJSON ring writes it."""
    lon, lat, _ = GEOD.fwd(ORIGIN[1], ORIGIN[0], 90, east_m)
    lon, lat, _ = GEOD.fwd(lon, lat, 0, north_m)
    return lon, lat


def outside_m(check) -> float:
    return float(re.search(r"goes ([0-9.]+) m outside", check.message).group(1))


# A U open to the north: arms 300 m wide with a 1,000 m gap between them, on a 300 m base.
U_AREA = [at(*p) for p in [(0, 0), (1600, 0), (1600, 1500), (1300, 1500), (1300, 300), (300, 300),
                           (300, 1500), (0, 1500), (0, 0)]]


def test_a_leg_across_the_gap_of_a_u_shaped_area_is_outside_though_its_ends_are_in():
    fence = Geofence([[U_AREA]])
    (lon0, lat0), (lon1, lat1) = at(150, 1300), at(1450, 1300)
    _, _, leg = GEOD.inv(lon0, lat0, lon1, lat1)
    tokens = f"[S: {lat0:.7f}, {lon0:.7f}] [Mv: 90, {leg:.1f}, 1, n, n] [E: {lat1:.7f}, {lon1:.7f}]"
    found = codes(tokens, geofence=fence)
    check = found["GEOFENCE_OUTSIDE"]
    assert check.level == "error" and check.command == 1 and check.message.startswith("command 2 [Mv: 90, 1299.8")
    # the gap's middle is 500 m from either arm (and 1,000 m from the base); the gap is 1,000 m wide
    assert abs(outside_m(check) - 500) < 1, check.message
    assert abs(float(re.search(r"; ([0-9.]+) m of it outside", check.message).group(1)) - 1000) < 1
    # the waypoints alone are all inside: the old per-waypoint check passed this mission
    assert all(fence.contains(w.lat, w.lon) for w in plan_and_check(tokens).waypoints)


def test_a_leg_along_the_base_of_the_u_stays_inside():
    (lon0, lat0), (lon1, lat1) = at(150, 150), at(1450, 150)
    _, _, leg = GEOD.inv(lon0, lat0, lon1, lat1)
    tokens = f"[S: {lat0:.7f}, {lon0:.7f}] [Mv: 90, {leg:.1f}, 1, n, n] [E: {lat1:.7f}, {lon1:.7f}]"
    assert "GEOFENCE_OUTSIDE" not in codes(tokens, geofence=Geofence([[U_AREA]]))


def test_legs_are_geodesics_not_straight_lines_in_lon_lat():
    """At 70° N a 5 km leg due east between two points of one parallel bows about 1.35 m north of
    it: an area whose north edge is that parallel plus 0.5 m holds both ends, not the leg."""
    lat = 70.0
    lon1, lat1, _ = GEOD.fwd(20.0, lat, 90, 5000)  # a geodesic heading east ends a little south
    lat1 = lat  # the same parallel, so the straight lon/lat line between them is the parallel
    mid_lon, mid_lat = GEOD.npts(20.0, lat, lon1, lat1, 1)[0]
    _, _, bulge = GEOD.inv(mid_lon, lat, mid_lon, mid_lat)
    north = GEOD.fwd(20.0, lat, 0, 0.5)[1]
    box = [(19.9, 69.9), (lon1 + 0.1, 69.9), (lon1 + 0.1, north), (19.9, north), (19.9, 69.9)]
    fence = Geofence([[box]])
    assert fence.contains(lat, 20.0) and fence.contains(lat1, lon1)
    out = fence.excursion([lat, lat1], [20.0, lon1])
    assert out is not None and abs(out.outside_m - (bulge - 0.5)) < 0.05, (out, bulge)


def test_holes_and_invalid_areas(tmp_path):
    outer = [at(*p) for p in [(0, 0), (1000, 0), (1000, 1000), (0, 1000), (0, 0)]]
    hole = [at(*p) for p in [(400, 400), (600, 400), (600, 600), (400, 600), (400, 400)]]
    fence = Geofence([[outer, hole]])
    assert fence.excursion(*zip(*[(lat, lon) for lon, lat in (at(100, 500), at(900, 500))])).outside_m == \
        pytest.approx(100, abs=1)  # through the hole: 100 m from its edge at its middle
    bow_tie = [at(*p) for p in [(0, 0), (100, 100), (100, 0), (0, 100), (0, 0)]]
    with pytest.raises(ProfileError, match="not a valid area.*Self-intersection"):
        Geofence([[bow_tie]], "tie.geojson")


@pytest.mark.parametrize("content, fragment", [
    ("max_depth_m = ", "not valid TOML"),
    ("max_depth_m = -5", "max_depth_m"),
    ("nonsense = 1", "nonsense"),
])
def test_bad_profiles_are_refused_with_the_reason(tmp_path, content, fragment):
    path = tmp_path / "bad.toml"
    base = load_profile().model_dump()
    lines = [f"{k} = {json.dumps(v)}" for k, v in base.items() if not content.startswith(k + " ")]
    path.write_text("\n".join(lines + [content]))
    with pytest.raises(ProfileError, match=fragment):
        load_profile(path)


def test_bad_geofence_files(tmp_path):
    p = tmp_path / "f.geojson"
    p.write_text("{not json")
    with pytest.raises(ProfileError, match="not valid JSON"):
        load_geofence(p)
    p.write_text(json.dumps({"type": "Point", "coordinates": [0, 0]}))
    with pytest.raises(ProfileError, match="not a Polygon"):
        load_geofence(p)
    with pytest.raises(ProfileError, match="cannot read"):
        load_geofence(tmp_path / "missing.geojson")
