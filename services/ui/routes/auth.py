"""Signing in and out, and who the page's user is."""

from __future__ import annotations

import json
import logging

from fastapi import APIRouter, HTTPException, Request
from fastapi.responses import JSONResponse, Response

from ..api import ErrorBody, LoginBody, Me
from ..auth import COOKIE, retry_after_header
from ..deps import AuthDep, SettingsDep
from ..responses import FORBIDDEN

log = logging.getLogger("w2w.ui")
router = APIRouter(prefix="/api")


@router.post("/login", response_model=Me,
             responses={401: {"model": ErrorBody}, 404: {"model": ErrorBody, "description": "sign-in is off"},
                        429: {"model": ErrorBody, "description": "too many failed sign-ins: wait Retry-After seconds"},
                        **FORBIDDEN})
def login(body: LoginBody, request: Request, auth: AuthDep, settings: SettingsDep) -> JSONResponse:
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


@router.post("/logout", status_code=204)
def logout(request: Request, auth: AuthDep) -> Response:
    auth.sessions.close(request.cookies.get(COOKIE))
    resp = Response(status_code=204)
    resp.delete_cookie(COOKIE, path="/")
    return resp


@router.get("/me", response_model=Me, responses={401: {"model": ErrorBody}})
def me(request: Request, auth: AuthDep) -> Me:
    if auth.users is None:
        return Me(name="", role="supervisor", expires_at_s=None, sign_in=False)
    session = auth.session(request.cookies.get(COOKIE))
    return Me(name=session.user.name, role=session.user.role, expires_at_s=session.expires_at, sign_in=True)
