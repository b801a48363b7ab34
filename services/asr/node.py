"""ASR service wiring: audio chunks from the bus, transcripts back onto it.

Recognition runs on one worker thread fed by a queue, so a slow engine never holds up the bus's
callbacks; each stream_id has its own recogniser. With no engine that can start (the one
asked for lacks its model or package) the service still runs, says why in its status, and drops audio.
"""

from __future__ import annotations

import logging
import queue
import threading
from pathlib import Path
from typing import Literal

from pydantic import Field

from shared.bus import Bus
from shared.messages import AudioChunk, ServiceStatus
from shared.service import run_service
from shared.settings import ServiceSettings

from .audio import AudioError
from .endpoint import EndpointConfig
from .engines import Engine, EngineError
from .models import vosk_model_state
from .recognize import StreamRecognizer
from .whisper import WhisperConfig

log = logging.getLogger("w2w.asr")
MAX_STREAMS = 16


class ASRSettings(ServiceSettings):
    engine: Literal["auto", "vosk", "whisper", "pocketsphinx"] = Field(
        default="auto", description="auto: Vosk when a model is configured, else Whisper when installed, "
        "else PocketSphinx")
    vosk_model: Path | None = Field(default=None, description="folder of an unpacked Vosk model")
    whisper_model: Path | None = Field(default=None, description="a CTranslate2 Whisper model folder "
                                       "(default: Whisper base from the installed packages)")
    whisper_threads: int = Field(default=2, ge=1, le=64, description="CPU threads Whisper decodes with")
    whisper_beam_size: int = Field(default=1, ge=1, le=10, description="Whisper's beam for the partials (1: greedy, "
                                   "fastest)")
    whisper_final_beam_size: int = Field(default=1, ge=1, le=10, description="Whisper's beam for the decode that "
                                         "gives the final transcript")
    whisper_partial_interval_s: float = Field(default=1.0, ge=0.2, le=10.0,
                                              description="new audio between two partial decodes, at least")
    vocabulary: bool = Field(default=True, description="bias recognition to the mission vocabulary")
    silence_s: float = Field(default=0.8, gt=0.1, le=5.0, description="silence that ends an utterance")


def whisper_config(settings: ASRSettings) -> WhisperConfig:
    return WhisperConfig(cpu_threads=settings.whisper_threads, beam_size=settings.whisper_beam_size,
                         final_beam_size=settings.whisper_final_beam_size,
                         partial_interval_s=settings.whisper_partial_interval_s)


def wire(bus: Bus, settings: ASRSettings, engine: Engine | None = None):
    from .select import open_engine, vosk_hint

    if engine is None:
        try:
            engine = open_engine(settings.engine, settings.vosk_model, settings.vocabulary,
                                 settings.whisper_model, whisper_config(settings))
        except EngineError as exc:
            return _without_engine(bus, settings, str(exc))
    streams: dict[str, StreamRecognizer] = {}
    work: queue.Queue = queue.Queue(maxsize=2000)
    endpoint = EndpointConfig(silence_s=settings.silence_s)

    info = engine.info
    detail = f"{info.name}, mission vocabulary {'on' if info.vocabulary else 'off'}"
    if info.name != "vosk" and (hint := vosk_hint(settings.vosk_model)):
        detail += f". For Vosk instead: {hint}"
    rtf = {"last": None}

    def status() -> ServiceStatus:
        return ServiceStatus(service="asr", name=settings.name, state="ready", model=info.model, detail=detail,
                             sample_rate_hz=info.sample_rate_hz, rtf=rtf["last"])

    def worker() -> None:
        while (chunk := work.get()) is not None:
            rec = streams.get(chunk.stream_id)
            if rec is None:
                if len(streams) >= MAX_STREAMS:
                    streams.pop(next(iter(streams))).close()  # the oldest stream gives way
                rec = streams[chunk.stream_id] = StreamRecognizer(chunk.stream_id, engine, endpoint)
            try:
                transcripts = rec.push_chunk(chunk)
            except AudioError as exc:
                log.warning("%s", exc)
                continue
            final = any(t.final for t in transcripts)
            if final and rec.timing.rtf is not None:  # before the final goes out: a status query after it sees it
                rtf["last"] = round(rec.timing.rtf, 3)
            for t in transcripts:
                bus.publish(bus.keys.transcript(chunk.stream_id), t)
            if final:
                bus.publish(bus.keys.status("asr", settings.name), status())
            if chunk.final:
                streams.pop(chunk.stream_id).close()

    def on_audio(_key: str, chunk: AudioChunk) -> None:
        try:
            work.put_nowait(chunk)
        except queue.Full:
            log.warning("recognition is behind: a chunk of %s dropped", chunk.stream_id)

    threading.Thread(target=worker, name="asr-worker", daemon=True).start()
    bus.subscribe(bus.keys.audio(), AudioChunk, on_audio)
    log.info("recognising with %s (%s)", engine.info.name, engine.info.model)
    return status


def _without_engine(bus: Bus, settings: ASRSettings, why: str) -> ServiceStatus:
    dropped = {"chunks": 0}

    def on_audio(key: str, chunk: AudioChunk) -> None:
        dropped["chunks"] += 1
        if dropped["chunks"] == 1 or dropped["chunks"] % 500 == 0:
            log.warning("audio on %s dropped (%d chunks so far): %s", key, dropped["chunks"], why)

    bus.subscribe(bus.keys.audio(), AudioChunk, on_audio)
    state = vosk_model_state(settings.vosk_model)
    return ServiceStatus(service="asr", name=settings.name, state="no_model",
                         detail=why if state.ready or settings.engine != "auto" else f"{why} {state.detail}")


def main(settings: ASRSettings) -> int:
    return run_service("asr", settings, lambda bus: wire(bus, settings))
