"""Recorder wiring: subscribe to everything, keep what decodes, write it to MCAP."""

from __future__ import annotations

import logging
from pathlib import Path

from pydantic import Field

from shared.bus import Bus, RawSample
from shared.codec import CodecError, decode_any, schema_of
from shared.keys import EVERYTHING
from shared.messages import ServiceStatus
from shared.recording import Recorder, new_recording_path
from shared.service import run_service
from shared.settings import ServiceSettings

log = logging.getLogger("w2w.recorder")


class RecorderSettings(ServiceSettings):
    name: str = "recorder"
    dir: Path = Field(default=Path("recordings"), description="folder for the MCAP files")


def make_sink(recorder: Recorder, counters: dict):
    """The sample handler: a message that does not decode as its own schema is logged and
    dropped, so the recording holds only messages a reader can trust."""

    def on_sample(s: RawSample) -> None:
        try:
            decode_any(s.data, s.encoding)
        except CodecError as exc:
            counters["dropped"] = counters.get("dropped", 0) + 1
            log.warning("not recorded, %s: %s", s.key, exc)
            return
        recorder.write(s.key, schema_of(s.encoding), s.data, log_time_ns=s.timestamp_ns)

    return on_sample


def main(settings: RecorderSettings) -> int:
    path = new_recording_path(settings.dir)
    recorder = Recorder(path)
    counters: dict = {}

    def wire(bus: Bus) -> ServiceStatus:
        bus.subscribe_raw(EVERYTHING, make_sink(recorder, counters))
        return ServiceStatus(service="recorder", name=settings.name, state="ready", detail=f"recording to {path}")

    try:
        return run_service("recorder", settings, wire)
    finally:
        recorder.close()
        log.info("recorded %d messages to %s (%d dropped)", recorder.count, path, counters.get("dropped", 0))
