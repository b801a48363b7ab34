"""The UI service's FastAPI app: ``create_app()`` builds it around a bus (real or in-memory)."""

from __future__ import annotations

import asyncio
import json
import logging
import re
import secrets
import time
from contextlib import asynccontextmanager
from pathlib import Path
from typing import Annotated

from fastapi import Depends, FastAPI, HTTPException, Query, Request, WebSocket
from fastapi.exceptions import RequestValidationError
from pydantic import Field, ValidationError, field_validator
from pydantic_settings import NoDecode

from shared.bus import Bus, BusError, NoReplier, ZenohBus
from shared.keys import BadKeyName, check_name
from shared.language import first_problem
from shared.messages import (ApproveReply, AudioChunk, ApproveRequest, Draft, DraftQuery, HistoryQuery, HistoryReply,
                             PlanReply, PlanRequest, ServiceStatus, StepRequest, TranslateRequest, TranslateResult,
                             UploadRequest, UploadStatus)
from shared.settings import ServiceSettings

from .api import (MAX_VERSION, ApproveBody, ConflictBody, ErrorBody, Health, LoginBody, Me, PlanBody, StepBody, TranslateBody,
                  TranslateResponse, UploadBody)
from .auth import COOKIE, Session, SessionStore, SignInThrottle, User, UserStore, retry_after_header
from .routes import editor as editor_routes
from .state import LiveState, attach

log = logging.getLogger("w2w.ui")


class UISettings(ServiceSettings):
    name: str = "ui"
    host: str = "127.0.0.1"
    port: int = Field(default=8000, ge=1, le=65535)
    translate_timeout_s: float = Field(default=10.0, gt=0, le=120)
    plan_timeout_s: float = Field(default=10.0, gt=0, le=120)
    tiles_url: str | None = Field(default=None, description="optional tile layer, e.g. http://127.0.0.1:8080/{z}/{x}/{y}.png")
    users: Path | None = Field(default=None, description="user file (w2w users add): operators sign in; "
                               "without it the page is open to anyone who reaches it")
    session_ttl_s: float = Field(default=8 * 3600, ge=60, le=7 * 24 * 3600, description="how long a sign-in lasts")
    secure_cookie: bool = Field(default=False, description="mark the session cookie Secure (behind HTTPS)")
    allowed_origins: Annotated[list[str], NoDecode] = Field(
        default_factory=list, description="origins besides the page's own that may change state or open the "
        "WebSocket, comma-separated (a reverse proxy's https://ops.example.org)")

    @field_validator("allowed_origins", mode="before")
    @classmethod
    def _origins(cls, v):
        if isinstance(v, str):
            v = [p.strip() for p in v.split(",") if p.strip()]
        for origin in v:
            if not re.match(r"^https?://[^/\s]+$", origin):
                raise ValueError(f"{origin!r} is not an origin such as https://ops.example.org (no path)")
        return [o.rstrip("/").lower() for o in v]


LOOPBACK_HOSTS = ("127.0.0.1", "localhost", "::1")
STATE_CHANGING = ("POST", "PUT", "PATCH", "DELETE")


def host_name(host_header: str) -> str:
    """The name part of a Host header: ``[::1]:8000`` -> ``::1``, ``localhost:8000`` -> ``localhost``."""
    h = host_header.strip().lower()
    if h.startswith("["):
        return h[1:h.find("]")] if "]" in h else h
    return h.rsplit(":", 1)[0] if h.count(":") == 1 else h


def request_refusal(settings: "UISettings", method: str, headers) -> str | None:
    """Why a request (or a WebSocket handshake, ``method`` "WS") must be refused, or None.

    On a loopback listener only loopback names may appear in Host: a page that rebinds its own
    DNS name to 127.0.0.1 still sends its name, so it is refused. A browser names the page that
    made a request in Origin; a state change or a WebSocket from another page is refused (a
    script without Origin, such as curl, is not a page in someone's browser)."""
    host = headers.get("host", "")
    allowed_hosts = {*LOOPBACK_HOSTS, *(host_name(o.split("://", 1)[1]) for o in settings.allowed_origins)}
    if settings.host in LOOPBACK_HOSTS and host_name(host) not in allowed_hosts:
        return f"unexpected Host {host!r}: this UI answers to {', '.join(sorted(allowed_hosts))} only"
    if method not in (*STATE_CHANGING, "WS"):
        return None
    origin = headers.get("origin")
    if origin is None:
        if headers.get("sec-fetch-site") == "cross-site":
            return "a request from another site may not change anything here"
        return None
    origin = origin.rstrip("/").lower()
    own = {f"{scheme}://{host.lower()}" for scheme in ("http", "https")}
    if origin in own or origin in settings.allowed_origins:
        return None
    return f"origin {origin!r} may not change anything here (allowed: this page's own" + \
        (f", {', '.join(settings.allowed_origins)})" if settings.allowed_origins else ")")


