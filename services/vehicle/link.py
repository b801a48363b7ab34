"""The one link to the vehicle, kept open: a thread that owns it (opens it, reads it, reopens it
when the vehicle goes silent or closes it, and runs uploads and commands on it in turn), and a
thread that publishes what it knows a few times a second. What the messages mean, when a command
is refused and what progress is, are plain functions in `telemetry`, `control` and `progress`."""

from __future__ import annotations

import logging
import queue
import threading
import time
from concurrent.futures import Future
from typing import Callable

from services.planner.mission_items import MissionItem
from services.planner.vehicle.base import UploadProgress, VehicleError
from services.planner.vehicle.mavlink import MAVLinkVehicle
from services.planner.vehicle.verify import compare_items
from shared.bus import Bus, BusError
from shared.messages import (MissionLoad, UploadStatus, VehicleCommand, VehicleCommandReply, VehiclePosition,
                             VehicleState)

from . import control
from .progress import LoadedMission, Phase, mission_progress
from .telemetry import RECONNECT_AFTER_S, LinkQuality, Telemetry, absorb, link_state, vehicle_state

log = logging.getLogger("w2w.vehicle")
CONNECT_TIMEOUT_S = 2.0  # per attempt: a heartbeat comes every second from a live vehicle
MAX_BACKOFF_S = 5.0
COMMAND_TIMEOUT_S = 25.0  # arm and a mode change, each resent up to 5 times
STREAM_RATE_HZ = 4


