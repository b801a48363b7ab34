"""What the UI knows about the bus: live services, their statuses, the current draft, and the
browsers to tell about changes. Fed by bus callbacks (any thread), read by the HTTP handlers."""

from __future__ import annotations

import asyncio
import logging
import threading

from shared.bus import Bus, BusError
from shared.keys import BadKeyName, Keys
from shared.messages import (Draft, DraftEvent, DraftQuery, MissionProgress, PlanReply, PositionEvent, ProgressEvent,
                             ServiceInfo, ServicesEvent, ServiceStatus, Speaking, SpeakingEvent, StatusQuery, Transcript,
                             TranscriptEvent, UIEvent, UploadEvent, UploadStatus, VehicleCommandEvent, VehicleCommandReply,
                             VehicleEvent, VehiclePosition, VehicleState)

log = logging.getLogger("w2w.ui")
Client = tuple[asyncio.AbstractEventLoop, "asyncio.Queue[UIEvent]"]


def newer(held: Draft | None, incoming: Draft) -> bool:
    """Whether ``incoming`` should replace the draft held. Version numbers only grow within one
    draft database, so a lower one there is a late message; from another database (a planner
    started on a new state folder) the numbering started again and the incoming one is the truth."""
    if held is None or held.store_id != incoming.store_id:
        return True
    if incoming.version != held.version:
        return incoming.version > held.version
    # the same version: news only if it changed, and its approval never goes back
    return incoming != held and (incoming.approved or not held.approved)


def service_info(service: str, name: str, status: ServiceStatus | None) -> ServiceInfo:
    """A live service as listed: its last status, or ``unknown`` before one was heard."""
    if status is None:
        return ServiceInfo(service=service, name=name, state="unknown")
    return ServiceInfo(service=service, name=name, state=status.state, detail=status.detail, model=status.model,
                       device=status.device, restarts=status.restarts, last_exit=status.last_exit)


class LiveState:
    def __init__(self) -> None:
        self.alive: dict[tuple[str, str], bool] = {}
        # every service instance that was ever alive: a name asked for that is in here but not
        # alive is a service that went down (503), one never seen a client's mistake (404)
        self.seen: set[tuple[str, str]] = set()
        self.statuses: dict[tuple[str, str], ServiceStatus] = {}
        self.draft: Draft | None = None
        # the vehicle as last heard (live, or from a recording being replayed)
        self.vehicle: VehicleState | None = None
        self.progress: MissionProgress | None = None
        self.upload: UploadStatus | None = None
        self.vehicle_event: VehicleCommandReply | None = None
        self._lock = threading.Lock()
        self._clients: set[Client] = set()
        self._streams: dict[str, tuple[Client, str]] = {}  # audio stream → the browser it came from, who speaks

    # --- fed from the bus ---
    def on_alive(self, key: str, alive: bool) -> None:
        try:
            _, service, name = Keys.parse_alive(key)
        except BadKeyName:
            return
        with self._lock:
            if alive:
                self.alive[(service, name)] = True
                self.seen.add((service, name))
            else:
                self.alive.pop((service, name), None)
        self.broadcast(ServicesEvent(data=self.services()))

    def on_status(self, _key: str, status: ServiceStatus) -> None:
        with self._lock:
            self.statuses[(status.service, status.name)] = status
        self.broadcast(ServicesEvent(data=self.services()))

    def on_draft(self, _key: str | None, draft: Draft) -> None:
        with self._lock:
            if not newer(self.draft, draft):
                return
            self.draft = draft
        self.broadcast(DraftEvent(data=draft))

    def on_no_draft(self) -> None:
        """The planner (restarted on an empty database) has no draft: what was held is gone."""
        with self._lock:
            if self.draft is None:
                return
            self.draft = None
        self.broadcast(DraftEvent(data=None))

    def own_stream(self, stream_id: str, client: Client, operator: str) -> None:
        with self._lock:
            self._streams[stream_id] = (client, operator)

    def on_transcript(self, _key: str, t: Transcript) -> None:
        """The words go to the page whose microphone spoke them; the others hear who is speaking,
        so nobody's text box is overwritten by another operator's speech."""
        with self._lock:
            owner, operator = self._streams.get(t.stream_id, (None, ""))
            clients = list(self._clients)
        words = TranscriptEvent(data=t)
        speaking = SpeakingEvent(data=Speaking(operator=operator, final=t.final, stream_id=t.stream_id))
        for client in clients:
            self._send(client, words if client == owner else speaking)

    def on_upload(self, _key: str, u: UploadStatus) -> None:
        self.upload = u
        self.broadcast(UploadEvent(data=u))

    def on_vehicle(self, _key: str, v: VehicleState) -> None:
        self.vehicle = v
        self.broadcast(VehicleEvent(data=v))

    def on_progress(self, _key: str, p: MissionProgress) -> None:
        self.progress = p
        self.broadcast(ProgressEvent(data=p))

    def on_vehicle_event(self, _key: str, e: VehicleCommandReply) -> None:
        self.vehicle_event = e
        self.broadcast(VehicleCommandEvent(data=e))

    def on_position(self, _key: str, p: VehiclePosition) -> None:
        self.broadcast(PositionEvent(data=p))

    # --- read by handlers ---
    def services(self) -> list[ServiceInfo]:
        with self._lock:
            return [service_info(service, name, self.statuses.get((service, name))) for service, name in sorted(self.alive)]

    def alive_names(self, service: str) -> list[str]:
        with self._lock:
            return sorted(n for (s, n) in self.alive if s == service)

    # --- browsers ---
    def add_client(self, loop: asyncio.AbstractEventLoop) -> "asyncio.Queue[UIEvent]":
        q: asyncio.Queue[UIEvent] = asyncio.Queue(maxsize=256)
        with self._lock:
            self._clients.add((loop, q))
        return q

    def remove_client(self, loop: asyncio.AbstractEventLoop, q: "asyncio.Queue[UIEvent]") -> None:
        with self._lock:
            self._clients.discard((loop, q))
            for stream in [s for s, (c, _) in self._streams.items() if c == (loop, q)]:
                del self._streams[stream]

    def broadcast(self, event: UIEvent) -> None:
        with self._lock:
            clients = list(self._clients)
        for client in clients:
            self._send(client, event)

    def _send(self, client: Client, event: UIEvent) -> None:
        loop, q = client
        try:
            loop.call_soon_threadsafe(_offer, q, event)
        except RuntimeError:  # that browser's loop is gone
            self.remove_client(loop, q)


