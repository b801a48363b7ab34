"""Planner service wiring: plan queries, approval, the current draft published on every change."""

from __future__ import annotations

import threading
from pathlib import Path

from pydantic import Field

from shared.bus import Bus
from shared.language import ParseError
from shared.messages import (ApproveRequest, Draft, DraftQuery, PlanReply, PlanRequest, ServiceStatus, UploadRequest,
                             UploadStatus)
from shared.service import run_service
from shared.settings import ServiceSettings

from .drafts import DraftStore
from .exports.geojson import draft_map
from .geofence import load_geofence
from .profile import load_profile


class PlannerSettings(ServiceSettings):
    vehicle: Path | None = Field(default=None, description="vehicle profile TOML")
    geofence: Path | None = Field(default=None, description="operating area GeoJSON")
    vehicle_url: str | None = Field(default=None, description="MAVLink address of the vehicle, e.g. tcp:10.0.0.2:5760")


def wire(bus: Bus, settings: PlannerSettings) -> ServiceStatus:
    profile = load_profile(settings.vehicle)
    fence = load_geofence(settings.geofence) if settings.geofence else None
    store = DraftStore(settings.vessel, profile, fence)

    def publish(draft: Draft) -> None:
        """Every change of the draft: the draft itself, then its plan for map tools (Foxglove)."""
        bus.publish(bus.keys.draft, draft)
        bus.publish(bus.keys.draft_map, draft_map(draft))

    def on_plan(_key, req: PlanRequest) -> PlanReply:
        try:
            draft = store.propose(req.tokens, req.author, req.text)
        except ParseError as exc:
            return PlanReply(error=f"the tokens do not parse: {exc}")
        publish(draft)
        return PlanReply(draft=draft)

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

    uploading = threading.Lock()

    def on_upload(_key, req: UploadRequest) -> UploadStatus:
        from .upload import refuse_reason, upload_draft
        from .vehicle.mavlink import MAVLinkVehicle, VehicleError

        draft = store.get()
        to = req.to or settings.vehicle_url
        refusal = refuse_reason(draft, req.version) or (None if to else "no vehicle address: set W2W_VEHICLE_URL")
        if refusal is None:
            try:
                vehicle = MAVLinkVehicle(to)
            except VehicleError as exc:
                refusal = str(exc)
        if refusal is None and not uploading.acquire(blocking=False):
            refusal = "an upload is already in progress"
        if refusal is not None:
            status = UploadStatus(version=req.version, state="failed", result="REFUSED", message=refusal,
                                  author=req.author, to=to or "")
            bus.publish(bus.keys.upload_status, status)
            return status

        def work() -> None:
            try:
                upload_draft(draft, vehicle, lambda s: bus.publish(bus.keys.upload_status, s), req.author, to,
                             position=lambda p: bus.publish(bus.keys.vehicle_position, p))
            finally:
                uploading.release()

        threading.Thread(target=work, daemon=True, name="upload").start()
        return UploadStatus(version=req.version, state="pending", message=f"uploading to {to}", author=req.author,
                            to=to)

    bus.serve(bus.keys.upload, UploadRequest, on_upload)
    bus.serve(bus.keys.plan, PlanRequest, on_plan)
    bus.serve(bus.keys.approve, ApproveRequest, on_approve)
    bus.serve(bus.keys.draft_query, DraftQuery, on_draft)
    return ServiceStatus(service="planner", name=settings.name, state="ready", detail=f"vehicle: {profile.name}")


def main(settings: PlannerSettings) -> int:
    return run_service("planner", settings, lambda bus: wire(bus, settings))
