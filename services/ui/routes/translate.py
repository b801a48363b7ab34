"""Plain English to a new draft version, through a translator and the planner."""

from __future__ import annotations

from fastapi import APIRouter, HTTPException
from fastapi.responses import JSONResponse

from shared.messages import TranslateRequest, TranslateResult

from ..api import ErrorBody, TranslateBody, TranslateResponse
from ..deps import AuthDep, Operator, ServicesDep
from ..responses import CHANGES, conflict_response

router = APIRouter(prefix="/api")


@router.post("/translate", response_model=TranslateResponse,
             responses={404: {"model": ErrorBody, "description": "no translator of that name"}, **CHANGES})
def translate(body: TranslateBody, services: ServicesDep, auth: AuthDep,
              user: Operator) -> TranslateResponse | JSONResponse:
    name = services.pick_translator(body.translator)
    result = services.ask(services.bus.keys.translate(name), TranslateRequest(text=body.text, from_speech=body.from_speech), TranslateResult,
                          services.settings.translate_timeout_s, f"translator {name!r}", service="translator")
    if result.error or not result.tokens:
        raise HTTPException(422, result.error or "the translator returned nothing")
    reply = services.propose(result.tokens, auth.author(user, body.author), body.text, body.base_version)
    if reply.conflict is not None:
        return conflict_response(reply, tokens=result.tokens, text=body.text)
    draft = services.changed(reply)
    return TranslateResponse(tokens=draft.tokens, plan=draft.plan, draft=draft, translator=result.translator,
                             confidence=result.confidence, uncertain=result.uncertain)