def _offer(q: "asyncio.Queue[UIEvent]", event: UIEvent) -> None:
    if q.full():  # a stalled browser loses its oldest events, never the service's memory
        q.get_nowait()
    q.put_nowait(event)


def fetch_statuses(bus: Bus, state: LiveState, pattern: str) -> None:
    """Ask for statuses published before we listened. Runs on its own thread: a query from
    inside a bus callback would hold up the callback's thread."""

    def run() -> None:
        try:
            for key, status in bus.request(pattern, StatusQuery(), ServiceStatus, timeout_s=3.0):
                state.on_status(key, status)
        except BusError as exc:
            log.info("no status for %s: %s", pattern, exc)

    threading.Thread(target=run, daemon=True, name="status-fetch").start()


def fetch_draft(bus: Bus, state: LiveState) -> None:
    """Re-read the current draft from a planner that (re)appeared: it may have restarted on
    another database, and what it published while nobody listened was missed. Own thread, as above."""

    def run() -> None:
        try:
            reply = bus.request_one(bus.keys.draft_query, DraftQuery(), PlanReply, timeout_s=5.0)
        except BusError as exc:
            log.info("could not read the current draft: %s", exc)
            return
        if reply.draft is not None:
            state.on_draft(None, reply.draft)
        else:
            state.on_no_draft()

    threading.Thread(target=run, daemon=True, name="draft-fetch").start()


def attach(bus: Bus, state: LiveState) -> None:
    k = bus.keys

    def on_alive(key: str, alive: bool) -> None:
        state.on_alive(key, alive)
        if alive:
            try:
                _, service, name = Keys.parse_alive(key)
            except BadKeyName:
                return
            if (service, name) not in state.statuses:
                fetch_statuses(bus, state, k.status(service, name))
            if service == "planner":
                fetch_draft(bus, state)

    bus.subscribe(k.status(), ServiceStatus, state.on_status)
    bus.subscribe(k.draft, Draft, state.on_draft)
    bus.subscribe(k.transcript(), Transcript, state.on_transcript)
    bus.subscribe(k.upload_status, UploadStatus, state.on_upload)
    bus.subscribe(k.vehicle_position, VehiclePosition, state.on_position)
    bus.subscribe(k.vehicle_state, VehicleState, state.on_vehicle)
    bus.subscribe(k.mission_progress, MissionProgress, state.on_progress)
    bus.subscribe(k.vehicle_event, VehicleCommandReply, state.on_vehicle_event)
    bus.watch_alive(k.alive(), on_alive)
