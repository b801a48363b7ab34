"""The UI service's FastAPI app: ``create_app()`` builds it around a bus (real or in-memory)."""

from __future__ import annotations

import asyncio
import json
import logging
from contextlib import asynccontextmanager
from typing import Annotated

from fastapi import Depends, FastAPI, HTTPException, Request, WebSocket, WebSocketDisconnect
from pydantic import Field

from shared.bus import Bus, BusError, NoReplier, ZenohBus
from shared.keys import BadKeyName, check_name
from shared.messages import (ApproveReply, ApproveRequest, DraftQuery, PlanReply, PlanRequest, ServiceStatus,
                             TranslateRequest, TranslateResult, UploadRequest, UploadStatus)
from shared.settings import ServiceSettings

from .api import ApproveBody, ErrorBody, Health, PlanBody, TranslateBody, TranslateResponse, UploadBody
from .state import LiveState, attach

log = logging.getLogger("w2w.ui")


class UISettings(ServiceSettings):
    name: str = "ui"
    host: str = "127.0.0.1"
    port: int = Field(default=8000, ge=1, le=65535)
    translate_timeout_s: float = Field(default=10.0, gt=0, le=120)
    plan_timeout_s: float = Field(default=10.0, gt=0, le=120)


def get_bus(request: Request) -> Bus:
    return request.app.state.bus


BusDep = Annotated[Bus, Depends(get_bus)]
ERRORS = {422: {"model": ErrorBody}, 503: {"model": ErrorBody}, 504: {"model": ErrorBody}}


def create_app(settings: UISettings | None = None, bus: Bus | None = None) -> FastAPI:
    settings = settings or UISettings()
    live = LiveState()

    @asynccontextmanager
    async def lifespan(app: FastAPI):
        b = bus or await asyncio.to_thread(ZenohBus.open, settings.vessel, settings.connect)
        app.state.bus = b
        attach(b, live)
        b.publish(b.keys.status("ui", settings.name), ServiceStatus(service="ui", name=settings.name, state="ready",
                                                                 detail=f"http://{settings.host}:{settings.port}"))
        token = b.declare_alive(b.keys.alive("ui", settings.name))
        try:
            yield
        finally:
            token.undeclare()
            if bus is None:
                b.close()

    app = FastAPI(title="Word2Wave", version="1", lifespan=lifespan,
                  description="Plain English to AUV missions: translate, plan, check, approve.")
    app.state.live = live
    app.state.settings = settings

    def ask(b: Bus, key: str, msg, reply_cls, timeout_s: float, who: str):
        try:
            return b.request_one(key, msg, reply_cls, timeout_s)
        except NoReplier:
            raise HTTPException(503, f"no {who} is running") from None
        except BusError as exc:
            raise HTTPException(502, f"the {who} failed: {exc}") from None

    def propose(b: Bus, tokens: str, author: str, text: str | None):
        reply: PlanReply = ask(b, b.keys.plan, PlanRequest(tokens=tokens, author=author, text=text), PlanReply,
                               settings.plan_timeout_s, "planner")
        if reply.error or reply.draft is None:
            raise HTTPException(422, reply.error or "the planner returned no draft")
        live.on_draft(b.keys.draft, reply.draft)
        return reply.draft

    def pick_translator(name: str | None) -> str:
        alive = live.alive_names("translator")
        if name is not None:
            try:
                check_name(name, "translator")
            except BadKeyName as exc:
                raise HTTPException(422, str(exc)) from None
            if name not in alive:
                listed = ", ".join(alive) or "none"
                raise HTTPException(503, f"translator {name!r} is not running (running: {listed})")
            return name
        if not alive:
            raise HTTPException(503, "no translator is running")
        return alive[0]

    @app.post("/api/translate", response_model=TranslateResponse, responses=ERRORS)
    def translate(body: TranslateBody, b: BusDep) -> TranslateResponse:
        name = pick_translator(body.translator)
        result: TranslateResult = ask(b, b.keys.translate(name), TranslateRequest(text=body.text), TranslateResult,
                                      settings.translate_timeout_s, f"translator {name!r}")
        if result.error or not result.tokens:
            raise HTTPException(422, result.error or "the translator returned nothing")
        draft = propose(b, result.tokens, body.author, body.text)
        return TranslateResponse(tokens=draft.tokens, plan=draft.plan, draft=draft, translator=result.translator,
                                 confidence=result.confidence)

    @app.post("/api/plan", responses=ERRORS)
    def plan(body: PlanBody, b: BusDep):
        return propose(b, body.tokens, body.author, body.text)

    @app.get("/api/draft", responses={404: {"model": ErrorBody}, **ERRORS})
    def draft(b: BusDep, version: int | None = None):
        if version is not None and version < 1:
            raise HTTPException(422, "version must be 1 or more")
        reply: PlanReply = ask(b, b.keys.draft_query, DraftQuery(version=version), PlanReply, settings.plan_timeout_s,
                               "planner")
        if reply.draft is None:
            raise HTTPException(404, reply.error or "no draft")
        return reply.draft

    @app.post("/api/approve", response_model=ApproveReply, responses={409: {"model": ApproveReply}, **ERRORS})
    def approve(body: ApproveBody, b: BusDep):
        reply: ApproveReply = ask(b, b.keys.approve, ApproveRequest(version=body.version, author=body.author),
                                  ApproveReply, settings.plan_timeout_s, "planner")
        if not reply.approved:
            from fastapi.responses import JSONResponse

            return JSONResponse(status_code=409, content=json.loads(reply.model_dump_json()))
        return reply

    @app.post("/api/upload", response_model=UploadStatus, status_code=202, responses={409: {"model": UploadStatus}, **ERRORS})
    def upload(body: UploadBody, b: BusDep):
        """Start uploading the approved current draft; progress arrives on the WebSocket."""
        status: UploadStatus = ask(b, b.keys.upload, UploadRequest(version=body.version, author=body.author, to=body.to),
                                   UploadStatus, settings.plan_timeout_s, "planner")
        if status.state == "failed":
            from fastapi.responses import JSONResponse

            return JSONResponse(status_code=409, content=json.loads(status.model_dump_json()))
        return status

    @app.get("/api/health", response_model=Health)
    def health() -> Health:
        services = live.services()
        ok = any(s["service"] == "planner" for s in services) and any(s["service"] == "translator" for s in services)
        return Health(status="ok" if ok else "degraded", vessel=settings.vessel, services=services)

    @app.get("/api/translators")
    def translators() -> list[str]:
        return live.alive_names("translator")

    @app.websocket("/api/ws")
    async def events(ws: WebSocket) -> None:
        await ws.accept()
        loop = asyncio.get_running_loop()
        q = live.add_client(loop)
        try:
            await ws.send_json({"type": "services", "data": live.services()})
            if live.draft is not None:
                await ws.send_json({"type": "draft", "data": json.loads(live.draft.model_dump_json())})
            while True:
                await ws.send_json(await q.get())
        except (WebSocketDisconnect, RuntimeError):
            pass
        finally:
            live.remove_client(loop, q)

    return app
