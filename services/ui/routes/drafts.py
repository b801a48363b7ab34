"""The shared draft: new versions from tokens, undo and redo, its history, a version, approval."""

from __future__ import annotations

from typing import Annotated

from fastapi import APIRouter, HTTPException, Query
from fastapi.responses import JSONResponse
from pydantic import ValidationError

from shared.language import first_problem
from shared.messages import ApproveReply, ApproveRequest, Draft, HistoryQuery, HistoryReply

from ..api import ApproveBody, ErrorBody, PlanBody, StepBody
from ..deps import AuthDep, Operator, Services, ServicesDep, Supervisor, Viewer
from ..responses import CHANGES, ERRORS, VersionQuery, conflict_response, json_response

router = APIRouter(prefix="/api")


@router.post("/plan", response_model=Draft, responses=CHANGES)
def plan(body: PlanBody, services: ServicesDep, auth: AuthDep, user: Operator) -> Draft | JSONResponse:
    """A new version from edited tokens. With ``base_version``, refused (409) if the draft has
    moved on from it; without, last writer wins."""
    reply = services.propose(body.tokens, auth.author(user, body.author), body.text, body.base_version)
    return conflict_response(reply) if reply.conflict is not None else services.changed(reply)


def step(services: Services, key: str, body: StepBody, author: str) -> Draft | JSONResponse:
    reply = services.step(key, author, body.base_version)
    return conflict_response(reply) if reply.conflict is not None else services.changed(reply)


@router.post("/undo", response_model=Draft, responses=CHANGES)
def undo(body: StepBody, services: ServicesDep, auth: AuthDep, user: Operator) -> Draft | JSONResponse:
    """A new version equal to the one before the current step (Undo again goes further back)."""
    return step(services, services.bus.keys.undo, body, auth.author(user, body.author))


@router.post("/redo", response_model=Draft, responses=CHANGES)
def redo(body: StepBody, services: ServicesDep, auth: AuthDep, user: Operator) -> Draft | JSONResponse:
    """A new version equal to the newest undone one; a new edit clears what Redo could bring back."""
    return step(services, services.bus.keys.redo, body, auth.author(user, body.author))


@router.get("/history", response_model=HistoryReply, responses=ERRORS)
def history(services: ServicesDep, _user: Viewer, before: VersionQuery = None,
            limit: Annotated[int, Query(ge=1, le=500)] = 30) -> HistoryReply:
    """Versions newest first (without their plans), in one request."""
    try:
        query = HistoryQuery(before=before, limit=limit)
    except ValidationError as exc:
        where, what = first_problem(exc)
        raise HTTPException(422, f"{where}: {what}") from None
    return services.planner(services.bus.keys.history, query, HistoryReply)


@router.get("/draft", response_model=None, responses={404: {"model": ErrorBody}, **ERRORS})
def draft(services: ServicesDep, _user: Viewer, version: VersionQuery = None) -> Draft:
    if version is not None and version < 1:
        raise HTTPException(422, "version must be 1 or more")
    return services.draft(version)


@router.post("/approve", response_model=ApproveReply, responses={409: {"model": ApproveReply}, **ERRORS})
def approve(body: ApproveBody, services: ServicesDep, auth: AuthDep, user: Supervisor) -> ApproveReply | JSONResponse:
    reply = services.planner(services.bus.keys.approve,
                             ApproveRequest(version=body.version, author=auth.author(user, body.author)), ApproveReply)
    return json_response(409, reply) if not reply.approved else reply
