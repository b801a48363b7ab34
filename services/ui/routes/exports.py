"""A version of the draft as a file for the vehicle or a chart, written by the planner in one of
the formats it lists."""

from __future__ import annotations

from fastapi import APIRouter, HTTPException
from fastapi.responses import Response

from shared.messages import ExportFormat, ExportFormats, ExportFormatsQuery, ExportReply, ExportRequest

from ..api import ErrorBody
from ..deps import ServicesDep, Viewer
from ..responses import ERRORS, VersionQuery

router = APIRouter(prefix="/api")
# how each of the planner's refusals is answered
REFUSED = {"no_format": 404, "no_draft": 404, "not_approved": 409}


@router.get("/export/{fmt}", responses={404: {"model": ErrorBody}, 409: {"model": ErrorBody}, **ERRORS})
def export(fmt: str, services: ServicesDep, _user: Viewer, version: VersionQuery = None,
           unapproved: bool = False) -> Response:
    """A version as a file. One that is not approved is refused unless ``unapproved=1``; its
    file name then ends in ``-unapproved`` and the GeoJSON and .plan say so inside."""
    try:
        req = ExportRequest(format=fmt, version=version, unapproved=unapproved)
    except ValueError:  # a name no format has (too long for one)
        raise HTTPException(404, f"no export format {fmt[:64]!r}") from None
    reply = services.planner(services.bus.keys.export, req, ExportReply)
    if reply.outcome != "ok" or reply.text is None:
        raise HTTPException(REFUSED.get(reply.outcome, 502), reply.detail or "the planner wrote no file")
    return Response(reply.text, media_type=reply.media_type,
                    headers={"content-disposition": f'attachment; filename="{reply.file_name}"'})


@router.get("/exports", response_model=list[ExportFormat], responses=ERRORS)
def exports(services: ServicesDep, _user: Viewer) -> list[ExportFormat]:
    """The formats the planner writes, in its registry's order (the page's export buttons)."""
    return services.planner(services.bus.keys.export_formats, ExportFormatsQuery(), ExportFormats).formats