class VehicleLink:
    def __init__(self, bus: Bus, url: str | None, abort: control.AbortAction = "surface", rate_hz: float = 4.0,
                 open_link: Callable[[str], MAVLinkVehicle] = MAVLinkVehicle,
                 recall: Callable[[], MissionLoad | None] | None = None) -> None:
        self.bus, self.url, self.abort, self.rate_hz = bus, url, abort, rate_hz
        self._open_link = open_link
        # what the planner says was approved last: recognised on the vehicle after a restart
        self._recall = recall
        self.t = Telemetry()
        self.mission: LoadedMission | None = None
        self.phase: Phase | None = None
        self.detail = "no vehicle configured (W2W_VEHICLE_URL)" if url is None else f"connecting to {url}"
        self._link: MAVLinkVehicle | None = None
        self._lock = threading.Lock()  # the telemetry record, between the link thread and the publisher
        self._ops: queue.Queue = queue.Queue()
        self._uploading = threading.Event()
        self._stop = threading.Event()
        self._quality = LinkQuality()
        self._said: str | None = None  # the link state last logged
        self._threads = [threading.Thread(target=self._publish_loop, daemon=True, name="vehicle-state")]
        if url is not None:
            self._threads.append(threading.Thread(target=self._link_loop, daemon=True, name="vehicle-link"))

    def start(self) -> "VehicleLink":
        for t in self._threads:
            t.start()
        return self

    def close(self) -> None:
        self._stop.set()
        for t in self._threads:
            t.join(timeout=5)
        if self._link is not None:
            self._link.close()

    # -- what it knows -----------------------------------------------------------------------
    def link(self, now_s: float | None = None) -> str:
        now_s = time.monotonic() if now_s is None else now_s
        with self._lock:
            return link_state(self.t, now_s, self.url is not None, self._link is not None)

    def state(self) -> VehicleState:
        now = time.monotonic()
        with self._lock:
            link = link_state(self.t, now, self.url is not None, self._link is not None)
            detail = self.detail if link != "lost" else f"no heartbeat for {now - self.t.last_heartbeat_s:.1f} s"
            return vehicle_state(self.t, now, self.url or "", link, detail, self._quality.update(self.t, now))

    def progress(self):
        with self._lock:
            return mission_progress(self.mission, self.t, self.phase)

    # -- the link ------------------------------------------------------------------------------
    def _on_message(self, msg) -> None:
        with self._lock:
            absorb(self.t, msg, time.monotonic())

    def _connect(self) -> MAVLinkVehicle | None:
        link = self._open_link(self.url)
        link.on_message = self._on_message
        try:
            link.connect(CONNECT_TIMEOUT_S)
        except VehicleError as exc:
            with self._lock:
                self.detail = str(exc)
            return None
        link.request_streams(STREAM_RATE_HZ)
        with self._lock:
            self.detail = f"linked to system {link.target_system} on {self.url}"
        return link

    def _link_loop(self) -> None:
        backoff = 0.5
        while not self._stop.is_set():
            if self._link is None:
                link = self._connect()
                if link is None:
                    self._stop.wait(backoff)
                    backoff = min(MAX_BACKOFF_S, backoff * 2)
                    continue
                backoff = 0.5
                with self._lock:
                    self._link = link
                if self.mission is None and self._recall is not None:
                    self._recognise(link)
            try:
                self._serve_once()
            except Exception as exc:  # a serial port unplugged, a socket gone: reopen, never stop
                log.exception("the link to %s failed", self.url)
                self._reopen(f"it failed: {exc}")
                continue
            now = time.monotonic()
            with self._lock:
                silent = self.t.last_heartbeat_s is None or now - self.t.last_heartbeat_s > RECONNECT_AFTER_S
                closed = self._link.peer_closed
            if closed or silent:
                self._reopen("the vehicle closed it" if closed else f"silent for over {RECONNECT_AFTER_S:g} s")

    def _recognise(self, link: MAVLinkVehicle) -> None:
        """A restarted service does not know which version the vehicle flies: if the mission it
        holds is, item by item, the one the planner has approved, it is that version again."""
        try:
            expected = self._recall()
            if expected is None:
                return
            held = link.download()
        except (BusError, VehicleError) as exc:
            log.info("could not tell which mission the vehicle holds: %s", exc)
            return
        problems = compare_items([MissionItem(i.command, i.frame, tuple(i.params), i.lat, i.lon, i.alt)
                                  for i in expected.items], held)
        if problems:
            log.info("the vehicle holds another mission than approved version %d: %s", expected.version, problems[0])
            return
        with self._lock:
            self.mission = LoadedMission.of(expected)
            self.phase = "running" if self.t.armed and self.t.mode == "AUTO" else "paused" if self.t.armed else "loaded"
        log.info("the vehicle holds approved version %d (%s)", expected.version, self.phase)

    def _serve_once(self) -> None:
        """Run the next queued upload or command, or read the link for a moment."""
        try:
            fn, done = self._ops.get_nowait()
        except queue.Empty:
            self._link.poll(0.1)
            return
        if not done.set_running_or_notify_cancel():
            return  # its caller gave up waiting: a start sent late would surprise everyone
        try:
            done.set_result(fn(self._link))
        except Exception as exc:  # noqa: BLE001 (handed to the one waiting, who reports it; the link goes on)
            done.set_exception(exc)

    def _reopen(self, why: str) -> None:
        log.warning("reopening the link to %s: %s", self.url, why)
        with self._lock:
            link, self._link = self._link, None
            self.detail = f"reconnecting to {self.url}"
        link.close()
        while True:  # what was queued for the old link is not sent on the new one
            try:
                _, done = self._ops.get_nowait()
            except queue.Empty:
                break
            if done.set_running_or_notify_cancel():
                done.set_exception(VehicleError(f"the link to the vehicle was reopened ({why}) before it was sent"))

    def _run(self, fn, timeout_s: float):
        done: Future = Future()
        self._ops.put((fn, done))
        try:
            return done.result(timeout=timeout_s)
        except TimeoutError:
            done.cancel()  # not sent, if it has not started: the link thread skips it
            raise

    # -- the bus's requests ----------------------------------------------------------------------
    def load(self, req: MissionLoad) -> UploadStatus:
        """Queue an upload of ``req``'s items; its progress is published as it goes."""
        base = {"version": req.version, "author": req.author, "to": self.url or ""}
        link = self.link()
        refusal = None
        if self.url is None:
            refusal = "no vehicle is configured: set W2W_VEHICLE_URL for the vehicle service"
        elif req.to is not None and req.to != self.url:
            refusal = f"this vehicle service is linked to {self.url}, not {req.to}"
        elif link != "ok":
            refusal = f"the vehicle link is {link} ({self.state().link_detail})"
        elif self.t.armed and self.t.mode == "AUTO":
            refusal = "the vehicle is running a mission: pause or abort it before loading another"
        else:
            with self._lock:  # two loads asked at once: one goes
                busy = self._uploading.is_set()
                self._uploading.set()
            if busy:
                refusal = "an upload is already in progress"
        if refusal is not None:
            status = UploadStatus(**base, state="failed", result="REFUSED", message=refusal)
            self.bus.publish(self.bus.keys.upload_status, status)
            return status
        items = [MissionItem(i.command, i.frame, tuple(i.params), i.lat, i.lon, i.alt) for i in req.items]

        def report(status: UploadStatus) -> None:
            self.bus.publish(self.bus.keys.upload_status, status)

        def upload(link: MAVLinkVehicle) -> None:
            def on_progress(p: UploadProgress) -> None:
                report(UploadStatus(**base, state="uploading" if p.stage == "uploading" else "verifying",
                                    progress=p.done / max(1, p.total), message=f"{p.stage} {p.done}/{p.total}"))
            try:
                result = link.upload(items, on_progress)
            finally:
                self._uploading.clear()
            if result.ok:
                with self._lock:
                    self.mission, self.phase = LoadedMission.of(req), "loaded"
                    self.t.mission_current = self.t.mission_reached = None  # the last mission's
            report(UploadStatus(**base, state="done" if result.ok else "failed", progress=1.0 if result.ok else 0.0,
                                result=result.result, message=result.message, mismatches=result.mismatches[:20]))

        def work() -> None:
            try:
                self._run(upload, timeout_s=600)
            except (VehicleError, TimeoutError) as exc:
                self._uploading.clear()
                report(UploadStatus(**base, state="failed", result="NO_VEHICLE", message=str(exc)))

        report(UploadStatus(**base, state="pending", message=f"uploading to {self.url}"))
        threading.Thread(target=work, daemon=True, name="vehicle-upload").start()
        return UploadStatus(**base, state="pending", message=f"uploading to {self.url}")

    def command(self, cmd: VehicleCommand) -> VehicleCommandReply:
        """Start, pause or abort, answered once the vehicle has acknowledged every step; the
        answer is published too, so the recording holds who did what."""
        with self._lock:
            mission, phase = self.mission, self.phase
        refusal = control.refusal(cmd, mission, self.t, self.link(), self.state().link_detail, phase)
        if refusal is None:
            refusal = self._send_steps(cmd)
        accepted = refusal is None
        message = (control.done_message(cmd, self.abort, known=mission is not None) if accepted
                   else f"{cmd.action} refused: {refusal}")
        reply = VehicleCommandReply(action=cmd.action, version=cmd.version, author=cmd.author, accepted=accepted,
                                    message=message)
        (log.info if accepted else log.warning)("%s by %s: %s", cmd.action, cmd.author, message)
        self.bus.publish(self.bus.keys.vehicle_event, reply)
        return reply

    def _send_steps(self, cmd: VehicleCommand) -> str | None:
        """Run the command's steps on the link; the vehicle's refusal (with its STATUSTEXT, which
        says why) or None."""
        steps = control.steps(cmd, self.t, self.abort)

        def run(link: MAVLinkVehicle) -> None:
            for step in steps:
                if step[0] == "arm":
                    link.arm()
                else:
                    link.set_mode(step[1])

        started = time.monotonic()
        try:
            self._run(run, COMMAND_TIMEOUT_S)
        except VehicleError as exc:
            with self._lock:
                said = self.t.status_text if (self.t.status_text_at_s or 0) >= started else None
            return f"{exc}" + (f" ({said})" if said else "")
        except TimeoutError:
            return f"the vehicle did not answer within {COMMAND_TIMEOUT_S:g} s"
        with self._lock:
            self.phase = control.PHASE_AFTER[cmd.action]
        return None

    # -- publishing ------------------------------------------------------------------------------
    def _publish_loop(self) -> None:
        period = 1.0 / self.rate_hz
        while not self._stop.wait(period):
            try:
                self._publish_once()
            except Exception:  # a bus hiccup costs one tick, not the vehicle's state from then on
                log.exception("could not publish the vehicle's state")

    def _publish_once(self) -> None:
        state, progress = self.state(), self.progress()
        if state.link != self._said:
            (log.warning if state.link == "lost" else log.info)("vehicle link %s: %s", state.link,
                                                                 state.link_detail)
            self._said = state.link
        k = self.bus.keys
        self.bus.publish(k.vehicle_state, state)
        self.bus.publish(k.mission_progress, progress)
        if state.lat is not None and state.depth_m is not None:
            self.bus.publish(k.vehicle_position, VehiclePosition.at(state.lat, state.lon, state.depth_m))