def audio_event(text: str) -> tuple[AudioChunk, str | None] | str:
    """A browser's audio message and the operator it names, or the reason it is refused."""
    try:
        obj = json.loads(text)
    except json.JSONDecodeError as exc:
        return f"not JSON: {exc.msg}"
    if not isinstance(obj, dict) or obj.get("type") != "audio":
        return "only {\"type\": \"audio\", …} messages are accepted here"
    obj.pop("type")
    operator = obj.pop("operator", None)
    if operator is not None and (not isinstance(operator, str) or not 0 < len(operator) <= 100):
        return "bad audio chunk: operator: a name of 1–100 characters"
    try:
        return AudioChunk.model_validate(obj), operator
    except ValidationError as exc:
        where, what = first_problem(exc)
        return f"bad audio chunk: {where}: {what}"


def own_stream(client_id: str, chunk: AudioChunk) -> AudioChunk | str:
    """The chunk under a stream id that starts with its browser connection's, so that transcripts
    find their way back to that browser and no page can speak into another's stream."""
    stream = f"{client_id}.{chunk.stream_id}"
    try:
        check_name(stream, "audio stream")
    except BadKeyName as exc:
        return str(exc)
    return chunk.model_copy(update={"stream_id": stream})


def conflict_response(reply: PlanReply, **extra):
    """409 with who changed the draft since the version the operator was looking at."""
    from fastapi.responses import JSONResponse

    c = reply.conflict
    body = ConflictBody(detail=f"the draft changed: it is at version {c.current_version}"
                               f"{f' (by {c.changed_by})' if c.changed_by else ''}, not {c.base_version}; "
                               "nothing was saved", base_version=c.base_version, current_version=c.current_version,
                        changed_by=c.changed_by, authors=c.authors, current=c.current, **extra)
    return JSONResponse(status_code=409, content=json.loads(body.model_dump_json()))


def health_status(services: list[dict]) -> str:
    """``ok`` when a planner and a translator are up and no service says it is degraded (its
    watchdog saw a query stuck past its budget); ``degraded`` otherwise."""
    up = {s["service"] for s in services}
    if not {"planner", "translator"} <= up or any(s["state"] == "degraded" for s in services):
        return "degraded"
    return "ok"


def get_bus(request: Request) -> Bus:
    return request.app.state.bus


BusDep = Annotated[Bus, Depends(get_bus)]
ERRORS = {422: {"model": ErrorBody, "description": "the request is not valid: the detail says which part and why"},
          502: {"model": ErrorBody, "description": "the service answered with an error of its own"},
          503: {"model": ErrorBody, "description": "the service that would answer is not running"},
          504: {"model": ErrorBody, "description": "the service is running but did not answer in time"}}
FORBIDDEN = {403: {"model": ErrorBody, "description": "another page's origin, an unexpected Host, or a role "
                                                    "below the one needed"}}
ERRORS.update(FORBIDDEN)
VersionQuery = Annotated[int | None, Query(ge=1, le=MAX_VERSION)]


def validation_detail(errors) -> str:
    """FastAPI's list of validation errors as the one string ``{"detail": …}`` documents. The
    list itself may hold the offending input (NaN, a lone surrogate) that JSON cannot carry."""
    parts = []
    for e in list(errors)[:3]:
        where = ".".join(str(p) for p in e.get("loc", ()) if p != "body") or "body"
        parts.append(f"{where}: {e.get('msg', 'invalid')}")
    more = len(errors) - len(parts)
    return "; ".join(parts) + (f" (and {more} more)" if more > 0 else "")


