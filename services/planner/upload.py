"""Uploading an approved draft: plain functions around the vehicle link, reporting progress."""

from __future__ import annotations

from typing import Callable

from shared.language import parse_mission
from shared.messages import Draft, UploadStatus, VehiclePosition

from .mission_items import home_item, mission_items
from .vehicle.base import UploadProgress, Vehicle, VehicleError


def refuse_reason(draft: Draft | None, version: int) -> str | None:
    if draft is None:
        return "there is no draft"
    if draft.version != version:
        return f"version {version} is not the current draft (version {draft.version})"
    if not draft.approved:
        return f"version {version} is not approved: approve it first"
    if draft.plan is None or not draft.plan.waypoints:
        return "the draft has no planned waypoints"
    return None


def upload_draft(draft: Draft, vehicle: Vehicle, report: Callable[[UploadStatus], None], author: str,
                 to: str, connect_timeout_s: float = 10.0,
                 position: Callable[[VehiclePosition], None] | None = None) -> UploadStatus:
    """Connect, upload, verify; every step goes to ``report``. The final status is returned."""
    base = {"version": draft.version, "author": author, "to": to}
    report(UploadStatus(**base, state="pending", message=f"connecting to {to}"))
    try:
        vehicle.connect(connect_timeout_s)
    except VehicleError as exc:
        final = UploadStatus(**base, state="failed", result="NO_VEHICLE", message=str(exc))
        report(final)
        return final
    try:
        mission = parse_mission(draft.tokens)
        items = [home_item(draft.plan), *mission_items(mission, draft.plan)]

        def on_progress(p: UploadProgress) -> None:
            state = "uploading" if p.stage == "uploading" else "verifying"
            report(UploadStatus(**base, state=state, progress=p.done / max(1, p.total),
                                message=f"{p.stage} {p.done}/{p.total}"))

        result = vehicle.upload(items, on_progress)
        vs = vehicle.status()
        if position and vs.lat is not None and vs.depth_m is not None:
            position(VehiclePosition.at(vs.lat, vs.lon, vs.depth_m))
        final = UploadStatus(**base, state="done" if result.ok else "failed", progress=1.0 if result.ok else 0.0,
                             result=result.result, message=result.message, mismatches=result.mismatches[:20])
        report(final)
        return final
    finally:
        vehicle.close()
