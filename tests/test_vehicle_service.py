"""The vehicle service: its logic without a bus (MAVLink messages in, state, progress and
refusals out), then the real link against the simulator flying the uploaded mission, pause,
abort, refused commands, link loss and recovery."""

from __future__ import annotations

import os
import threading
import time

import pytest

from services.planner.pipeline import plan_and_check
from services.planner.upload import mission_load
from services.vehicle import control
from services.vehicle.progress import LoadedMission, mission_progress, mission_state, remaining
from services.vehicle.telemetry import LOST_AFTER_S, LinkQuality, Telemetry, absorb, link_state, vehicle_state
from shared.messages import Draft, VehicleCommand
from tests.planner_util import machine_scale
from tests.vehicle_sim import simulated_vehicle

os.environ.setdefault("MAVLINK20", "1")
from pymavlink.dialects.v20 import ardupilotmega as mav  # noqa: E402

# Start where the simulator's home is, so that it flies the mission from its first leg.
TOKENS = ("[S: 38.8, -75.1] [Mv: 90, 40, 1, d, 5] [Cr: 1, 10, cw, d, 5] [Mv: 180, 40, 2, d, 8] "
          "[E: 38.7996, -75.0995]")


def approved_draft(version: int = 3) -> Draft:
    return Draft(vessel="v", version=version, tokens=TOKENS, author="ana", plan=plan_and_check(TOKENS), approved=True)


# -- without a bus ------------------------------------------------------------------------------

class Wire:
    """MAVLink messages as a link delivers them: packed and parsed, with sender and sequence."""

    def __init__(self, system: int = 1, component: int = 1) -> None:
        self.mav = mav.MAVLink(None, srcSystem=system, srcComponent=component)

    def __call__(self, msg, seq: int | None = None):
        if seq is not None:
            self.mav.seq = seq
        return self.mav.parse_char(msg.pack(self.mav))


def heartbeat(armed=False, mode=19, kind=mav.MAV_TYPE_SUBMARINE, autopilot=mav.MAV_AUTOPILOT_ARDUPILOTMEGA):
    base = mav.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED | (mav.MAV_MODE_FLAG_SAFETY_ARMED if armed else 0)
    return mav.MAVLink_heartbeat_message(kind, autopilot, base, mode, 4, 3)


def test_telemetry_reads_the_vehicle_and_ignores_ground_stations():
    t, vehicle, gcs = Telemetry(), Wire(1), Wire(255)
    absorb(t, gcs(heartbeat(kind=mav.MAV_TYPE_GCS, autopilot=mav.MAV_AUTOPILOT_INVALID)), 0.0)
    assert t.system_id is None and t.last_heartbeat_s is None
    absorb(t, vehicle(heartbeat(armed=True, mode=3)), 1.0)
    absorb(t, vehicle(mav.MAVLink_global_position_int_message(0, 388000000, -751000000, -5000, -5000, 30, 40, 0,
                                                              9000)), 1.1)
    absorb(t, vehicle(mav.MAVLink_sys_status_message(0, 0, 0, 0, 15800, 0, 87, 0, 0, 0, 0, 0, 0, 0, 0, 0)), 1.2)
    absorb(t, vehicle(mav.MAVLink_distance_sensor_message(0, 20, 10000, 5500, 1, 0, 25, 0, 0, 0, (0, 0, 0, 0), 0)), 1.3)
    absorb(t, vehicle(mav.MAVLink_mission_current_message(4, 0, 0, 0)), 1.4)
    absorb(t, vehicle(mav.MAVLink_mission_item_reached_message(3)), 1.4)
    absorb(t, Wire(2)(mav.MAVLink_global_position_int_message(0, 1, 1, 0, 0, 0, 0, 0, 0)), 1.5)  # another system
    assert (t.armed, t.mode, t.lat, t.lon, t.depth_m) == (True, "AUTO", 38.8, -75.1, 5.0)
    assert t.heading_deg == 90 and t.speed_mps == pytest.approx(0.5) and t.battery_pct == 87 and t.battery_v == 15.8
    assert (t.mission_current, t.mission_reached, t.altitude_m) == (4, 3, 55.0)
    state = vehicle_state(t, 2.0, "tcp:x:1", "ok", "", 1.0)
    assert state.altitude_m == 55.0 and state.heartbeat_age_s == pytest.approx(1.0)
    assert vehicle_state(t, 3.5, "tcp:x:1", "ok", "", 1.0).altitude_m is None  # a range 2 s old is not known
    absorb(t, vehicle(mav.MAVLink_distance_sensor_message(0, 20, 10000, 10000, 1, 0, 25, 0, 0, 0, (0, 0, 0, 0), 0)), 4.0)
    assert t.altitude_m is None  # at its maximum: out of range, not 100 m


