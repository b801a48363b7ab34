"""The error answers every route documents, and how they are written."""

from __future__ import annotations

import json
from collections.abc import Sequence
from typing import Annotated, Any

from fastapi import Query, Request
from fastapi.exceptions import RequestValidationError
from fastapi.responses import JSONResponse

from shared.messages import PlanReply

from .api import MAX_VERSION, ConflictBody, ErrorBody

ERRORS: dict[int | str, dict[str, Any]] = {
    422: {"model": ErrorBody, "description": "the request is not valid: the detail says which part and why"},
    502: {"model": ErrorBody, "description": "the service answered with an error of its own"},
    503: {"model": ErrorBody, "description": "the service that would answer is not running"},
    504: {"model": ErrorBody, "description": "the service is running but did not answer in time"}}
FORBIDDEN: dict[int | str, dict[str, Any]] = {
    403: {"model": ErrorBody, "description": "another page's origin, an unexpected Host, or a role below the one needed"}}
ERRORS.update(FORBIDDEN)
CHANGES: dict[int | str, dict[str, Any]] = {409: {"model": ConflictBody}, **ERRORS}
VersionQuery = Annotated[int | None, Query(ge=1, le=MAX_VERSION)]


def json_response(status_code: int, model: Any) -> JSONResponse:
    """A model as the body of an answer whose status is not the route's usual one."""
    return JSONResponse(status_code=status_code, content=json.loads(model.model_dump_json()))


def conflict_response(reply: PlanReply, **extra: str | None) -> JSONResponse:
    """409 with who changed the draft since the version the operator was looking at."""
    c = reply.conflict
    assert c is not None, "only a conflict is answered with a conflict"
    body = ConflictBody(detail=f"the draft changed: it is at version {c.current_version}"
                               f"{f' (by {c.changed_by})' if c.changed_by else ''}, not {c.base_version}; "
                               "nothing was saved", base_version=c.base_version, current_version=c.current_version,
                        changed_by=c.changed_by, authors=c.authors, current=c.current, **extra)
    return json_response(409, body)


def validation_detail(errors: Sequence[Any]) -> str:
    """FastAPI's list of validation errors as the one string ``{"detail": …}`` documents. The
    list itself may hold the offending input (NaN, a lone surrogate) that JSON cannot carry."""
    parts = []
    for e in list(errors)[:3]:
        where = ".".join(str(p) for p in e.get("loc", ()) if p != "body") or "body"
        parts.append(f"{where}: {e.get('msg', 'invalid')}")
    more = len(errors) - len(parts)
    return "; ".join(parts) + (f" (and {more} more)" if more > 0 else "")


async def on_validation_error(_request: Request, exc: Exception) -> JSONResponse:
    assert isinstance(exc, RequestValidationError)
    return JSONResponse(status_code=422, content={"detail": validation_detail(exc.errors())})
