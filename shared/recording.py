"""MCAP recordings of bus traffic: JSON messages with their JSON Schema, readable by Foxglove.

The writer keeps chunks small and flushes at least every second, so a killed recorder loses at
most the last second. The reader reads a damaged (truncated) file up to the damage and says
where it stopped.
"""

from __future__ import annotations

import json
import os
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import BinaryIO, Iterator

from mcap.records import Channel, Message as McapMessage, Schema
from mcap.stream_reader import StreamReader
from mcap.writer import CompressionType, Writer

from shared.codec import encoding_of, json_schema, schema_of
from shared.errors import W2WError
from shared.messages import MESSAGE_TYPES

PROFILE = "w2w"
CHUNK_SIZE = 16 * 1024
FLUSH_INTERVAL_S = 0.5


class RecordingError(W2WError):
    """A file that is not an MCAP recording at all."""


class Recorder:
    """Writes messages to one MCAP file; thread-safe; ``close()`` writes the summary."""

    def __init__(self, path: Path | str | BinaryIO, flush_interval_s: float = FLUSH_INTERVAL_S) -> None:
        self.path: Path | None = None
        self._stream: BinaryIO
        if isinstance(path, (str, Path)):
            self.path = Path(path)
            self.path.parent.mkdir(parents=True, exist_ok=True)
            self._stream = open(self.path, "wb")  # held open until close()
            self._owns = True
        else:
            self._stream, self._owns = path, False
        self._writer = Writer(self._stream, chunk_size=CHUNK_SIZE, compression=CompressionType.NONE)
        self._writer.start(profile=PROFILE, library="word2wave")
        self._schemas: dict[str, int] = {}
        self._channels: dict[tuple[str, str], int] = {}
        self._lock = threading.Lock()
        self._dirty = False
        self.count = 0
        self._stop = threading.Event()
        self._flusher = threading.Thread(target=self._flush_loop, args=(flush_interval_s,), daemon=True,
                                         name="mcap-flush")
        self._flusher.start()

    def _schema_id(self, schema_name: str) -> int:
        sid = self._schemas.get(schema_name)
        if sid is None:
            cls = MESSAGE_TYPES[schema_name]
            sid = self._writer.register_schema(name=schema_name, encoding="jsonschema",
                                               data=json.dumps(json_schema(cls)).encode())
            self._schemas[schema_name] = sid
        return sid

    def write(self, topic: str, schema_name: str, data: bytes, log_time_ns: int | None = None,
              publish_time_ns: int | None = None) -> None:
        """Record one message of a known schema (callers decode first: only valid messages land)."""
        now = time.time_ns()
        with self._lock:
            cid = self._channels.get((topic, schema_name))
            if cid is None:
                cid = self._writer.register_channel(topic=topic, message_encoding="json",
                                                    schema_id=self._schema_id(schema_name))
                self._channels[(topic, schema_name)] = cid
            self._writer.add_message(channel_id=cid, log_time=log_time_ns or now,
                                     publish_time=publish_time_ns or log_time_ns or now, data=data,
                                     sequence=self.count)
            self.count += 1
            self._dirty = True

    def flush(self) -> None:
        with self._lock:
            if self._dirty:
                self._writer.flush()  # type: ignore[no-untyped-call]  # mcap's Writer is unannotated
                self._dirty = False

    def _flush_loop(self, interval: float) -> None:
        while not self._stop.wait(interval):
            self.flush()

    def close(self) -> None:
        self._stop.set()
        self._flusher.join(timeout=5)
        with self._lock:
            self._writer.finish()  # type: ignore[no-untyped-call]
            if self._owns:
                self._stream.close()


def new_recording_path(folder: Path | str) -> Path:
    stamp = time.strftime("%Y%m%d-%H%M%S", time.gmtime())
    return Path(folder) / f"w2w-{stamp}-{os.getpid()}.mcap"


@dataclass
class RecordedMessage:
    topic: str
    schema: str
    log_time_ns: int
    publish_time_ns: int
    data: bytes

    @property
    def encoding(self) -> str:
        return encoding_of(MESSAGE_TYPES[self.schema]) if self.schema in MESSAGE_TYPES else f"application/json;{self.schema}"


@dataclass
class ReadResult:
    messages: list[RecordedMessage] = field(default_factory=list)
    complete: bool = False  # the footer was reached
    damage: str | None = None  # where and why reading stopped early
    schemas: dict[str, dict[str, object]] = field(default_factory=dict)


def iter_recording(stream: BinaryIO, result: ReadResult) -> Iterator[RecordedMessage]:
    """Messages in file order; stops quietly at damage, leaving the reason in ``result.damage``."""
    schemas: dict[int, Schema] = {}
    channels: dict[int, Channel] = {}
    reader = StreamReader(stream, skip_magic=False)
    try:
        for record in reader.records:
            if isinstance(record, Schema):
                schemas[record.id] = record
                try:
                    result.schemas[record.name] = json.loads(record.data)
                except (ValueError, UnicodeDecodeError):
                    result.schemas[record.name] = {}
            elif isinstance(record, Channel):
                channels[record.id] = record
            elif isinstance(record, McapMessage):
                ch = channels.get(record.channel_id)
                if ch is None:
                    continue
                sc = schemas.get(ch.schema_id)
                yield RecordedMessage(ch.topic, sc.name if sc else "", record.log_time, record.publish_time,
                                      record.data)
        result.complete = True
    except Exception as exc:  # noqa: BLE001 -- the stream reader raises assorted errors on damage; report, never crash
        pos = stream.tell() if hasattr(stream, "tell") else "?"
        why = type(exc).__name__ + (f": {exc}" if str(exc) else "")
        result.damage = f"the file is damaged or truncated near byte {pos} ({why})"


def read_recording(path: Path | str) -> ReadResult:
    result = ReadResult()
    with open(path, "rb") as f:
        head = f.read(8)
        if len(head) < 8 or not head.startswith(b"\x89MCAP"):
            raise RecordingError(f"{path} is not an MCAP file (bad magic)")
        f.seek(0)
        result.messages = list(iter_recording(f, result))
    return result


def summarise(path: Path | str) -> str:
    r = read_recording(path)
    lines = [f"file: {path}", f"messages: {len(r.messages)}"]
    if r.messages:
        t0, t1 = r.messages[0].log_time_ns, r.messages[-1].log_time_ns
        lines.append(f"from {time.strftime('%Y-%m-%d %H:%M:%S', time.gmtime(t0 / 1e9))} UTC, "
                     f"duration {(t1 - t0) / 1e9:.3f} s")
    topics: dict[tuple[str, str], int] = {}
    for m in r.messages:
        topics[(m.topic, m.schema)] = topics.get((m.topic, m.schema), 0) + 1
    for (topic, schema), n in sorted(topics.items()):
        lines.append(f"  {n:>6}  {topic}  [{schema}]")
    if r.complete:
        lines.append("complete: yes (footer reached)")
    else:
        lines.append(f"complete: no: {r.damage or 'the file ends without a footer'}; read up to there")
    return "\n".join(lines)


__all__ = ["Recorder", "ReadResult", "RecordedMessage", "RecordingError", "iter_recording", "new_recording_path",
           "read_recording", "schema_of", "summarise"]
