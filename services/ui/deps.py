"""What a route may ask FastAPI for, as ``Annotated`` dependencies: the bus, the live state, the
settings, who is asking (and whether their role suffices), and the calls to the other services.

A route names what it needs in its signature (``bus: BusDep``, ``user: Operator``); the objects
themselves are made once by `create_app` and kept on ``app.state``."""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import Annotated, TypeVar

from fastapi import Depends, HTTPException, Request
from fastapi.requests import HTTPConnection

from shared.bus import Bus, BusError, NoReplier
from shared.keys import BadKeyName, check_name
from shared.messages import Draft, DraftQuery, Message, PlanReply, PlanRequest, StepRequest

from .auth import COOKIE, Session, SessionStore, SignInThrottle, User, UserStore
from .settings import UISettings
from .state import LiveState

R = TypeVar("R", bound=Message)


class Auth:
    """Who is asking. Without a user file everyone is a supervisor named by the page, as on a
    single-operator laptop; with one, a valid session cookie is needed and names the author."""

    def __init__(self, settings: UISettings, clock: Callable[[], float] | None = None,
                 throttle: SignInThrottle | None = None) -> None:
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

    def author(self, user: User, claimed: str) -> str:
        """Who a change is recorded as: the signed-in user, or without sign-in whom the page names."""
        return claimed if self.users is None else user.name


def get_bus(conn: HTTPConnection) -> Bus:
    bus: Bus = conn.app.state.bus
    return bus


def get_live(conn: HTTPConnection) -> LiveState:
    live: LiveState = conn.app.state.live
    return live


def get_settings(conn: HTTPConnection) -> UISettings:
    settings: UISettings = conn.app.state.settings
    return settings


def get_auth(conn: HTTPConnection) -> Auth:
    auth: Auth = conn.app.state.auth
    return auth


BusDep = Annotated[Bus, Depends(get_bus)]
LiveDep = Annotated[LiveState, Depends(get_live)]
SettingsDep = Annotated[UISettings, Depends(get_settings)]
AuthDep = Annotated[Auth, Depends(get_auth)]


def require(role: str) -> Callable[[Request, Auth], User]:
    """A dependency that is the user asking, refused (401/403) unless signed in with ``role`` or above."""

    def user_with_role(request: Request, auth: AuthDep) -> User:
        user = auth.user(request.cookies.get(COOKIE))
        if not user.may(role):
            raise HTTPException(403, f"{user.name} is a {user.role}; this needs a {role} or above")
        return user

    return user_with_role


Viewer = Annotated[User, Depends(require("viewer"))]
Operator = Annotated[User, Depends(require("operator"))]
Supervisor = Annotated[User, Depends(require("supervisor"))]


class Services:
    """Queries to the other services, with the answers the API documents: 503 at once when the
    service is not running, 504 when it runs but is silent, 502 when it answers with an error."""

    def __init__(self, bus: Bus, live: LiveState, settings: UISettings) -> None:
        self.bus, self.live, self.settings = bus, live, settings

    def ask(self, key: str, msg: Message, reply_cls: type[R], timeout_s: float, who: str,
            service: str = "planner") -> R:
        # A service whose liveliness token is gone is answered at once (503), instead of after the
        # whole timeout; one that holds its token but does not answer in time is a 504.
        if not self.live.alive_names(service):
            raise HTTPException(503, f"no {who} is running")
        started = time.monotonic()
        try:
            return self.bus.request_one(key, msg, reply_cls, timeout_s)
        except NoReplier:
            # Nobody answering before the timeout means nobody serves the key: the service died
            # a moment before its token's loss reached us (503); only a silent one is a 504.
            if time.monotonic() - started < timeout_s * 0.9:
                raise HTTPException(503, f"no {who} is running (it stopped answering)") from None
            raise HTTPException(504, f"the {who} did not answer within {timeout_s:g} s") from None
        except BusError as exc:
            raise HTTPException(502, f"the {who} failed: {exc}") from None

    def planner(self, key: str, msg: Message, reply_cls: type[R]) -> R:
        return self.ask(key, msg, reply_cls, self.settings.plan_timeout_s, "planner")

    def changed(self, reply: PlanReply) -> Draft:
        """The new version of a change the planner accepted (a conflict is answered before this)."""
        if reply.error or reply.draft is None:
            raise HTTPException(422, reply.error or "the planner returned no draft")
        self.live.on_draft(None, reply.draft)
        return reply.draft

    def propose(self, tokens: str, author: str, text: str | None, base_version: int | None) -> PlanReply:
        return self.planner(self.bus.keys.plan, PlanRequest(tokens=tokens, author=author, text=text,
                                                            base_version=base_version), PlanReply)

    def step(self, key: str, author: str, base_version: int | None) -> PlanReply:
        return self.planner(key, StepRequest(author=author, base_version=base_version), PlanReply)

    def draft(self, version: int | None) -> Draft:
        """A version of the draft (the current one without ``version``), 404 when there is none."""
        reply = self.planner(self.bus.keys.draft_query, DraftQuery(version=version), PlanReply)
        if reply.draft is None:
            raise HTTPException(404, reply.error or "no draft")
        return reply.draft

    def pick_translator(self, name: str | None) -> str:
        alive = self.live.alive_names("translator")
        if name is not None:
            try:
                check_name(name, "translator")
            except BadKeyName as exc:
                raise HTTPException(422, str(exc)) from None
            if name not in alive:
                listed = ", ".join(alive) or "none"
                if ("translator", name) in self.live.seen:
                    raise HTTPException(503, f"translator {name!r} is not running (running: {listed})")
                raise HTTPException(404, f"there is no translator {name!r} (running: {listed})")
            return name
        if not alive:
            raise HTTPException(503, "no translator is running")
        return alive[0]


def get_services(bus: BusDep, live: LiveDep, settings: SettingsDep) -> Services:
    return Services(bus, live, settings)


ServicesDep = Annotated[Services, Depends(get_services)]
