"""The vessel profile on loopback, every link TLS with passwords under the default-deny access
control list made from the manifest: the planner hands an approved mission to the vehicle
service, which loads it onto the simulated vehicle, starts and aborts it, its state reaching the
page. What the grants allow is what the services need (no network namespaces needed here)."""

from __future__ import annotations

import pytest

from shared.certs import init
from shared.profiles import load
from tests.stack import RunningStack, free_port
from tests.test_vehicle_service import TOKENS
from tests.test_vehicle_system import poll
from tests.vehicle_sim import simulated_vehicle


@pytest.fixture(scope="module")
def secure(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("secure")
    init(tmp / "certs")
    profile = load("vessel", env={"W2W_CERTS": str(tmp / "certs"), "W2W_ROUTER_LISTEN": f"tls/127.0.0.1:{free_port()}",
                                  "W2W_SHORE": f"tls/127.0.0.1:{free_port()}"})  # no shore: translation is not the point
    with simulated_vehicle(time_scale=20) as (sim, url), RunningStack(
            tmp, vessel="sec", env={"W2W_VEHICLE_URL": url}, profile=profile) as stack:
        yield stack, sim


def test_the_vehicle_service_works_under_the_acl_over_tls(secure):
    stack, sim = secure
    assert stack.stack.profile.secure and stack.stack.client_endpoint.startswith("tls/")  # the ACL is on
    poll(stack, lambda v: v["service_running"] and v["state"] and v["state"]["link"] == "ok", 20, "the link up")
    code, draft = stack.call("POST", "/api/plan", {"tokens": TOKENS, "author": "ana"})
    assert code == 200, draft
    assert stack.call("POST", "/api/approve", {"version": draft["version"], "author": "sue"})[0] == 200
    assert stack.call("POST", "/api/upload", {"version": draft["version"], "author": "sue"})[0] == 202
    done = poll(stack, lambda v: v["upload"] and v["upload"]["state"] in ("done", "failed"), 30, "the upload")
    assert done["upload"]["state"] == "done", done["upload"]  # planner -> vehicle query, then status to the UI
    code, body = stack.call("POST", "/api/vehicle/start", {"version": draft["version"], "author": "sue"})
    assert code == 200 and body["accepted"], body  # UI -> vehicle query, its reply back
    poll(stack, lambda v: v["progress"]["state"] == "running" and v["progress"]["mission_item"] >= 2, 20, "flying")
    code, body = stack.call("POST", "/api/vehicle/abort", {"version": draft["version"], "author": "sue"})
    assert code == 200 and sim.mode == "SURFACE", body
    poll(stack, lambda v: v["last_command"]["action"] == "abort", 5, "the abort, published with its author")
