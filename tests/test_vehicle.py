"""The MAVLink uploader against the simulated vehicle, including the failures MockLink injects."""

import pytest

from services.planner.mission_items import home_item, mission_items
from services.planner.pipeline import plan_and_check
from services.planner.vehicle.mavlink import MAVLinkVehicle
from services.planner.vehicle.base import VehicleError
from shared.language import parse_mission
from tests.conftest import PAPER_1, PAPER_2
from tests.stack import free_port
from tests.vehicle_sim import SimVehicle, simulated_vehicle


def items_for(tokens):
    mission = parse_mission(tokens)
    plan = plan_and_check(mission)
    return [home_item(plan), *mission_items(mission, plan)]


@pytest.fixture
def vehicle(request):
    with simulated_vehicle(**getattr(request, "param", {})) as (sim, url):
        link = MAVLinkVehicle(url)
        link.connect(timeout_s=10)
        yield sim, link
        link.close()


@pytest.mark.parametrize("vehicle", [{}, {"legacy_requests": True}], indirect=True, ids=["request_int", "legacy"])
@pytest.mark.parametrize("tokens", [PAPER_1, PAPER_2], ids=["paper1", "paper2"])
def test_upload_round_trips_intact(vehicle, tokens):
    sim, link = vehicle
    items = items_for(tokens)
    progress = []
    result = link.upload(items, progress.append)
    assert result.ok, result
    assert result.result == "MAV_MISSION_ACCEPTED" and result.items == len(items)
    assert len(sim.stored) == len(items)
    assert progress[-1].stage == "verifying" and progress[-1].done == len(items)
    assert sim.heartbeats_from_gcs >= 1
    link.poll(0.3)  # its position comes at 5 Hz
    assert link.status().lat == pytest.approx(38.8)


@pytest.mark.parametrize("vehicle, code, fragment", [
    ({"failure": "no_count_reply"}, "TIMEOUT", "no answer to MISSION_COUNT after 5 retries"),
    ({"failure": "wrong_sequence"}, "BAD_SEQUENCE", "asked for item"),
    ({"failure": "error_ack"}, "MAV_MISSION_NO_SPACE", "refused the mission: MAV_MISSION_NO_SPACE"),
    ({"failure": "corrupt_store"}, "MISMATCH", "item 3: altitude"),
], indirect=["vehicle"], ids=["no_count_reply", "wrong_sequence", "error_ack", "corrupt_store"])
def test_failures_are_specific_and_never_uploaded(vehicle, code, fragment):
    sim, link = vehicle
    link.ack_timeout_s = 0.2  # keep the timeout case short; the protocol is the same
    result = link.upload(items_for(PAPER_1))
    assert not result.ok
    assert result.result == code and fragment in result.message, result


@pytest.mark.parametrize("vehicle", [{"failure": "drop_item"}, {"slow_s": 0.3}], indirect=True, ids=["dropped", "slow"])
def test_dropped_item_and_slow_vehicle_still_succeed(vehicle):
    sim, link = vehicle
    result = link.upload(items_for(PAPER_1))
    assert result.ok, result
    if sim.failure == "drop_item":
        assert sim.requests_seen.count(2) == 2  # asked again, answered again


def test_clear_start_and_bad_addresses(vehicle):
    sim, link = vehicle
    assert link.upload(items_for(PAPER_1)).ok
    with pytest.raises(VehicleError, match="refused MAV_CMD_MISSION_START: MAV_RESULT_FAILED"):
        link.start()  # ArduSub starts a mission only when armed
    link.arm()
    link.start()
    assert sim.armed and sim.mode == "AUTO"
    link.clear()
    assert len(sim.stored) == 1
    with pytest.raises(VehicleError, match="not a vehicle address"):
        MAVLinkVehicle("http://nope")


def test_no_vehicle_there():
    link = MAVLinkVehicle(f"tcp:127.0.0.1:{free_port()}")
    with pytest.raises(VehicleError):
        link.connect(timeout_s=1)


def test_cli_upload(tmp_path):
    import subprocess
    import sys

    from tests.conftest import ROOT

    with simulated_vehicle() as (_sim, url):
        r = subprocess.run([sys.executable, "-m", "services.cli", "upload", "--tokens", PAPER_2, "--to", url],
                           cwd=ROOT, capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    assert "MAV_MISSION_ACCEPTED" in r.stdout and "uploaded and verified" in r.stdout
    assert "END_FAR" in r.stderr  # the warning is shown, and does not block
    r = subprocess.run([sys.executable, "-m", "services.cli", "upload", "--tokens",
                        "[S: 38.8, -75.1] [Az: d, 400] [E: 38.8, -75.1]", "--to", "tcp:127.0.0.1:1"],
                       cwd=ROOT, capture_output=True, text=True, timeout=60)
    assert r.returncode == 1 and "not uploaded" in r.stderr


def test_upload_through_the_planner_and_the_vehicle_service_on_the_bus(tmp_path):
    """The planner vouches for the approved version and hands it to the vehicle service, which
    owns the link: refusal until approved, then progress to done, with the author."""
    import threading

    from services.vehicle.node import VehicleSettings, wire
    from shared.bus import MemoryBus, MemoryHub
    from shared.messages import ApproveRequest, ApproveReply, PlanReply, PlanRequest, UploadRequest, UploadStatus
    from tests.planner_util import planner_on

    port = free_port()
    sim = SimVehicle(port)
    sim.start()
    sim.ready.wait(5)
    hub = MemoryHub()
    planner, vehicle, client = MemoryBus("v", hub), MemoryBus("v", hub), MemoryBus("v", hub)
    drafts = planner_on(planner, tmp_path)
    drafts.__enter__()
    link, _status = wire(vehicle, VehicleSettings(vessel="v", vehicle_url=f"tcp:127.0.0.1:{port}"), "surface")
    statuses, done = [], threading.Event()

    def on_status(_k, s):
        statuses.append(s)
        if s.state in ("done", "failed"):
            done.set()

    client.subscribe(client.keys.upload_status, UploadStatus, on_status)
    try:
        draft = client.request_one(client.keys.plan, PlanRequest(tokens=PAPER_1), PlanReply).draft
        refused = client.request_one(client.keys.upload, UploadRequest(version=draft.version), UploadStatus)
        assert refused.state == "failed" and "not approved" in refused.message
        assert client.request_one(client.keys.approve, ApproveRequest(version=draft.version, author="sup"),
                                  ApproveReply).approved
        while link.link() != "ok":  # the service links up on its own; an upload before is refused
            assert link._stop.wait(0.1) is False
        done.clear()
        statuses.clear()
        started = client.request_one(client.keys.upload, UploadRequest(version=draft.version, author="sup"),
                                     UploadStatus)
        assert started.state == "pending"
        assert done.wait(60)
        assert statuses[-1].state == "done" and statuses[-1].result == "MAV_MISSION_ACCEPTED", statuses[-1]
        assert statuses[-1].author == "sup" and statuses[-1].to == f"tcp:127.0.0.1:{port}"
        assert {"uploading", "verifying"} <= {s.state for s in statuses}
        assert link.mission.version == draft.version and len(sim.stored) == len(link.mission.items)
    finally:
        link.close()
        planner.close()
        vehicle.close()
        client.close()
        drafts.__exit__(None, None, None)
        sim.stop()
        sim.join(5)
