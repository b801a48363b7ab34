"""The whole system with the vehicle simulator on W2W_VEHICLE_URL: an approved mission uploaded
through the API, started, flown (position moving, mission item and command advancing), paused
and aborted; the recording holds the vehicle's state and progress and who commanded what, and a
replay of it shows the same on the page's API."""

from __future__ import annotations

import time

import pytest

from shared.recording import read_recording
from tests.planner_util import machine_scale
from tests.stack import RunningStack
from tests.vehicle_sim import simulated_vehicle
from tests.test_vehicle_service import TOKENS


def poll(stack, pred, timeout_s: float, what: str):
    deadline = time.monotonic() + timeout_s * machine_scale()
    last = None
    while time.monotonic() < deadline:
        code, last = stack.call("GET", "/api/vehicle")
        assert code == 200, last
        if pred(last):
            return last
        time.sleep(0.1)  # the page's API has no push but the WebSocket; a poll stands in for the page
    pytest.fail(f"{what}: not within {timeout_s:g} s; the last answer: {last}")


@pytest.fixture(scope="module")
def flying(tmp_path_factory):
    with simulated_vehicle(time_scale=20) as (sim, url), RunningStack(
            tmp_path_factory.mktemp("vehicle"), vessel="vtest", env={"W2W_VEHICLE_URL": url}) as stack:
        yield stack, sim


def test_an_approved_mission_is_uploaded_started_flown_paused_and_aborted(flying):
    stack, sim = flying
    poll(stack, lambda v: v["service_running"] and v["state"] and v["state"]["link"] == "ok", 20, "the link up")
    code, draft = stack.call("POST", "/api/plan", {"tokens": TOKENS, "author": "ana"})
    assert code == 200, draft
    version = draft["version"]
    code, body = stack.call("POST", "/api/vehicle/start", {"version": version, "author": "sue"})
    assert code == 409 and "upload one first" in body["message"], body  # nothing loaded yet
    code, refused = stack.call("POST", "/api/upload", {"version": version, "author": "sue"})
    assert code == 409 and "not approved" in refused["message"], refused
    assert stack.call("POST", "/api/approve", {"version": version, "author": "sue"})[0] == 200
    code, body = stack.call("POST", "/api/upload", {"version": version, "author": "sue"})
    assert code == 202, body
    done = poll(stack, lambda v: v["upload"] and v["upload"] != refused and v["upload"]["state"] in ("done", "failed"),
                30, "the upload")
    assert done["upload"]["state"] == "done" and done["upload"]["author"] == "sue", done["upload"]
    loaded = poll(stack, lambda v: v["progress"] and v["progress"]["state"] == "loaded", 5, "the mission loaded")
    assert loaded["progress"]["version"] == version

    code, body = stack.call("POST", "/api/vehicle/start", {"version": version + 1, "author": "sue"})
    assert code == 409 and f"version {version + 1} is not the mission on the vehicle" in body["message"]
    code, body = stack.call("POST", "/api/vehicle/start", {"version": version, "author": "sue"})
    assert code == 200 and body["accepted"] and body["author"] == "sue", body
    start = poll(stack, lambda v: v["progress"]["state"] == "running", 5, "running")
    later = poll(stack, lambda v: v["progress"]["command"] is not None and v["progress"]["command"] >= 2, 30,
                 "the circle's command")
    assert later["progress"]["mission_item"] > start["progress"]["mission_item"]
    assert later["progress"]["command_text"] == "[Cr: 1, 10, cw, d, 5]"
    assert (later["state"]["lat"], later["state"]["lon"]) != (start["state"]["lat"], start["state"]["lon"])
    assert later["progress"]["distance_to_go_m"] < start["progress"]["distance_to_go_m"]

    code, body = stack.call("POST", "/api/vehicle/pause", {"version": version, "author": "sue"})
    assert code == 200 and "holding position" in body["message"], body
    poll(stack, lambda v: v["progress"]["state"] == "paused" and v["state"]["mode"] == "POSHOLD", 5, "paused")
    held = (sim.lat, sim.lon)
    time.sleep(0.5)  # 10 m of flight at 20x, had it not held
    assert (sim.lat, sim.lon) == held
    code, body = stack.call("POST", "/api/vehicle/pause", {"version": version, "author": "sue"})
    assert code == 409 and "not running a mission (AUTO)" in body["message"], body
    code, body = stack.call("POST", "/api/vehicle/abort", {"version": version, "author": "sue"})
    assert code == 200 and body["message"] == "aborted: surfacing (SURFACE)", body
    poll(stack, lambda v: v["progress"]["state"] == "aborted" and v["state"]["mode"] == "SURFACE", 5, "aborted")
    code, body = stack.call("POST", "/api/vehicle/fly", {"version": version})
    assert code == 422, body


