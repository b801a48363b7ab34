"""What the planner computes for drawing and the page's figures: per-command legs and times, the
vehicle's limits and endurance use, the operating area and home; and the UI's editor routes
(the language's layout with units, the geodesic a map drag asks for)."""

from __future__ import annotations

import json

import pytest
from fastapi.testclient import TestClient
from pyproj import Geod

from services.planner.geofence import Geofence
from services.planner.geometry import plan_legs
from services.planner.pipeline import plan_and_check
from services.planner.profile import load_profile
from services.ui.app import UISettings, create_app
from shared.bus import MemoryBus, MemoryHub
from shared.language import COMMANDS
from shared.messages import Draft
from shared.plan import Plan
from tests.conftest import PAPER_1

GEOD = Geod(ellps="WGS84")
AREA = [(-75.1565, 38.7940), (-75.1500, 38.7940), (-75.1500, 38.7990), (-75.1565, 38.7990), (-75.1565, 38.7940)]
HOLE = [(-75.1530, 38.7960), (-75.1520, 38.7960), (-75.1520, 38.7965), (-75.1530, 38.7960)]


def test_legs_add_up_to_the_plan_and_carry_speed_and_eta():
    plan = plan_and_check("[S: 38.7969, -75.1538] [Mv: 90, 100, 2, n, n] [Mv: 0, 50, 0.5, d, 10] "
                          "[Cr: 1, 10, cw, n, n] [E: 38.7969, -75.1538]")
    legs = plan.legs
    assert [leg.command for leg in legs] == [0, 1, 2, 3, 4]
    assert legs[0].length_m == 0 and legs[0].eta_s == 0
    assert legs[1].length_m == pytest.approx(100, abs=1e-6) and legs[1].speed_mps == 2
    assert legs[1].duration_s == pytest.approx(50, abs=1e-6)
    # diving 10 m on the way lengthens the leg: hypot(50, 10) at 0.5 m/s
    assert legs[2].duration_s == pytest.approx((50 ** 2 + 10 ** 2) ** 0.5 / 0.5, rel=1e-9)
    assert sum(leg.length_m for leg in legs) == pytest.approx(plan.stats.path_length_m, rel=1e-12)
    assert legs[-1].eta_s == pytest.approx(plan.stats.duration_s, rel=1e-12)
    assert all(b.eta_s == pytest.approx(a.eta_s + b.duration_s) for a, b in zip(legs, legs[1:]))
    assert plan_legs(plan) == legs


def test_unplaced_commands_have_no_leg_and_an_empty_plan_none():
    plan = plan_and_check("[S: 38.7969, -75.1538] [Mv: 90, -5, 1, n, n] [E: 38.7969, -75.1538]")
    assert [leg.command for leg in plan.legs] == [0, 2]
    assert plan_and_check("[Mv: 90, 10, 1, n, n]").legs == ()


def test_the_vehicle_envelope_is_the_profiles_limits_and_endurance_use():
    profile = load_profile()
    plan = plan_and_check(PAPER_1, profile)
    env = plan.vehicle
    assert (env.max_depth_m, env.min_altitude_m, env.endurance_s) == (300, 1, 36000)
    assert env.usable_endurance_s == profile.usable_endurance_s == 28800
    assert env.endurance_used == pytest.approx(plan.stats.duration_s / 28800)


def test_area_and_home_are_carried_for_drawing():
    fence = Geofence([[AREA, HOLE]])
    plan = plan_and_check(PAPER_1, geofence=fence)
    assert [(r.polygon, r.hole) for r in plan.area] == [(0, False), (0, True)]
    assert list(zip(plan.area[0].lon, plan.area[0].lat)) == AREA
    assert (plan.home.lat, plan.home.lon) == (38.7969, -75.1538)
    assert plan_and_check(PAPER_1).area == ()