async def on_validation_error(_request: Request, exc: RequestValidationError):
    from fastapi.responses import JSONResponse

    return JSONResponse(status_code=422, content={"detail": validation_detail(exc.errors())})
CHANGES = {409: {"model": ConflictBody}, **ERRORS}


WEB = Path(__file__).with_name("web")
# Only these parts of the npm packages are served: the page's libraries and the coastline.
VENDOR = {"leaflet": "leaflet/dist", "topojson": "topojson-client/dist", "world-atlas": "world-atlas"}


def mount_web(app: FastAPI) -> None:
    from fastapi.responses import FileResponse, HTMLResponse
    from fastapi.staticfiles import StaticFiles

    app.mount("/static", StaticFiles(directory=WEB / "static"), name="static")
    missing = [pkg for pkg, sub in VENDOR.items() if not (WEB / "node_modules" / sub).is_dir()]
    for name, sub in VENDOR.items():
        if name not in missing:
            app.mount(f"/vendor/{name}", StaticFiles(directory=WEB / "node_modules" / sub), name=f"vendor-{name}")

    @app.get("/", include_in_schema=False)
    def index():
        if missing:
            return HTMLResponse(f"<h1>Word2Wave</h1><p>The map page needs its web libraries: run <code>npm ci</code> in "
                                f"<code>{WEB}</code> (or <code>make run</code>). Missing: {', '.join(missing)}.</p>",
                                status_code=503)
        return FileResponse(WEB / "static" / "index.html")


class Auth:
    """Who is asking. Without a user file everyone is a supervisor named by the page, as on a
    single-operator laptop; with one, a valid session cookie is needed and names the author."""

    def __init__(self, settings: UISettings, clock=None, throttle: SignInThrottle | None = None) -> None:
        self.users = UserStore.load(settings.users) if settings.users else None
        self.sessions = SessionStore(settings.session_ttl_s, **({"clock": clock} if clock else {}))
        self.throttle = throttle or SignInThrottle()

    def session(self, token: str | None) -> Session:
        found = self.sessions.get(token)
        if isinstance(found, str):
            raise HTTPException(401, found)
        return found

    def user(self, token: str | None) -> User:
        # without a user file the body's author names the change (see ``author`` below)
        return User("operator", "supervisor") if self.users is None else self.session(token).user

    def need(self, role: str):
        def dep(request: Request) -> User:
            user = self.user(request.cookies.get(COOKIE))
            if not user.may(role):
                raise HTTPException(403, f"{user.name} is a {user.role}; this needs a {role} or above")
            return user
        return dep