def test_link_state_lost_after_three_silent_seconds_and_quality_from_sequence_gaps():
    t, vehicle = Telemetry(), Wire(1)
    assert link_state(t, 0.0, configured=False, open_=False) == "none"
    assert link_state(t, 0.0, configured=True, open_=True) == "connecting"
    absorb(t, vehicle(heartbeat(), seq=10), 10.0)
    assert link_state(t, 10.0 + LOST_AFTER_S - 0.01, True, True) == "ok"
    assert link_state(t, 10.0 + LOST_AFTER_S + 0.01, True, True) == "lost"
    quality = LinkQuality()
    assert quality.update(t, 10.0) is None
    absorb(t, vehicle(heartbeat(), seq=11), 10.5)
    absorb(t, vehicle(heartbeat(), seq=15), 10.9)  # 12, 13 and 14 never came
    assert t.missed == 3 and quality.update(t, 11.0) == pytest.approx(2 / 5)
    absorb(t, vehicle(heartbeat(), seq=16), 12.5)
    assert quality.update(t, 12.6) == pytest.approx(1.0)  # the old gap is out of the window
    assert vehicle_state(t, 20.0, "u", "lost", "", 1.0).link_quality == 0.0


def test_progress_maps_items_to_commands_distance_and_eta():
    load = mission_load(approved_draft(), "sup", None)
    mission = LoadedMission.of(load)
    assert load.items[0].w2w_command is None and [i.w2w_command for i in load.items[1:3]] == [0, 1]
    loiter = next(i for i, it in enumerate(load.items) if it.command == 18)
    assert load.items[loiter].w2w_command == 2 and mission.commands[2] == "[Cr: 1, 10, cw, d, 5]"
    # the whole path: 40 m east, a circle of 10 m radius once, 40 m south at 2 m/s, then to the end
    dist, eta = remaining(mission, 1, None, None)
    assert dist == pytest.approx(plan_and_check(TOKENS).stats.path_length_m, rel=0.02)
    t = Telemetry(armed=True, mode="AUTO", mission_current=loiter, lat=38.8, lon=-75.1 + 40 / 86_700)
    p = mission_progress(mission, t, "running")
    assert (p.state, p.command, p.command_text, p.version) == ("running", 2, "[Cr: 1, 10, cw, d, 5]", 3)
    assert p.distance_to_go_m < dist and p.eta_s < eta
    t.mission_reached = mission.last_seq
    assert mission_progress(mission, t, "running").state == "done"
    t.mission_reached, t.mode = None, "POSHOLD"
    assert mission_state(mission, t, "paused") == "paused" and mission_state(mission, t, "loaded") == "loaded"
    assert mission_state(mission, t, "aborted") == "aborted" and mission_state(None, t, None) == "none"


@pytest.mark.parametrize("action, t, link, phase, message", [
    ("start", Telemetry(), "lost", None, "the link to the vehicle is lost"),
    ("start", Telemetry(), "none", None, "set W2W_VEHICLE_URL"),
    ("pause", Telemetry(armed=False, mode="MANUAL"), "ok", "loaded", "not armed: there is nothing to pause"),
    ("pause", Telemetry(armed=True, mode="MANUAL"), "ok", "loaded", "in MANUAL mode, not running a mission (AUTO)"),
    ("start", Telemetry(armed=True, mode="AUTO", mission_current=2), "ok", "running", "already running (item 2)"),
])
def test_commands_are_refused_with_the_reason(action, t, link, phase, message):
    mission = LoadedMission.of(mission_load(approved_draft(), "sup", None))
    assert message in control.refusal(VehicleCommand(action=action, version=3, author="sup"), mission, t, link,
                                      "detail", phase)