def test_the_recording_holds_the_vehicle_and_a_replay_shows_it_again(flying, tmp_path):
    from fastapi.testclient import TestClient

    from services.ui.app import UISettings, create_app
    from shared.bus import MemoryBus
    from shared.replay import replay

    stack, _ = flying
    poll(stack, lambda v: v["last_command"] is not None, 5, "a command")
    time.sleep(0.5)  # the recorder writes what it hears; give the last publications a moment
    result = read_recording(stack.recording())
    by_schema: dict[str, list] = {}
    for m in result.messages:
        by_schema.setdefault(m.schema, []).append(m)
    assert len(by_schema["w2w/vehicle/v1/VehicleState"]) > 10
    assert any(b'"running"' in m.data for m in by_schema["w2w/vehicle/v1/MissionProgress"])
    events = [m.data for m in by_schema["w2w/vehicle/v1/VehicleCommandReply"]]
    assert any(b'"action":"start"' in e and b'"author":"sue"' in e and b'"accepted":true' in e for e in events)
    assert by_schema["w2w/vehicle/v1/MissionLoad"] and by_schema["w2w/vehicle/v1/VehicleCommand"]  # the traces
    # a page on the replayed bus sees the vehicle as it was
    bus = MemoryBus("vtest")
    with TestClient(create_app(UISettings(vessel="vtest"), bus=bus), base_url="http://127.0.0.1:8000") as client:
        replay(bus, stack.recording(), speed=0)
        seen = client.get("/api/vehicle").json()
    assert not seen["service_running"] and seen["state"]["link"] in ("ok", "lost")
    assert seen["progress"]["version"] is not None and seen["last_command"]["author"] == "sue"


def test_the_cli_shows_the_vehicle_once_a_second_and_commands_it(flying):
    import subprocess
    import sys

    from tests.conftest import ROOT

    stack, sim = flying
    version = stack.call("GET", "/api/vehicle")[1]["progress"]["version"]
    bus = ["--connect", stack.stack.endpoint, "--vessel", stack.stack.vessel]

    def w2w(*args):
        return subprocess.run([sys.executable, "-m", "services.cli", "vehicle", *args], cwd=ROOT, capture_output=True,
                              text=True, timeout=60)

    started = time.monotonic()
    r = w2w("status", "--count", "3", *bus)
    assert r.returncode == 0, r.stderr
    lines = r.stdout.splitlines()
    assert len(lines) == 3 and time.monotonic() - started >= 2  # one a second
    assert "link ok" in lines[-1] and f"v{version} aborted" in lines[-1] and "to go, ETA" in lines[-1], lines
    r = w2w("pause", "--version", str(version), "--yes", "--author", "cli-sue", *bus)
    assert r.returncode == 1 and "not running a mission (AUTO)" in r.stderr, r
    r = w2w("start", "--version", str(version), *bus)  # no terminal to confirm on: nothing is sent
    assert r.returncode == 2 and "pass --yes" in r.stderr
    r = w2w("start", "--version", str(version), "--yes", "--author", "cli-sue", *bus)
    assert r.returncode == 0 and "started" in r.stdout, r
    assert sim.mode == "AUTO" and sim.armed
    r = w2w("abort", "--version", str(version), "--yes", "--author", "cli-sue", *bus)
    assert r.returncode == 0 and r.stdout.strip() == "aborted: surfacing (SURFACE)", r
    assert poll(stack, lambda v: v["last_command"]["author"] == "cli-sue", 5, "the CLI's abort")["last_command"][
        "action"] == "abort"


def test_a_restarted_vehicle_service_recognises_the_mission_in_flight(flying):
    import os
    import signal

    stack, sim = flying
    sim.time_scale = 1.0  # real time: what is left of the mission must outlast the restart
    version = stack.call("GET", "/api/vehicle")[1]["progress"]["version"]
    code, body = stack.call("POST", "/api/vehicle/start", {"version": version, "author": "sue"})
    assert code == 200, body
    poll(stack, lambda v: v["progress"]["state"] == "running", 5, "running again")
    old = stack.process("vehicle/default")
    os.kill(old.pid, signal.SIGKILL)
    killed_at = time.time()
    # the launcher restarts it; it reads the mission back and finds the approved version in it
    back = poll(stack, lambda v: v["state"]["at_s"] > killed_at and v["state"]["link"] == "ok"
                and v["progress"]["at_s"] > killed_at and v["progress"]["version"] == version, 30,
                "the restarted vehicle service, knowing the mission")
    assert stack.process("vehicle/default").pid != old.pid
    assert back["progress"]["state"] == "running" and back["state"]["mode"] == "AUTO"
    code, body = stack.call("POST", "/api/vehicle/start", {"version": version, "author": "sue"})
    assert code == 409 and "already running" in body["message"]
    code, body = stack.call("POST", "/api/vehicle/pause", {"version": version, "author": "sue"})
    assert code == 200 and body["message"] == f"paused: holding position (POSHOLD) (version {version})", body
    code, body = stack.call("POST", "/api/vehicle/abort", {"version": version, "author": "sue"})
    assert code == 200 and body["message"] == "aborted: surfacing (SURFACE)" and sim.mode == "SURFACE"
