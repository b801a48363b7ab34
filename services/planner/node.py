"""Planner service wiring: plan queries, approval, the current draft published on every change."""

from __future__ import annotations

from pathlib import Path

from shared.bus import Bus
from shared.language import ParseError
from shared.messages import ApproveRequest, DraftQuery, PlanReply, PlanRequest, ServiceStatus
from shared.service import run_service
from shared.settings import ServiceSettings

from .drafts import DraftStore
from .geofence import load_geofence
from .profile import load_profile


class PlannerSettings(ServiceSettings):
    vehicle: Path | None = None
    geofence: Path | None = None


def wire(bus: Bus, settings: PlannerSettings) -> ServiceStatus:
    profile = load_profile(settings.vehicle)
    fence = load_geofence(settings.geofence) if settings.geofence else None
    store = DraftStore(settings.vessel, profile, fence)

    def on_plan(_key, req: PlanRequest) -> PlanReply:
        try:
            draft = store.propose(req.tokens, req.author, req.text)
        except ParseError as exc:
            return PlanReply(error=f"the tokens do not parse: {exc}")
        bus.publish(bus.keys.draft, draft)
        return PlanReply(draft=draft)

    def on_approve(_key, req: ApproveRequest):
        reply, draft = store.approve(req.version, req.author)
        if draft is not None:
            bus.publish(bus.keys.draft, draft)
        return reply

    def on_draft(_key, req: DraftQuery) -> PlanReply:
        draft = store.get(req.version)
        if draft is None:
            what = "no draft yet" if req.version is None else f"no version {req.version}"
            return PlanReply(error=what)
        return PlanReply(draft=draft)

    bus.serve(bus.keys.plan, PlanRequest, on_plan)
    bus.serve(bus.keys.approve, ApproveRequest, on_approve)
    bus.serve(bus.keys.draft_query, DraftQuery, on_draft)
    return ServiceStatus(service="planner", name=settings.name, state="ready", detail=f"vehicle: {profile.name}")


def main(settings: PlannerSettings) -> int:
    return run_service("planner", settings, lambda bus: wire(bus, settings))