def test_a_command_names_the_version_it_confirms_and_the_steps_follow_the_profile():
    mission = LoadedMission.of(mission_load(approved_draft(), "sup", None))
    cmd = VehicleCommand(action="start", version=2, author="sup")
    assert "version 2 is not the mission on the vehicle (version 3 is)" in control.refusal(
        cmd, mission, Telemetry(), "ok", "", "loaded")
    assert "upload one first" in control.refusal(cmd, None, Telemetry(), "ok", "", None)
    # a mission this service did not load (it restarted mid-mission) can still be held or aborted
    running = Telemetry(armed=True, mode="AUTO")
    for action in ("pause", "abort"):
        assert control.refusal(VehicleCommand(action=action, version=9, author="sup"), None, running, "ok", "",
                               None) is None
    assert control.done_message(VehicleCommand(action="abort", version=9, author="sup"), "hold", known=False) == \
        "aborted: holding position (POSHOLD); the mission on the vehicle was not loaded through this service"
    start = VehicleCommand(action="start", version=3, author="sup")
    assert control.refusal(start, mission, Telemetry(armed=False, mode="MANUAL"), "ok", "", "loaded") is None
    assert control.steps(start, Telemetry(armed=False), "surface") == [("arm",), ("mode", "AUTO")]
    assert control.steps(start, Telemetry(armed=True), "surface") == [("mode", "AUTO")]
    abort = VehicleCommand(action="abort", version=3, author="sup")
    assert control.steps(abort, Telemetry(), "surface") == [("mode", "SURFACE")]
    assert control.steps(abort, Telemetry(), "hold") == [("mode", "POSHOLD")]


# -- the link, against the simulator ---------------------------------------------------------------

class Seen:
    """Everything the service publishes, with a wait for a condition on the latest of each."""

    def __init__(self, bus) -> None:
        from shared.messages import MissionProgress, UploadStatus, VehicleCommandReply, VehiclePosition, VehicleState

        self.cond = threading.Condition()
        self.by_type: dict[type, list] = {}
        k = bus.keys
        for key, cls in ((k.vehicle_state, VehicleState), (k.mission_progress, MissionProgress),
                         (k.upload_status, UploadStatus), (k.vehicle_event, VehicleCommandReply),
                         (k.vehicle_position, VehiclePosition)):
            bus.subscribe(key, cls, self._add)

    def _add(self, _key, msg) -> None:
        with self.cond:
            self.by_type.setdefault(type(msg), []).append(msg)
            self.cond.notify_all()

    def last(self, cls):
        with self.cond:
            return (self.by_type.get(cls) or [None])[-1]

    def wait(self, cls, pred, timeout_s: float):
        deadline = time.monotonic() + timeout_s * machine_scale()
        with self.cond:
            while True:
                msgs = self.by_type.get(cls) or []
                if msgs and pred(msgs[-1]):
                    return msgs[-1]
                left = deadline - time.monotonic()
                assert left > 0, f"no {cls.__name__} as expected; the last: {msgs[-1] if msgs else None}"
                self.cond.wait(left)


@pytest.fixture
def flying(request):
    """A simulated vehicle 20 times faster than real time, the vehicle service on it."""
    from services.vehicle.node import VehicleSettings, wire
    from shared.bus import MemoryBus, MemoryHub

    with simulated_vehicle(time_scale=20, **getattr(request, "param", {})) as (sim, url):
        hub = MemoryHub()
        service, client = MemoryBus("v", hub), MemoryBus("v", hub)
        seen = Seen(client)
        link, status = wire(service, VehicleSettings(vessel="v", vehicle_url=url), "surface")
        try:
            yield sim, link, client, seen, status
        finally:
            link.close()
            service.close()
            client.close()


def load_and_wait(link, client, seen, version=3):
    from shared.messages import UploadStatus, VehicleState

    seen.wait(VehicleState, lambda s: s.link == "ok", 10)
    pending = client.request_one(client.keys.vehicle_load, mission_load(approved_draft(version), "sup", None),
                                 UploadStatus)
    assert pending.state == "pending", pending
    return seen.wait(UploadStatus, lambda s: s.state in ("done", "failed"), 30)


def send(client, action, version=3, author="sup"):
    from shared.messages import VehicleCommandReply

    return client.request_one(client.keys.vehicle_command, VehicleCommand(action=action, version=version,
                                                                          author=author), VehicleCommandReply, 30)


