"""``/api/vehicle``: what the vehicle is doing (its state, mission progress, the last upload and
command, as last heard on the bus, live or replayed), and a supervisor's start, pause and abort.

The version in a command's body is the supervisor's confirmation: the vehicle service refuses it
unless that version is the mission on the vehicle."""

from __future__ import annotations

import json
from typing import Annotated

from fastapi import APIRouter, Depends, Request
from fastapi.responses import JSONResponse
from pydantic import BaseModel, Field

from shared.messages import MissionProgress, UploadStatus, VehicleAction, VehicleCommand, VehicleCommandReply, \
    VehicleState

from ..api import MAX_VERSION, ErrorBody, _Body
from ..auth import User

router = APIRouter(tags=["vehicle"])


class VehicleView(BaseModel):
    service_running: bool = Field(description="whether a vehicle service is up (a replayed recording shows a "
                                  "vehicle without one)")
    state: VehicleState | None = None
    progress: MissionProgress | None = None
    upload: UploadStatus | None = None
    last_command: VehicleCommandReply | None = None


class VehicleCommandBody(_Body):
    version: int = Field(ge=1, le=MAX_VERSION, description="the mission version the supervisor confirmed")
    author: str = Field(default="operator", min_length=1, max_length=100)


def _user(role: str):
    def dep(request: Request) -> User:
        return request.app.state.auth.need(role)(request)
    return dep


Viewer = Annotated[User, Depends(_user("viewer"))]
Supervisor = Annotated[User, Depends(_user("supervisor"))]
ERRORS = {401: {"model": ErrorBody}, 403: {"model": ErrorBody}, 422: {"model": ErrorBody},
          502: {"model": ErrorBody}, 503: {"model": ErrorBody}, 504: {"model": ErrorBody}}


@router.get("/api/vehicle", response_model=VehicleView, responses={401: {"model": ErrorBody}, 403: {"model": ErrorBody}})
def vehicle(request: Request, _user: Viewer) -> VehicleView:
    live = request.app.state.live
    return VehicleView(service_running=bool(live.alive_names("vehicle")), state=live.vehicle, progress=live.progress,
                       upload=live.upload, last_command=live.vehicle_event)


@router.post("/api/vehicle/{action}", response_model=VehicleCommandReply,
             responses={409: {"model": VehicleCommandReply, "description": "refused: the message says why"}, **ERRORS})
def command(action: VehicleAction, body: VehicleCommandBody, request: Request, user: Supervisor):
    """Start (arm, AUTO), pause (hold position) or abort (surface or hold, as the vehicle profile
    says) the mission on the vehicle, which must be ``version``. Answered once the vehicle has
    acknowledged it; the answer is recorded with its author."""
    app = request.app
    auth, settings = app.state.auth, app.state.settings
    author = body.author if auth.users is None else user.name
    reply: VehicleCommandReply = app.state.ask(
        app.state.bus, app.state.bus.keys.vehicle_command,
        VehicleCommand(action=action, version=body.version, author=author), VehicleCommandReply,
        settings.vehicle_timeout_s, "vehicle service", service="vehicle")
    if not reply.accepted:
        return JSONResponse(status_code=409, content=json.loads(reply.model_dump_json()))
    return reply
