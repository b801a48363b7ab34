"""The system as the page and the health checks see it: which services run, the page's settings."""

from __future__ import annotations

from collections.abc import Sequence

from fastapi import APIRouter, Request

from shared.messages import ServiceInfo

from ..api import Health
from ..auth import COOKIE
from ..deps import AuthDep, LiveDep, SettingsDep, Viewer

router = APIRouter(prefix="/api")


def health_status(services: Sequence[ServiceInfo]) -> str:
    """``ok`` when a planner and a translator are up and no service says it is degraded (its
    watchdog saw a query stuck past its budget); ``degraded`` otherwise."""
    up = {s.service for s in services}
    if not {"planner", "translator"} <= up or any(s.state == "degraded" for s in services):
        return "degraded"
    return "ok"


@router.get("/health", response_model=Health)
def health(request: Request, live: LiveDep, auth: AuthDep, settings: SettingsDep) -> Health:
    """Open to all, for the launcher and container health checks; which services run is
    shown only to a signed-in operator."""
    services = live.services()
    ok = health_status(services)
    if auth.users is not None and isinstance(auth.sessions.get(request.cookies.get(COOKIE)), str):
        services = []
    return Health(status=ok, vessel=settings.vessel, services=services)


@router.get("/config")
def config(_user: Viewer, settings: SettingsDep) -> dict:
    return {"vessel": settings.vessel, "tiles_url": settings.tiles_url}


@router.get("/translators")
def translators(_user: Viewer, live: LiveDep) -> list[str]:
    return live.alive_names("translator")
