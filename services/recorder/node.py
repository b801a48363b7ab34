"""Recorder wiring: subscribe to everything, keep what decodes, write it to MCAP."""

from __future__ import annotations

import logging
import time
from pathlib import Path

from pydantic import Field

from shared.bus import Bus, RawSample
from shared.codec import CodecError, decode_any, encode, schema_of
from shared.keys import EVERYTHING
from shared.messages import RecordingGap, ServiceStatus
from shared.recording import ReadResult, Recorder, iter_recording, new_recording_path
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


def newest_recording(folder: Path) -> Path | None:
    files = [p for p in folder.glob("*.mcap") if p.is_file()] if folder.is_dir() else []
    return max(files, key=lambda p: (p.stat().st_mtime_ns, p.name)) if files else None


def recording_gap(previous: Path, to_s: float) -> RecordingGap | None:
    """What a new recording should say first about ``previous``: nothing when it was closed
    cleanly (its footer is there), else the time from its last message to ``to_s``, in which
    nothing was recorded. Read as a stream, keeping only the last time: it may be large."""
    result = ReadResult()
    last_ns = None
    try:
        with open(previous, "rb") as f:
            for m in iter_recording(f, result):
                last_ns = m.log_time_ns if last_ns is None else max(last_ns, m.log_time_ns)
    except OSError as exc:
        result.damage = f"unreadable: {exc.strerror}"
    if result.complete:
        return None
    # with no message in it, the file's own times bound the gap (it was written until then)
    from_s = last_ns / 1e9 if last_ns is not None else previous.stat().st_mtime
    return RecordingGap(previous_file=previous.name, from_s=from_s, to_s=max(to_s, from_s),
                        previous_damage=result.damage)


def main(settings: RecorderSettings) -> int:
    previous = newest_recording(settings.dir)  # before this run's own file exists
    path = new_recording_path(settings.dir)
    recorder = Recorder(path)
    counters: dict = {}

    def wire(bus: Bus) -> ServiceStatus:
        gap = recording_gap(previous, time.time()) if previous is not None else None
        if gap is not None:
            # the first record, before anything else is heard: the hole is in the file itself
            recorder.write(bus.keys.recording_gap, RecordingGap.SCHEMA, encode(gap)[0])
            log.warning("%s was cut off: nothing was recorded from %.3f to %.3f (%.2f s)",
                        gap.previous_file, gap.from_s, gap.to_s, gap.to_s - gap.from_s)
        bus.subscribe_raw(EVERYTHING, make_sink(recorder, counters))
        return ServiceStatus(service="recorder", name=settings.name, state="ready", detail=f"recording to {path}")

    try:
        return run_service("recorder", settings, wire)
    finally:
        recorder.close()
        log.info("recorded %d messages to %s (%d dropped)", recorder.count, path, counters.get("dropped", 0))