def create_app(settings: UISettings | None = None, bus: Bus | None = None, clock=None,
               throttle: SignInThrottle | None = None) -> FastAPI:
    settings = settings or UISettings()
    live = LiveState()
    auth = Auth(settings, clock, throttle)
    # plain defaults, not Annotated aliases: these are local names, which FastAPI cannot
    # resolve from this module's postponed annotations
    viewer, operator, supervisor = (Depends(auth.need(r)) for r in ("viewer", "operator", "supervisor"))

    def author(user: User, claimed: str) -> str:
        return claimed if auth.users is None else user.name

    @asynccontextmanager
    async def lifespan(app: FastAPI):
        b = bus or await asyncio.to_thread(ZenohBus.open, settings.vessel, settings.connect,
                                            identity=settings.identity("ui"))
        app.state.bus = b
        attach(b, live)
        from shared.service import announce, supervised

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
    app.state.live = live
    app.state.settings = settings
    app.state.auth = auth
    app.add_exception_handler(RequestValidationError, on_validation_error)

    @app.middleware("http")
    async def same_origin_only(request: Request, call_next):
        from fastapi.responses import JSONResponse

        refusal = request_refusal(settings, request.method, request.headers)
        if refusal is not None:
            log.warning("refused %s %s: %s", request.method, request.url.path, refusal)
            return JSONResponse(status_code=403, content={"detail": refusal})
        return await call_next(request)

    mount_web(app)
    app.include_router(editor_routes.router, dependencies=[viewer])

    @app.post("/api/login", response_model=Me,
              responses={401: {"model": ErrorBody}, 404: {"model": ErrorBody, "description": "sign-in is off"},
                         429: {"model": ErrorBody, "description": "too many failed sign-ins: wait Retry-After seconds"},
                         **FORBIDDEN})
    def login(body: LoginBody, request: Request):
        from fastapi.responses import JSONResponse

        if auth.users is None:
            raise HTTPException(404, "sign-in is off: this UI has no user file (W2W_USERS)")
        address = request.client.host if request.client else "unknown"
        wait_s = auth.throttle.retry_after_s(body.name, address)
        if wait_s > 0:
            raise HTTPException(429, f"too many failed sign-ins: try again in {retry_after_header(wait_s)} s",
                                headers={"Retry-After": retry_after_header(wait_s)})
        user = auth.users.check(body.name, body.password)
        if user is None:
            auth.throttle.failed(body.name, address)
            log.warning("failed sign-in for %r from %s", body.name, address)
            raise HTTPException(401, "wrong name or password")
        auth.throttle.succeeded(body.name, address)
        token, session = auth.sessions.open(user)
        me = Me(name=user.name, role=user.role, expires_at_s=session.expires_at, sign_in=True)
        resp = JSONResponse(json.loads(me.model_dump_json()))
        resp.set_cookie(COOKIE, token, max_age=int(settings.session_ttl_s), httponly=True, samesite="strict",
                        secure=settings.secure_cookie, path="/")
        return resp

    @app.post("/api/logout", status_code=204)
    def logout(request: Request):
        from fastapi.responses import Response

        auth.sessions.close(request.cookies.get(COOKIE))
        resp = Response(status_code=204)
        resp.delete_cookie(COOKIE, path="/")
        return resp

    @app.get("/api/me", response_model=Me, responses={401: {"model": ErrorBody}})
    def me(request: Request) -> Me:
        if auth.users is None:
            return Me(name="", role="supervisor", expires_at_s=None, sign_in=False)
        session = auth.session(request.cookies.get(COOKIE))
        return Me(name=session.user.name, role=session.user.role, expires_at_s=session.expires_at, sign_in=True)

    def ask(b: Bus, key: str, msg, reply_cls, timeout_s: float, who: str, service: str = "planner"):
        # A service whose liveliness token is gone is answered at once (503), instead of after the
        # whole timeout; one that holds its token but does not answer in time is a 504.
        if not live.alive_names(service):
            raise HTTPException(503, f"no {who} is running")
        started = time.monotonic()
        try:
            return b.request_one(key, msg, reply_cls, timeout_s)
        except NoReplier:
            # Nobody answering before the timeout means nobody serves the key: the service died
            # a moment before its token's loss reached us (503); only a silent one is a 504.
            if time.monotonic() - started < timeout_s * 0.9:
                raise HTTPException(503, f"no {who} is running (it stopped answering)") from None
            raise HTTPException(504, f"the {who} did not answer within {timeout_s:g} s") from None
        except BusError as exc:
            raise HTTPException(502, f"the {who} failed: {exc}") from None

    def changed(reply: PlanReply) -> Draft:
        """The new version of a change the planner accepted (a conflict is answered before this)."""
        if reply.error or reply.draft is None:
            raise HTTPException(422, reply.error or "the planner returned no draft")
        live.on_draft(None, reply.draft)
        return reply.draft

    def propose(b: Bus, tokens: str, author: str, text: str | None, base_version: int | None) -> PlanReply:
        return ask(b, b.keys.plan, PlanRequest(tokens=tokens, author=author, text=text, base_version=base_version),
                   PlanReply, settings.plan_timeout_s, "planner")

    def pick_translator(name: str | None) -> str:
        alive = live.alive_names("translator")
        if name is not None:
            try:
                check_name(name, "translator")
            except BadKeyName as exc:
                raise HTTPException(422, str(exc)) from None
            if name not in alive:
                listed = ", ".join(alive) or "none"
                if ("translator", name) in live.seen:
                    raise HTTPException(503, f"translator {name!r} is not running (running: {listed})")
                raise HTTPException(404, f"there is no translator {name!r} (running: {listed})")
            return name
        if not alive:
            raise HTTPException(503, "no translator is running")
        return alive[0]

    @app.post("/api/translate", response_model=TranslateResponse,
              responses={404: {"model": ErrorBody, "description": "no translator of that name"}, **CHANGES})
    def translate(body: TranslateBody, b: BusDep, user: User = operator):
        name = pick_translator(body.translator)
        result: TranslateResult = ask(b, b.keys.translate(name), TranslateRequest(text=body.text), TranslateResult,
                                      settings.translate_timeout_s, f"translator {name!r}", service="translator")
        if result.error or not result.tokens:
            raise HTTPException(422, result.error or "the translator returned nothing")
        reply = propose(b, result.tokens, author(user, body.author), body.text, body.base_version)
        if reply.conflict is not None:
            return conflict_response(reply, tokens=result.tokens, text=body.text)
        draft = changed(reply)
        return TranslateResponse(tokens=draft.tokens, plan=draft.plan, draft=draft, translator=result.translator,
                                 confidence=result.confidence, uncertain=result.uncertain)

    @app.post("/api/plan", response_model=Draft, responses=CHANGES)
    def plan(body: PlanBody, b: BusDep, user: User = operator):
        """A new version from edited tokens. With ``base_version``, refused (409) if the draft has
        moved on from it; without, last writer wins."""
        reply = propose(b, body.tokens, author(user, body.author), body.text, body.base_version)
        return conflict_response(reply) if reply.conflict is not None else changed(reply)

    def step(b: Bus, key: str, body: StepBody, user: User):
        reply: PlanReply = ask(b, key, StepRequest(author=author(user, body.author), base_version=body.base_version),
                               PlanReply, settings.plan_timeout_s, "planner")
        return conflict_response(reply) if reply.conflict is not None else changed(reply)

    @app.post("/api/undo", response_model=Draft, responses=CHANGES)
    def undo(body: StepBody, b: BusDep, user: User = operator):
        """A new version equal to the one before the current step (Undo again goes further back)."""
        return step(b, b.keys.undo, body, user)

    @app.post("/api/redo", response_model=Draft, responses=CHANGES)
    def redo(body: StepBody, b: BusDep, user: User = operator):
        """A new version equal to the newest undone one; a new edit clears what Redo could bring back."""
        return step(b, b.keys.redo, body, user)

    @app.get("/api/history", response_model=HistoryReply, responses=ERRORS)
    def history(b: BusDep, before: VersionQuery = None, limit: Annotated[int, Query(ge=1, le=500)] = 30,
                _user: User = viewer) -> HistoryReply:
        """Versions newest first (without their plans), in one request."""
        try:
            query = HistoryQuery(before=before, limit=limit)
        except ValidationError as exc:
            where, what = first_problem(exc)
            raise HTTPException(422, f"{where}: {what}") from None
        return ask(b, b.keys.history, query, HistoryReply, settings.plan_timeout_s, "planner")

    @app.get("/api/draft", responses={404: {"model": ErrorBody}, **ERRORS})
    def draft(b: BusDep, version: VersionQuery = None, _user: User = viewer):
        if version is not None and version < 1:
            raise HTTPException(422, "version must be 1 or more")
        reply: PlanReply = ask(b, b.keys.draft_query, DraftQuery(version=version), PlanReply, settings.plan_timeout_s,
                               "planner")
        if reply.draft is None:
            raise HTTPException(404, reply.error or "no draft")
        return reply.draft

    @app.post("/api/approve", response_model=ApproveReply, responses={409: {"model": ApproveReply}, **ERRORS})
    def approve(body: ApproveBody, b: BusDep, user: User = supervisor):
        reply: ApproveReply = ask(b, b.keys.approve, ApproveRequest(version=body.version, author=author(user, body.author)),
                                  ApproveReply, settings.plan_timeout_s, "planner")
        if not reply.approved:
            from fastapi.responses import JSONResponse

            return JSONResponse(status_code=409, content=json.loads(reply.model_dump_json()))
        return reply

    @app.post("/api/upload", response_model=UploadStatus, status_code=202, responses={409: {"model": UploadStatus}, **ERRORS})
    def upload(body: UploadBody, b: BusDep, user: User = supervisor):
        """Start uploading the approved current draft; progress arrives on the WebSocket."""
        status: UploadStatus = ask(b, b.keys.upload, UploadRequest(version=body.version, author=author(user, body.author),
                                                                  to=body.to),
                                   UploadStatus, settings.plan_timeout_s, "planner")
        if status.state == "failed":
            from fastapi.responses import JSONResponse

            return JSONResponse(status_code=409, content=json.loads(status.model_dump_json()))
        return status

    @app.get("/api/health", response_model=Health)
    def health(request: Request) -> Health:
        """Open to all, for the launcher and container health checks; which services run is
        shown only to a signed-in operator."""
        services = live.services()
        ok = health_status(services)
        if auth.users is not None and isinstance(auth.sessions.get(request.cookies.get(COOKIE)), str):
            services = []
        return Health(status=ok, vessel=settings.vessel, services=services)

    @app.get("/api/config")
    def config(_user: User = viewer) -> dict:
        return {"vessel": settings.vessel, "tiles_url": settings.tiles_url}

    @app.get("/api/translators")
    def translators(_user: User = viewer) -> list[str]:
        return live.alive_names("translator")

    @app.get("/api/export/{fmt}", responses={404: {"model": ErrorBody}, 409: {"model": ErrorBody}, **ERRORS})
    def export(fmt: str, b: BusDep, version: VersionQuery = None, unapproved: bool = False, user: User = viewer):
        """A version as a file. One that is not approved is refused unless ``unapproved=1``; its
        file name then ends in ``-unapproved`` and the GeoJSON and .plan say so inside."""
        from fastapi.responses import Response

        from services.planner.exports import FORMATS
        from services.planner.exports.status import export_refusal, export_status, file_name, mark
        from shared.language import parse_mission

        if fmt not in FORMATS:
            raise HTTPException(404, f"no export format {fmt!r}: choose one of {', '.join(FORMATS)}")
        d = draft(b, version, user)
        refusal = export_refusal(d, unapproved)
        if refusal is not None:
            raise HTTPException(409, refusal)
        f = FORMATS[fmt]
        text = mark(fmt, f.write(parse_mission(d.tokens), d.plan), export_status(d))
        return Response(text, media_type=f.media_type,
                        headers={"content-disposition": f'attachment; filename="{file_name(d, fmt)}"'})

    @app.websocket("/api/ws")
    async def events(ws: WebSocket) -> None:
        """Server → browser: every change (draft, services, transcripts, upload, position).
        Browser → server: audio chunks for the ASR service (an operator's, not a viewer's)."""
        refusal = request_refusal(settings, "WS", ws.headers)
        if refusal is not None:
            log.warning("refused a WebSocket: %s", refusal)
            await ws.close(code=4403, reason=refusal[:120])
            return
        try:
            user = auth.user(ws.cookies.get(COOKIE))
        except HTTPException as exc:
            await ws.close(code=4401, reason=str(exc.detail))
            return
        await ws.accept()
        loop = asyncio.get_running_loop()
        q = live.add_client(loop)
        client_id = secrets.token_hex(4)

        async def outgoing() -> None:
            await ws.send_json({"type": "services", "data": live.services()})
            if live.draft is not None:
                await ws.send_json({"type": "draft", "data": json.loads(live.draft.model_dump_json())})
            while True:
                await ws.send_json(await q.get())

        async def incoming() -> None:
            while True:
                event = audio_event(await ws.receive_text())
                if not isinstance(event, str) and not user.may("operator"):
                    event = f"{user.name} is a {user.role}: only an operator may speak a mission"
                if not isinstance(event, str):
                    chunk, claimed = event
                    event = own_stream(client_id, chunk)
                if isinstance(event, str):
                    await ws.send_json({"type": "error", "detail": event})
                    continue
                live.own_stream(event.stream_id, (loop, q), author(user, claimed or "someone"))
                await asyncio.to_thread(ws.app.state.bus.publish, ws.app.state.bus.keys.audio(event.stream_id), event)

        tasks = [asyncio.create_task(outgoing()), asyncio.create_task(incoming())]
        try:
            await asyncio.wait(tasks, return_when=asyncio.FIRST_COMPLETED)
        finally:
            for t in tasks:
                t.cancel()
            live.remove_client(loop, q)

    return app
