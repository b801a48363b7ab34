"""Sending the approved draft to the vehicle."""

from __future__ import annotations

from fastapi import APIRouter, HTTPException
from fastapi.responses import JSONResponse

from shared.messages import UploadRequest, UploadStatus

from ..api import UploadBody
from ..deps import AuthDep, ServicesDep, Supervisor
from ..responses import ERRORS, json_response

router = APIRouter(prefix="/api")


@router.post("/upload", response_model=UploadStatus, status_code=202, responses={409: {"model": UploadStatus}, **ERRORS})
def upload(body: UploadBody, services: ServicesDep, auth: AuthDep, user: Supervisor) -> UploadStatus | JSONResponse:
    """Start uploading the approved current draft; progress arrives on the WebSocket."""
    if not services.live.alive_names("vehicle"):  # the vehicle service does the upload
        raise HTTPException(503, "no vehicle service is running")
    status = services.planner(services.bus.keys.upload,
                              UploadRequest(version=body.version, author=auth.author(user, body.author), to=body.to),
                              UploadStatus)
    return json_response(409, status) if status.state == "failed" else status
