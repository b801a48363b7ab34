"""What the translator service does with a request: plain functions, no bus."""

from __future__ import annotations

import time

from shared.messages import Doubt, TranslateRequest, TranslateResult

from .errors import TranslationError
from .translate import Translator


def model_id(translator: Translator) -> str:
    return f"w2w-t5/{translator.backend.name}/{translator.backend.device}"


def handle_translate(translator: Translator, name: str, req: TranslateRequest) -> TranslateResult:
    start = time.perf_counter()
    base = {"request_id": req.request_id, "translator": name, "model": model_id(translator)}
    try:
        t = translator.translate(req.text, from_speech=req.from_speech)
    except TranslationError as exc:
        return TranslateResult(**base, error=str(exc), latency_ms=(time.perf_counter() - start) * 1000)
    return TranslateResult(**base, tokens=t.tokens, confidence=t.confidence,
                           uncertain=[Doubt(index=d.index, reason=d.reason) for d in t.uncertain],
                           latency_ms=(time.perf_counter() - start) * 1000)
