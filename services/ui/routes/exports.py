"""A version of the draft as a file for the vehicle or a chart."""

from __future__ import annotations

from fastapi import APIRouter, HTTPException
from fastapi.responses import Response

from ..api import ErrorBody
from ..deps import ServicesDep, Viewer
from ..responses import ERRORS, VersionQuery

router = APIRouter(prefix="/api")


@router.get("/export/{fmt}", responses={404: {"model": ErrorBody}, 409: {"model": ErrorBody}, **ERRORS})
def export(fmt: str, services: ServicesDep, _user: Viewer, version: VersionQuery = None,
           unapproved: bool = False) -> Response:
    """A version as a file. One that is not approved is refused unless ``unapproved=1``; its
    file name then ends in ``-unapproved`` and the GeoJSON and .plan say so inside."""
    from services.planner.exports import FORMATS
    from services.planner.exports.status import export_refusal, export_status, file_name, mark
    from shared.language import parse_mission

    if fmt not in FORMATS:
        raise HTTPException(404, f"no export format {fmt!r}: choose one of {', '.join(FORMATS)}")
    d = services.draft(version)
    refusal = export_refusal(d, unapproved)
    if refusal is not None:
        raise HTTPException(409, refusal)
    f = FORMATS[fmt]
    text = mark(fmt, f.write(parse_mission(d.tokens), d.plan), export_status(d))
    return Response(text, media_type=f.media_type,
                    headers={"content-disposition": f'attachment; filename="{file_name(d, fmt)}"'})
