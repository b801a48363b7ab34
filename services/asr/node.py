"""ASR service wiring. The recognition engines come with their own issue; until a model is
loaded the service runs, says "no model" with the steps to get one, and drops audio."""

from __future__ import annotations

import logging
from pathlib import Path

from pydantic import Field

from shared.bus import Bus
from shared.messages import AudioChunk, ServiceStatus
from shared.service import run_service
from shared.settings import ServiceSettings

from .models import vosk_model_state

log = logging.getLogger("w2w.asr")


class ASRSettings(ServiceSettings):
    vosk_model: Path | None = Field(default=None, description="folder of an unpacked Vosk model")


def wire(bus: Bus, settings: ASRSettings) -> ServiceStatus:
    state = vosk_model_state(settings.vosk_model)
    dropped = {"chunks": 0}

    def on_audio(key: str, chunk: AudioChunk) -> None:
        dropped["chunks"] += 1
        if dropped["chunks"] == 1 or dropped["chunks"] % 500 == 0:
            log.warning("audio on %s dropped (%d chunks so far): %s", key, dropped["chunks"], state.detail)

    bus.subscribe(bus.keys.audio(), AudioChunk, on_audio)
    if state.ready:  # a model is there, but the streaming engine is not part of this service yet
        return ServiceStatus(service="asr", name=settings.name, state="degraded", model=str(settings.vosk_model),
                             detail=f"{state.detail}; streaming recognition is not available in this version")
    return ServiceStatus(service="asr", name=settings.name, state="no_model", detail=state.detail)


def main(settings: ASRSettings) -> int:
    return run_service("asr", settings, lambda bus: wire(bus, settings))
