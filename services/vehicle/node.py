"""Vehicle service wiring: one MAVLink link (W2W_VEHICLE_URL) whose state, position and mission
progress go on the bus; mission loads (from the planner) and start/pause/abort answered."""

from __future__ import annotations

from pathlib import Path

from pydantic import Field, field_validator

from services.planner.profile import load_profile
from services.planner.upload import mission_load
from services.planner.vehicle.base import VehicleError
from services.planner.vehicle.mavlink import check_url
from shared.bus import Bus
from shared.messages import DraftQuery, MissionLoad, PlanReply, ServiceStatus, VehicleCommand
from shared.service import run_service
from shared.settings import ServiceSettings

from .link import VehicleLink


class VehicleSettings(ServiceSettings):
    vehicle_url: str | None = Field(default=None, description="MAVLink address of the vehicle: tcp:HOST:PORT, "
                                    "udp:0.0.0.0:14550 (ArduSub's default) or serial:/dev/X:BAUD")
    vehicle: Path | None = Field(default=None, description="vehicle profile TOML (its abort: surface or hold)")
    state_hz: float = Field(default=4.0, ge=2, le=5, description="how often the vehicle's state is published")

    @field_validator("vehicle_url", mode="before")
    @classmethod
    def _url(cls, v):
        if v is None or (isinstance(v, str) and not v.strip()):
            return None  # compose passes an unset variable as an empty one
        try:
            return check_url(v.strip())
        except VehicleError as exc:
            raise ValueError(str(exc)) from None


def approved_mission(bus: Bus) -> MissionLoad | None:
    """The planner's current version as a mission to load, if it is approved (None otherwise)."""
    draft = bus.request_one(bus.keys.draft_query, DraftQuery(), PlanReply, timeout_s=5.0).draft
    if draft is None or not draft.approved or draft.plan is None or not draft.plan.waypoints:
        return None
    return mission_load(draft, draft.approved_by or "", None)


def wire(bus: Bus, settings: VehicleSettings, abort: str):
    link = VehicleLink(bus, settings.vehicle_url, abort=abort, rate_hz=settings.state_hz,
                       recall=lambda: approved_mission(bus))
    bus.serve(bus.keys.vehicle_load, MissionLoad, lambda _k, req: link.load(req))
    # a command is answered once the vehicle has acknowledged it: seconds, well within the query budget
    bus.serve(bus.keys.vehicle_command, VehicleCommand, lambda _k, req: link.command(req))
    link.start()

    def status() -> ServiceStatus:
        st = link.state()
        return ServiceStatus(service="vehicle", name=settings.name, state="ready",
                             detail=f"{st.url or 'no vehicle configured (W2W_VEHICLE_URL)'}: link {st.link}"
                                    + (f" ({st.link_detail})" if st.link_detail else ""))
    return link, status


def main(settings: VehicleSettings) -> int:
    abort = load_profile(settings.vehicle).abort  # a bad profile stops the service at start
    links: list[VehicleLink] = []

    def wired(bus: Bus):
        link, status = wire(bus, settings, abort)
        links.append(link)
        return status

    return run_service("vehicle", settings, wired, closing=lambda: [link.close() for link in links])