def test_plans_saved_before_these_fields_still_read():
    old = plan_and_check(PAPER_1).model_dump(mode="json")
    for k in ("legs", "vehicle", "area", "home"):
        old.pop(k)
    plan = Plan.model_validate(old)
    assert plan.legs == () and plan.vehicle is None and plan.home is None
    draft = Draft(vessel="v", version=1, tokens=PAPER_1, author="a", plan=plan)
    assert Draft.model_validate_json(draft.model_dump_json()) == draft


@pytest.fixture
def client():
    bus = MemoryBus("v", MemoryHub())
    with TestClient(create_app(UISettings(vessel="v"), bus=bus), base_url="http://127.0.0.1:8000") as c:
        yield c
    bus.close()


def test_the_editor_layout_is_the_languages_with_units_from_the_names(client):
    r = client.get("/api/editor")
    assert r.status_code == 200
    body = r.json()
    commands = {c["symbol"]: c for c in body["commands"]}
    assert list(commands) == list(COMMANDS)
    for symbol, spec in COMMANDS.items():
        assert [(f["name"], f["kind"]) for f in commands[symbol]["fields"]] == list(spec.layout)
    mv = {f["name"]: f for f in commands["Mv"]["fields"]}
    assert (mv["bearing_deg"]["unit"], mv["distance_m"]["unit"], mv["speed_mps"]["unit"]) == ("°", "m", "m/s")
    assert mv["z_mode"]["choices"] == ["d", "a", "n"] and mv["distance_m"]["label"] == "distance"
    assert {f["name"]: f for f in commands["Tr"]["fields"]}["side"]["choices"] == ["left", "right"]
    assert body["text_max_chars"] == 4000
    assert [s for s, c in commands.items() if c["starts"]] == ["S"] and [s for s, c in commands.items() if c["ends"]] == ["E"]
    assert [s for s, c in commands.items() if c["leg"]] == ["Mv"]
    assert [s for s, c in commands.items() if c["position"]] == ["S", "E"]
    # every template is a command the planner takes
    plan_and_check(" ".join(c["template"] for c in body["commands"]))


def test_the_geodesic_for_a_drag_is_the_ellipsoids(client):
    r = client.get("/api/geodesic", params={"from_lat": 38.7969, "from_lon": -75.1538, "to_lat": 38.79, "to_lon": -75.15})
    assert r.status_code == 200
    az, _, dist = GEOD.inv(-75.1538, 38.7969, -75.15, 38.79)
    assert r.json() == pytest.approx({"bearing_deg": az % 360, "distance_m": dist})
    same = client.get("/api/geodesic", params={"from_lat": 1, "from_lon": 2, "to_lat": 1, "to_lon": 2}).json()
    assert same["distance_m"] == 0 and 0 <= same["bearing_deg"] < 360
    bad = client.get("/api/geodesic", params={"from_lat": 91, "from_lon": 0, "to_lat": 0, "to_lon": 0})
    assert bad.status_code == 422 and "from_lat" in bad.json()["detail"]
    assert client.get("/api/geodesic", params={"from_lat": "nan", "from_lon": 0, "to_lat": 0, "to_lon": 0}).status_code == 422
    assert json.loads(client.get("/openapi.json").text)["paths"]["/api/geodesic"]


def test_the_editor_routes_need_a_signed_in_viewer_where_sign_in_is_on(tmp_path):
    from services.ui.auth import add_user

    users = tmp_path / "users.txt"
    add_user(users, "vic", "viewer", "viewer-pass-1")
    bus = MemoryBus("v", MemoryHub())
    try:
        with TestClient(create_app(UISettings(vessel="v", users=users), bus=bus), base_url="http://127.0.0.1:8000") as c:
            assert c.get("/api/editor").status_code == 401
            assert c.get("/api/geodesic", params={"from_lat": 0, "from_lon": 0, "to_lat": 0, "to_lon": 1}).status_code == 401
            assert c.post("/api/login", json={"name": "vic", "password": "viewer-pass-1"}).status_code == 200
            assert c.get("/api/editor").status_code == 200
    finally:
        bus.close()
