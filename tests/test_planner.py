"""The planner against independent geodesic inverses (pyproj Geod.inv), per §3 of the spec."""

import math

import pytest
from pyproj import Geod

from services.planner.geometry import MAX_CHORD_DEVIATION_M, plan_mission
from services.planner.pipeline import plan_and_check
from shared.language import parse_mission
from tests.conftest import PAPER_1, PAPER_2

G = Geod(ellps="WGS84")


def inv(a, b):
    az, _, dist = G.inv(a.lon, a.lat, b.lon, b.lat)
    return az % 360, dist


def by_command(plan):
    out = {}
    for w in plan.waypoints:
        out.setdefault(w.command, []).append(w)
    return out


def ang_diff(a, b):
    return abs((a - b + 180) % 360 - 180)


def test_paper_mission_1_geometry():
    plan = plan_mission(parse_mission(PAPER_1))
    wp = by_command(plan)
    start = wp[0][0]
    assert (start.lat, start.lon, start.depth_m) == (38.7969, -75.1538, 0.0)
    # circle: centred on the start, entered on the current bearing (0), one full turn clockwise
    circle = wp[1]
    az0, d0 = inv(start, circle[0])
    assert ang_diff(az0, 0) < 1e-6 and d0 == pytest.approx(10, abs=1e-6)
    assert inv(circle[0], circle[-1])[1] < 1e-6  # exit at the entry point
    for w in circle:
        assert inv(start, w)[1] == pytest.approx(10, abs=1e-6)
        assert w.altitude_m == 1 and w.depth_m is None
    swept = sum((inv(start, b)[0] - inv(start, a)[0]) % 360 for a, b in zip(circle, circle[1:]))
    assert swept == pytest.approx(360, abs=1e-6)  # clockwise: azimuth increases
    # three moves south, the first from the centre
    prev = start
    for index, dist in ((2, 30), (3, 10), (4, 100)):
        (w,) = wp[index]
        az, d = inv(prev, w)
        assert ang_diff(az, 180) < 1e-6 and d == pytest.approx(dist, abs=1e-6)
        assert w.speed_mps == 1
        prev = w
    # track left 100 at 14: round(100/14) = 7 lines of 100 m (the last leg), shifted east
    track = wp[5]
    assert len(track) == 14
    pos = prev
    expected_line = 180
    for k in range(7):
        shift, line = track[2 * k], track[2 * k + 1]
        az, d = inv(pos, shift)
        assert ang_diff(az, 90) < 1e-3 and d == pytest.approx(14, abs=1e-6)
        expected_line = (expected_line + 180) % 360
        az, d = inv(shift, line)
        assert ang_diff(az, expected_line) < 1e-3 and d == pytest.approx(100, abs=1e-6)
        pos = line
    (end,) = wp[6]
    assert (end.lat, end.lon) == (38.7968, -75.1535)


def test_paper_mission_2_geometry():
    plan = plan_mission(parse_mission(PAPER_2))
    wp = by_command(plan)
    (s,), (m1,), (az1,), (m2,), (m3,) = wp[0], wp[1], wp[2], wp[3], wp[4]
    assert inv(s, m1)[1] == pytest.approx(30, abs=1e-6) and m1.depth_m == 0
    assert (az1.lat, az1.lon, az1.depth_m) == (m1.lat, m1.lon, 7.5)  # adjust: same place, new depth
    assert inv(az1, m2)[1] == pytest.approx(30, abs=1e-6) and m2.depth_m == 7.5
    az, d = inv(m2, m3)
    assert ang_diff(az, 90) < 1e-6 and d == pytest.approx(120, abs=1e-6)
    # track right 100 at 100 after heading east: one line, shifted south 100 m, run west 120 m
    shift, line = wp[5]
    az, d = inv(m3, shift)
    assert ang_diff(az, 180) < 1e-3 and d == pytest.approx(100, abs=1e-6)
    az, d = inv(shift, line)
    assert ang_diff(az, 270) < 1e-3 and d == pytest.approx(120, abs=1e-6)
    (m4,) = wp[6]
    az, d = inv(line, m4)
    assert ang_diff(az, 0) < 1e-6 and d == pytest.approx(100, abs=1e-6)
    # track right 120 at 120 after heading north: one line of 100 m (last leg), shifted east 120 m
    shift, line = wp[7]
    az, d = inv(m4, shift)
    assert ang_diff(az, 90) < 1e-3 and d == pytest.approx(120, abs=1e-6)
    az, d = inv(shift, line)
    assert ang_diff(az, 180) < 1e-3 and d == pytest.approx(100, abs=1e-6)
    (m5,) = wp[8]
    assert ang_diff(inv(line, m5)[0], 180) < 1e-6
    (az2,) = wp[9]
    assert az2.depth_m == 2 and (az2.lat, az2.lon) == (m5.lat, m5.lon)
    (end,) = wp[10]
    assert (end.lat, end.lon, end.depth_m) == (38.867, -75.1642, 2)
    assert [w.command for w in plan.waypoints] == sorted(w.command for w in plan.waypoints)


