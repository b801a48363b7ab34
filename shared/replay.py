"""Republish a recording onto the bus with its original timing (or faster)."""

from __future__ import annotations

import threading
import time
from pathlib import Path

from shared.bus import Bus
from shared.recording import ReadResult, iter_recording


def replay(bus: Bus, path: Path | str, speed: float = 1.0, stop: threading.Event | None = None,
           topic_prefix: str | None = None) -> ReadResult:
    """Publish every message in file order. ``speed`` 2 plays twice as fast; 0 or less sends
    as fast as possible. Returns what was read (with any damage noted)."""
    stop = stop or threading.Event()
    result = ReadResult()
    start_wall = time.monotonic()
    first_ns: int | None = None
    with open(path, "rb") as f:
        for msg in iter_recording(f, result):
            if topic_prefix and not msg.topic.startswith(topic_prefix):
                continue
            if first_ns is None:
                first_ns = msg.log_time_ns
            if speed > 0:
                due = start_wall + (msg.log_time_ns - first_ns) / 1e9 / speed
                if stop.wait(max(0.0, due - time.monotonic())):
                    break
            elif stop.is_set():
                break
            bus.publish_raw(msg.topic, msg.data, msg.encoding)
            result.messages.append(msg)
    return result