def test_the_vehicle_flies_the_uploaded_mission_pauses_resumes_and_aborts(flying):
    from shared.messages import MissionProgress, VehicleCommandReply, VehiclePosition, VehicleState

    sim, link, client, seen, status = flying
    assert load_and_wait(link, client, seen).state == "done"
    loaded = seen.wait(MissionProgress, lambda p: p.state == "loaded", 5)
    assert loaded.version == 3 and loaded.distance_to_go_m > 100 and loaded.eta_s > 50
    assert send(client, "pause").message.endswith("not armed: there is nothing to pause")
    reply = send(client, "start", author="ana")
    assert reply.accepted and sim.armed and sim.mode == "AUTO", reply
    assert seen.last(VehicleCommandReply).author == "ana"  # published: the recording has who started it
    first = seen.wait(VehicleState, lambda s: s.armed and s.mode == "AUTO", 5)
    # the position moves along the items, the item and the command advance, the distance left shrinks
    circling = seen.wait(MissionProgress, lambda p: p.command == 2, 30)
    assert circling.command_text == "[Cr: 1, 10, cw, d, 5]" and circling.distance_to_go_m < loaded.distance_to_go_m
    assert circling.reached is not None and circling.mission_item > 1
    moved = seen.last(VehicleState)
    assert (moved.lat, moved.lon) != (first.lat, first.lon) and moved.depth_m > 2 and moved.link_quality > 0.9
    assert moved.altitude_m == pytest.approx(60 - moved.depth_m, abs=0.5)  # the seabed under it
    assert seen.last(VehiclePosition).latitude == pytest.approx(moved.lat, abs=1e-3)
    assert "link ok" in status().detail
    assert send(client, "pause").accepted and sim.mode == "POSHOLD"
    paused = seen.wait(MissionProgress, lambda p: p.state == "paused", 5)
    held = (sim.lat, sim.lon)
    time.sleep(0.5)  # half a second at 20x is 10 m of flight, had it not held
    assert (sim.lat, sim.lon) == held
    assert send(client, "start").accepted  # resumes at the item it was paused on
    assert seen.wait(MissionProgress, lambda p: p.state == "running", 5).mission_item >= paused.mission_item
    assert send(client, "abort").message == "aborted: surfacing (SURFACE)"
    assert seen.wait(MissionProgress, lambda p: p.state == "aborted", 5).version == 3
    seen.wait(VehicleState, lambda s: s.mode == "SURFACE" and s.depth_m < 0.1, 20)  # 0.5 m/s up, 20x


@pytest.mark.parametrize("flying", [{"prearm_failure": "Leak detected"}], indirect=True)
def test_a_refused_arm_says_why(flying):
    sim, link, client, seen, _ = flying
    load_and_wait(link, client, seen)
    reply = send(client, "start")
    assert not reply.accepted and not sim.armed
    assert reply.message == ("start refused: the vehicle refused MAV_CMD_COMPONENT_ARM_DISARM: MAV_RESULT_FAILED "
                             "(PreArm: Leak detected)")
    assert "version 2 is not the mission on the vehicle" in send(client, "start", version=2).message


def test_link_loss_is_said_within_three_seconds_and_recovery_without_a_restart(flying):
    from shared.messages import UploadStatus, VehicleState

    sim, link, client, seen, _ = flying
    seen.wait(VehicleState, lambda s: s.link == "ok", 10)
    sim.silence(4.5)
    quiet = time.monotonic()
    lost = seen.wait(VehicleState, lambda s: s.link == "lost", 5)
    # the last heartbeat came up to 1 s before the silence; said within a publishing period of 3 s
    assert time.monotonic() - quiet < LOST_AFTER_S + 0.5 * machine_scale()
    assert lost.link_quality == 0.0 and "no heartbeat for" in lost.link_detail
    refused = client.request_one(client.keys.vehicle_load, mission_load(approved_draft(), "sup", None), UploadStatus)
    assert refused.state == "failed" and "the vehicle link is lost" in refused.message
    assert "the link to the vehicle is lost" in send(client, "start").message
    seen.wait(VehicleState, lambda s: s.link == "ok", 10)  # the same connection talks again
    sim.drop()  # the vehicle closes the connection: the service opens a new one
    seen.wait(VehicleState, lambda s: s.link == "connecting", 5)
    seen.wait(VehicleState, lambda s: s.link == "ok", 15)
    assert load_and_wait(link, client, seen).state == "done"


