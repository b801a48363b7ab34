"""The UI service's FastAPI app: ``create_app()`` builds it around a bus (real or in-memory)
from the routers in `services.ui.routes`, one per resource."""

from __future__ import annotations

import asyncio
import logging
from collections.abc import AsyncIterator, Awaitable, Callable
from contextlib import asynccontextmanager

from fastapi import FastAPI, Request, Response
from fastapi.exceptions import RequestValidationError
from fastapi.responses import JSONResponse

from shared.bus import Bus, ZenohBus
from shared.messages import ServiceStatus
from shared.service import announce, supervised

from .auth import SignInThrottle
from .deps import Auth
from .guard import request_refusal
from .responses import on_validation_error
from .routes import auth, drafts, editor, events, exports, language, system, translate, upload, vehicle
from .routes.system import health_status
from .settings import UISettings
from .state import LiveState, attach
from .web import VENDOR, WEB, mount_web

__all__ = ["UISettings", "create_app", "health_status", "request_refusal", "VENDOR", "WEB"]
log = logging.getLogger("w2w.ui")


def create_app(settings: UISettings, bus: Bus | None = None, clock: Callable[[], float] | None = None,
               throttle: SignInThrottle | None = None) -> FastAPI:

    @asynccontextmanager
    async def lifespan(app: FastAPI) -> AsyncIterator[None]:
        b = bus or await asyncio.to_thread(ZenohBus.open, settings.vessel, settings.connect,
                                            identity=settings.identity("ui"))
        app.state.bus = b
        attach(b, app.state.live)
        # announced as every service is: its status answers `w2w alive ui` too
        token = announce(b, "ui", settings.name, supervised(
            ServiceStatus(service="ui", name=settings.name, state="ready",
                          detail=f"http://{settings.host}:{settings.port}"), settings))
        try:
            yield
        finally:
            token.undeclare()
            if bus is None:
                b.close()

    app = FastAPI(title="Word2Wave", version="1", lifespan=lifespan,
                  description="Plain English to AUV missions: translate, plan, check, approve.")
    app.state.live = LiveState()
    app.state.settings = settings
    app.state.auth = Auth(settings, clock, throttle)
    app.add_exception_handler(RequestValidationError, on_validation_error)

    @app.middleware("http")
    async def same_origin_only(request: Request, call_next: Callable[[Request], Awaitable[Response]]) -> Response:
        refusal = request_refusal(settings, request.method, request.headers)
        if refusal is not None:
            log.warning("refused %s %s: %s", request.method, request.url.path, refusal)
            return JSONResponse(status_code=403, content={"detail": refusal})
        return await call_next(request)

    mount_web(app)
    # one line per router, in the order their paths appear in the OpenAPI document
    app.include_router(auth.router)
    app.include_router(translate.router)
    app.include_router(drafts.router)
    app.include_router(upload.router)
    app.include_router(vehicle.router)
    app.include_router(system.router)
    app.include_router(exports.router)
    app.include_router(language.router)
    app.include_router(editor.router)
    app.include_router(events.router)
    return app
