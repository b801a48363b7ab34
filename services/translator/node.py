"""Translator service wiring: answers translation queries, announces itself by liveliness."""

from __future__ import annotations

from pathlib import Path
from typing import Literal

from pydantic import Field

from shared.bus import Bus
from shared.messages import ServiceStatus, TranslateRequest
from shared.service import run_service
from shared.settings import ServiceSettings

from .service import handle_translate, model_id
from .translate import DEFAULT_CHECKPOINT, Translator


class TranslatorSettings(ServiceSettings):
    backend: Literal["ctranslate2", "transformers"] = "ctranslate2"
    device: Literal["auto", "cpu", "cuda"] = "auto"
    checkpoint: Path = Field(default=DEFAULT_CHECKPOINT)


def wire(bus: Bus, settings: TranslatorSettings) -> ServiceStatus:
    translator = Translator(backend=settings.backend, checkpoint=settings.checkpoint, device=settings.device)
    bus.serve(bus.keys.translate(settings.name), TranslateRequest,
              lambda _key, req: handle_translate(translator, settings.name, req))
    return ServiceStatus(service="translator", name=settings.name, state="ready", model=model_id(translator),
                         device=translator.backend.device)


def main(settings: TranslatorSettings) -> int:
    return run_service("translator", settings, lambda bus: wire(bus, settings))