class FakeLink:
    """A link whose vehicle answers at once, except that an upload waits for ``release``: what the
    vehicle service does with commands queued behind it."""

    def __init__(self, url: str) -> None:
        self.url, self.on_message, self.peer_closed, self.target_system = url, None, False, 1
        self.release, self.sent, self.uploads, self.held = threading.Event(), [], 0, []
        self.wire = Wire(1)

    def connect(self, timeout_s: float) -> None:
        self.poll(0)

    def request_streams(self, rate_hz: int) -> None:
        pass

    def poll(self, timeout_s: float) -> None:
        self.on_message(self.wire(heartbeat(armed=True, mode=19)))  # alive, armed, not in AUTO
        time.sleep(min(timeout_s, 0.02))  # stands in for the wait on the serial line

    def upload(self, items, progress):
        from services.planner.vehicle.base import UploadResult

        self.held = items
        self.uploads += 1
        if self.uploads > 1:
            assert self.release.wait(10)
        return UploadResult(True, "MAV_MISSION_ACCEPTED", "done", len(items))

    def set_mode(self, mode: str) -> None:
        self.sent.append(mode)

    def download(self):
        return self.held

    def arm(self) -> None:
        self.sent.append("arm")

    def close(self) -> None:
        pass


def test_a_command_that_timed_out_behind_an_upload_is_never_sent_later(monkeypatch):
    from services.vehicle import link as link_module
    from services.vehicle.link import VehicleLink
    from shared.bus import MemoryBus

    monkeypatch.setattr(link_module, "COMMAND_TIMEOUT_S", 0.3)
    fakes = []
    link = VehicleLink(MemoryBus("v"), "tcp:fake:1", open_link=lambda url: fakes.append(FakeLink(url)) or fakes[-1])
    link.start()
    try:
        while link.link() != "ok":
            assert not link._stop.wait(0.02)
        assert link.load(mission_load(approved_draft(), "sup", None)).state == "pending"
        while link.mission is None:
            assert not link._stop.wait(0.02)
        link.load(mission_load(approved_draft(), "sup", None))  # this one hangs in the vehicle
        reply = link.command(VehicleCommand(action="start", version=3, author="sup"))
        assert not reply.accepted and "did not answer within 0.3 s" in reply.message
        fakes[0].release.set()
        while link._uploading.is_set():
            assert not link._stop.wait(0.02)
        assert link.command(VehicleCommand(action="abort", version=3, author="sup")).accepted
        assert fakes[0].sent == ["SURFACE"]  # the start that timed out was dropped, not sent late
    finally:
        link.close()


def test_cli_status_links_to_a_vehicle_directly_one_line_a_second():
    import subprocess
    import sys

    from tests.conftest import ROOT

    with simulated_vehicle() as (_sim, url):
        r = subprocess.run([sys.executable, "-m", "services.cli", "vehicle", "status", "--to", url, "--count", "4"],
                           cwd=ROOT, capture_output=True, text=True, timeout=60)
        bad = subprocess.run([sys.executable, "-m", "services.cli", "vehicle", "status", "--to", "http://x"], cwd=ROOT,
                             capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stderr
    lines = r.stdout.splitlines()
    assert len(lines) == 4 and "link ok" in lines[-1], lines
    assert "38.80000, -75.10000 · depth 2.0 m · altitude 58.0 m" in lines[-1] and "MANUAL disarmed" in lines[-1]
    assert bad.returncode == 2 and "'http://x' is not a vehicle address" in bad.stderr


def test_a_restarted_service_recognises_the_approved_mission_on_the_vehicle_and_nothing_else():
    from services.planner.mission_items import MissionItem
    from services.vehicle.link import VehicleLink
    from shared.bus import MemoryBus

    load = mission_load(approved_draft(7), "sue", None)
    items = [MissionItem(i.command, i.frame, tuple(i.params), i.lat, i.lon, i.alt) for i in load.items]
    for held, recognised in ((items, True), (items[:-1], False)):
        fake = FakeLink("tcp:fake:1")
        fake.held = held
        link = VehicleLink(MemoryBus("v"), "tcp:fake:1", open_link=lambda url, fake=fake: fake, recall=lambda: load)
        link.start()
        try:
            while link.link() != "ok":
                assert not link._stop.wait(0.02)
            link._stop.wait(0.2)  # it reads the mission back as soon as it is linked
            progress = link.progress()
        finally:
            link.close()
        if recognised:  # armed, not in AUTO: a mission that was started and is held
            assert (progress.version, progress.state) == (7, "paused")
        else:
            assert (progress.version, progress.state) == (None, "none")
