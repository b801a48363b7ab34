"""``/api/vehicle``: what the vehicle is doing (its state, mission progress, the last upload and
command, as last heard on the bus, live or replayed), and a supervisor's start, pause and abort.

The version in a command's body is the supervisor's confirmation: the vehicle service refuses it
unless that version is the mission on the vehicle."""

from __future__ import annotations

from fastapi import APIRouter
from fastapi.responses import JSONResponse
from pydantic import BaseModel, Field

from shared.messages import (MissionProgress, UploadStatus, VehicleAction, VehicleCommand, VehicleCommandReply,
                             VehicleState)

from ..api import MAX_VERSION, ErrorBody, _Body
from ..deps import AuthDep, LiveDep, ServicesDep, Supervisor, Viewer
from ..responses import ERRORS, json_response

router = APIRouter(prefix="/api", tags=["vehicle"])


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


@router.get("/vehicle", response_model=VehicleView, responses={401: {"model": ErrorBody}, 403: {"model": ErrorBody}})
def vehicle(live: LiveDep, _user: Viewer) -> VehicleView:
    return VehicleView(service_running=bool(live.alive_names("vehicle")), state=live.vehicle, progress=live.progress,
                       upload=live.upload, last_command=live.vehicle_event)


@router.post("/vehicle/{action}", response_model=VehicleCommandReply,
             responses={409: {"model": VehicleCommandReply, "description": "refused: the message says why"},
                        401: {"model": ErrorBody}, **ERRORS})
def command(action: VehicleAction, body: VehicleCommandBody, services: ServicesDep, auth: AuthDep,
            user: Supervisor) -> VehicleCommandReply | JSONResponse:
    """Start (arm, AUTO), pause (hold position) or abort (surface or hold, as the vehicle profile
    says) the mission on the vehicle, which must be ``version``. Answered once the vehicle has
    acknowledged it; the answer is recorded with its author."""
    reply = services.ask(services.bus.keys.vehicle_command,
                         VehicleCommand(action=action, version=body.version, author=auth.author(user, body.author)),
                         VehicleCommandReply, services.settings.vehicle_timeout_s, "vehicle service",
                         service="vehicle")
    return reply if reply.accepted else json_response(409, reply)
