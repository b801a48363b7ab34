"""What the UI knows about the bus: live services, their statuses, the current draft, and the
browsers to tell about changes. Fed by bus callbacks (any thread), read by the HTTP handlers."""

from __future__ import annotations

import asyncio
import json
import logging
import threading

from shared.bus import Bus
from shared.keys import BadKeyName, Keys
from shared.bus import BusError
from shared.messages import Draft, ServiceStatus, StatusQuery, Transcript, UploadStatus, VehiclePosition

log = logging.getLogger("w2w.ui")


class LiveState:
    def __init__(self) -> None:
        self.alive: dict[tuple[str, str], bool] = {}
        self.statuses: dict[tuple[str, str], ServiceStatus] = {}
        self.draft: Draft | None = None
        self._lock = threading.Lock()
        self._clients: set[tuple[asyncio.AbstractEventLoop, asyncio.Queue]] = set()

    # --- fed from the bus ---
    def on_alive(self, key: str, alive: bool) -> None:
        try:
            _, service, name = Keys.parse_alive(key)
        except BadKeyName:
            return
        with self._lock:
            if alive:
                self.alive[(service, name)] = True
            else:
                self.alive.pop((service, name), None)
        self.broadcast({"type": "services", "data": self.services()})

    def on_status(self, _key: str, status: ServiceStatus) -> None:
        with self._lock:
            self.statuses[(status.service, status.name)] = status
        self.broadcast({"type": "services", "data": self.services()})

    def on_draft(self, _key: str, draft: Draft) -> None:
        with self._lock:
            if self.draft is not None and draft.version < self.draft.version and not draft.approved:
                return  # an older version arriving late
            self.draft = draft
        self.broadcast({"type": "draft", "data": json.loads(draft.model_dump_json())})

    def on_transcript(self, _key: str, t: Transcript) -> None:
        self.broadcast({"type": "transcript", "data": t.model_dump()})

    def on_upload(self, _key: str, u: UploadStatus) -> None:
        self.broadcast({"type": "upload", "data": u.model_dump()})

    def on_position(self, _key: str, p: VehiclePosition) -> None:
        self.broadcast({"type": "position", "data": p.model_dump()})

    # --- read by handlers ---
    def services(self) -> list[dict]:
        with self._lock:
            out = []
            for (service, name) in sorted(self.alive):
                st = self.statuses.get((service, name))
                out.append({"service": service, "name": name, "state": st.state if st else "unknown",
                            "detail": st.detail if st else "", "model": st.model if st else None,
                            "device": st.device if st else None})
            return out

    def alive_names(self, service: str) -> list[str]:
        with self._lock:
            return sorted(n for (s, n) in self.alive if s == service)

    # --- browsers ---
    def add_client(self, loop: asyncio.AbstractEventLoop) -> asyncio.Queue:
        q: asyncio.Queue = asyncio.Queue(maxsize=256)
        with self._lock:
            self._clients.add((loop, q))
        return q

    def remove_client(self, loop: asyncio.AbstractEventLoop, q: asyncio.Queue) -> None:
        with self._lock:
            self._clients.discard((loop, q))

    def broadcast(self, event: dict) -> None:
        with self._lock:
            clients = list(self._clients)
        for loop, q in clients:
            try:
                loop.call_soon_threadsafe(_offer, q, event)
            except RuntimeError:  # that browser's loop is gone
                self.remove_client(loop, q)


def _offer(q: asyncio.Queue, event: dict) -> None:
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

    bus.subscribe(k.status(), ServiceStatus, state.on_status)
    bus.subscribe(k.draft, Draft, state.on_draft)
    bus.subscribe(k.transcript(), Transcript, state.on_transcript)
    bus.subscribe(k.upload_status, UploadStatus, state.on_upload)
    bus.subscribe(k.vehicle_position, VehiclePosition, state.on_position)
    bus.watch_alive(k.alive(), on_alive)
