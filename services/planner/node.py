"""Planner service wiring: plan, undo/redo, history and draft queries, approval, exports, upload;
the current draft published on every change. What each does is in `drafts.py`, `exports/` and
`upload.py`."""

from __future__ import annotations

import threading
from pathlib import Path

from pydantic import Field, field_validator

from shared.bus import Bus, BusError
from shared.language import ParseError
from shared.messages import (ApproveRequest, Draft, DraftQuery, ExportFormats, ExportFormatsQuery, ExportReply,
                             ExportRequest, HistoryQuery, HistoryReply, PlanReply, PlanRequest, ServiceStatus,
                             StepRequest, UploadRequest, UploadStatus)
from shared.service import run_service
from shared.settings import ServiceSettings

from .draftdb import open_draft_db
from .drafts import DraftStore, NothingToStep, StaleBase
from .exports.geojson import draft_map
from .exports.status import export_formats, export_reply
from .geofence import load_geofence
from .limits import DEFAULT_MAX_WAYPOINTS, PlanLimits
from .profile import load_profile
from .upload import mission_load


class PlannerSettings(ServiceSettings):
    vehicle: Path | None = Field(default=None, description="vehicle profile TOML")
    geofence: Path | None = Field(default=None, description="operating area GeoJSON")
    state_dir: Path = Field(default=Path("state"), json_schema_extra={"flag": "state"},
                            description="folder of the draft databases, one SQLite file per vessel")
    max_waypoints: int = Field(default=DEFAULT_MAX_WAYPOINTS, ge=1, le=1_000_000,
                               description="most waypoints a mission may have; a bigger one is refused unplanned")

    @field_validator("state_dir")
    @classmethod
    def _state_dir(cls, v: Path) -> Path:
        if v.exists() and not v.is_dir():
            raise ValueError(f"{v} exists and is not a folder")
        return v


def open_store(settings: PlannerSettings) -> DraftStore:
    """The vessel's draft store, from its database file; StateError or ProfileError when unusable."""
    profile = load_profile(settings.vehicle)
    fence = load_geofence(settings.geofence) if settings.geofence else None
    return DraftStore(open_draft_db(settings.state_dir, settings.vessel), settings.vessel, profile, fence,
                      limits=PlanLimits.from_profile(profile, settings.max_waypoints))


def wire(bus: Bus, settings: PlannerSettings, store: DraftStore) -> ServiceStatus:
    def publish(draft: Draft) -> None:
        """Every change of the draft: the draft itself, then its plan for map tools (Foxglove)."""
        bus.publish(bus.keys.draft, draft)
        bus.publish(bus.keys.draft_map, draft_map(draft))

    def changed(draft: Draft) -> PlanReply:
        publish(draft)
        return PlanReply(draft=draft)

    def on_plan(_key, req: PlanRequest) -> PlanReply:
        try:
            draft = store.propose(req.tokens, req.author, req.text, base_version=req.base_version)
        except ParseError as exc:
            return PlanReply(error=f"the tokens do not parse: {exc}")
        except StaleBase as exc:
            return PlanReply(error=str(exc), conflict=exc.conflict)
        return changed(draft)

    def on_step(step):
        def handler(_key, req: StepRequest) -> PlanReply:
            try:
                draft = step(req.author, base_version=req.base_version)
            except NothingToStep as exc:
                return PlanReply(error=str(exc))
            except StaleBase as exc:
                return PlanReply(error=str(exc), conflict=exc.conflict)
            return changed(draft)
        return handler

    def on_history(_key, req: HistoryQuery) -> HistoryReply:
        return store.history(req.before, req.limit)

    def on_approve(_key, req: ApproveRequest):
        reply, draft = store.approve(req.version, req.author)
        if draft is not None:
            publish(draft)
        return reply

    def on_draft(_key, req: DraftQuery) -> PlanReply:
        draft = store.get(req.version)
        if draft is None:
            what = "no draft yet" if req.version is None else f"no version {req.version}"
            return PlanReply(error=what)
        return PlanReply(draft=draft)

    def on_export(_key, req: ExportRequest) -> ExportReply:
        return export_reply(store.get(req.version), req)

    def on_export_formats(_key, _req: ExportFormatsQuery) -> ExportFormats:
        return export_formats()

    def on_upload(_key, req: UploadRequest) -> UploadStatus:
        """The planner vouches for what is loaded (the approved current version, its content
        unchanged); the vehicle service, which owns the link, loads it and reports progress."""
        draft = store.get()
        refusal = store.upload_refusal(draft, req.version)
        if refusal is not None:
            status = UploadStatus(version=req.version, state="failed", result="REFUSED", message=refusal,
                                  author=req.author, to=req.to or "")
            bus.publish(bus.keys.upload_status, status)
            return status
        load = mission_load(draft, req.author, req.to)

        def ask() -> None:
            # on a thread of its own: a query asked from inside a query handler would wait on the
            # very link thread that has to bring its answer
            try:
                bus.request_one(bus.keys.vehicle_load, load, UploadStatus, timeout_s=10.0)
            except BusError as exc:
                bus.publish(bus.keys.upload_status, UploadStatus(
                    version=req.version, state="failed", result="NO_VEHICLE", author=req.author, to=req.to or "",
                    message=f"no vehicle service took the mission: {exc}"))

        threading.Thread(target=ask, daemon=True, name="upload").start()
        return UploadStatus(version=req.version, state="pending", message="handed to the vehicle service",
                            author=req.author, to=req.to or "")

    bus.serve(bus.keys.upload, UploadRequest, on_upload)
    bus.serve(bus.keys.plan, PlanRequest, on_plan)
    bus.serve(bus.keys.approve, ApproveRequest, on_approve)
    bus.serve(bus.keys.draft_query, DraftQuery, on_draft)
    bus.serve(bus.keys.undo, StepRequest, on_step(store.undo))
    bus.serve(bus.keys.redo, StepRequest, on_step(store.redo))
    bus.serve(bus.keys.history, HistoryQuery, on_history)
    bus.serve(bus.keys.export, ExportRequest, on_export)
    bus.serve(bus.keys.export_formats, ExportFormatsQuery, on_export_formats)
    cur = store.current
    return ServiceStatus(service="planner", name=settings.name, state="ready",
                         detail=f"vehicle: {store.profile.name}; drafts: {store.location} "
                                f"({f'version {cur.version}' if cur else 'empty'})")


def main(settings: PlannerSettings) -> int:
    # the database is opened before the bus: a file that cannot be trusted stops the planner
    # at start, before anyone sees it as up
    store = open_store(settings)
    try:
        return run_service("planner", settings, lambda bus: wire(bus, settings, store))
    finally:
        store.db.close()