def test_ripple_circles_are_concentric_and_sampled_within_half_a_metre():
    plan = plan_mission(parse_mission("[S: 26.7, -80] [Cr: 1, 20, cw, d, 5] [Cr: 2, 40, ccw, d, 10] [E: 26.7, -80]"))
    wp = by_command(plan)
    centre = wp[0][0]
    for index, radius in ((1, 20), (2, 40)):
        ring = wp[index]
        for a, b in zip(ring, ring[1:]):
            assert inv(centre, a)[1] == pytest.approx(radius, abs=1e-6)
            # the chord's midpoint is where the path strays furthest from the arc
            az, d = inv(a, b)
            mlon, mlat, _ = G.fwd(a.lon, a.lat, az, d / 2)
            _, _, from_centre = G.inv(centre.lon, centre.lat, mlon, mlat)
            assert radius - from_centre <= MAX_CHORD_DEVIATION_M
    assert plan.position_after(1) == plan.position_after(2) == (26.7, -80)
    ccw = wp[2]
    step = (inv(centre, ccw[1])[0] - inv(centre, ccw[0])[0]) % 360
    assert step > 180  # counter-clockwise: azimuth decreases


def test_spiral_grows_from_centre_to_radius():
    plan = plan_mission(parse_mission("[S: 39.1, -74.7] [Mv: 90, 50, 1, n, n] [Sp: 3, 30, ccw, d, 6] [E: 39.1003, -74.6996]"))
    wp = by_command(plan)
    centre = wp[1][0]
    spiral = wp[2]
    dists = [inv(centre, w)[1] for w in spiral]
    assert dists[0] == pytest.approx(0, abs=1e-6) and dists[-1] == pytest.approx(30, abs=1e-6)
    assert all(b >= a - 1e-9 for a, b in zip(dists, dists[1:]))
    swept = sum((inv(centre, a)[0] - inv(centre, b)[0]) % 360 for a, b in zip(spiral[1:], spiral[2:]))
    first_step = (90 - inv(centre, spiral[1])[0]) % 360  # the first sample sits on the centre: no azimuth
    assert swept + first_step == pytest.approx(3 * 360, abs=1e-6)
    assert all(w.depth_m == 6 for w in spiral)
    assert ang_diff(inv(centre, spiral[-1])[0], 90) < 1e-3  # ends on the bearing it started from, 3 turns later


def test_stats():
    plan = plan_mission(parse_mission("[S: 0, 0] [Mv: 90, 1000, 2, d, 10] [Az: a, 3] [E: 0, 0]"))
    s = plan.stats
    assert s.waypoint_count == 4
    assert s.path_length_m == pytest.approx(2000, rel=1e-6)
    assert s.duration_s == pytest.approx(math.hypot(1000, 10) / 2 + 1000, rel=1e-6)
    assert s.depth_range_m == (0, 10) and s.altitude_range_m == (3, 3)
    assert s.bbox.min_lon == 0 and s.bbox.max_lon == pytest.approx(0.0089831, abs=1e-6)


def test_invalid_commands_are_not_placed_but_do_not_crash():
    plan = plan_and_check("[S: 95, 0] [Mv: 90, -5, 1, n, n] [Tr: left, 1, 2, n, n] [E: 0, 0]")
    assert plan.waypoints == () and plan.has_errors


def test_track_without_leg_is_reported_and_skipped():
    plan = plan_and_check("[S: 0, 0] [Tr: left, 10, 100, n, n] [E: 0, 0.001]")
    assert [w.command for w in plan.waypoints] == [0, 2]
    assert "STRUCTURE_TRACK_WITHOUT_LEG" in {c.code for c in plan.checks}
