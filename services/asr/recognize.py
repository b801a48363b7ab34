"""One audio stream to transcripts: resampling, end-of-utterance detection and an engine.

Plain functions and classes, no bus: the service feeds `AudioChunk`s in and publishes what
comes out; `w2w transcribe` feeds a file.
"""

from __future__ import annotations

import base64
import binascii
import time
from dataclasses import dataclass, field

import numpy as np

from shared.messages import AudioChunk, Transcript

from .audio import RATE_HZ, AudioError, Resampler, to_pcm16
from .endpoint import EndpointConfig, Endpointer
from .engines import Engine


@dataclass
class Timing:
    audio_s: float = 0.0
    compute_s: float = 0.0

    @property
    def rtf(self) -> float | None:
        return self.compute_s / self.audio_s if self.audio_s else None


@dataclass
class StreamRecognizer:
    """Partial transcripts while the operator speaks, a final one when they stop (or when a
    chunk says ``final``)."""

    stream_id: str
    engine: Engine
    endpoint: EndpointConfig = field(default_factory=EndpointConfig)
    timing: Timing = field(default_factory=Timing)

    def __post_init__(self) -> None:
        self._stream = self.engine.open_stream()
        self._endpointer = Endpointer(self.endpoint)
        self._resampler: Resampler | None = None
        self._format: tuple[int, int] | None = None
        self._samples = 0  # 16 kHz samples of this stream so far
        self._utt_start = 0
        self._partial = ""
        self._next_seq = 0

    def push_chunk(self, chunk: AudioChunk) -> list[Transcript]:
        try:
            data = base64.b64decode(chunk.pcm_b64, validate=True)
        except (binascii.Error, ValueError):
            raise AudioError(f"chunk {chunk.seq} of stream {chunk.stream_id}: pcm_b64 is not base64") from None
        fmt = (chunk.sample_rate_hz, chunk.channels)
        if self._format is not None and fmt != self._format:
            raise AudioError(f"stream {chunk.stream_id} changed format mid-stream ({self._format} to {fmt}): "
                             "start a new stream_id")
        if self._format is None:
            self._format = fmt
            self._resampler = Resampler(*fmt)
        if chunk.seq < self._next_seq:
            raise AudioError(f"chunk {chunk.seq} of stream {chunk.stream_id} arrived after {self._next_seq - 1}: dropped")
        self._next_seq = chunk.seq + 1
        x = self._resampler.push(data, flush=chunk.final)
        return self.push(x, final=chunk.final)

    def push(self, x: np.ndarray, final: bool = False) -> list[Transcript]:
        """16 kHz samples in; transcripts out (a partial when the text changed, a final at the end)."""
        out: list[Transcript] = []
        t0 = time.perf_counter()
        step = RATE_HZ // 10  # the endpointer decides every 100 ms, so the final comes promptly
        for i in range(0, len(x), step):
            piece = x[i:i + step]
            text = self._stream.accept(to_pcm16(piece))
            self._samples += len(piece)
            ended = self._endpointer.push(piece)
            if ended:
                out.append(self._final())
            elif text and text != self._partial:
                self._partial = text
                out.append(self._transcript(text, final=False))
        if final:
            out.append(self._final())
        self.timing.audio_s += len(x) / RATE_HZ
        self.timing.compute_s += time.perf_counter() - t0
        return [t for t in out if t.text]  # an empty final would blank the operator's text box

    def close(self) -> None:
        """The stream is over (or evicted): the engine gets its decoder back."""
        self._stream.close()

    def _final(self) -> Transcript:
        t = self._transcript(self._stream.finish(), final=True)
        self._utt_start = self._samples
        self._partial = ""
        self._endpointer.reset()
        return t

    def _transcript(self, text: str, final: bool) -> Transcript:
        return Transcript(stream_id=self.stream_id, text=text, final=final, start_s=self._utt_start / RATE_HZ,
                          end_s=self._samples / RATE_HZ, engine=self.engine.info.name)


def transcribe(engine: Engine, samples: np.ndarray, rate_hz: int, endpoint: EndpointConfig | None = None) -> list[Transcript]:
    """A whole recording: its final transcripts, one per utterance."""
    from .audio import resample

    rec = StreamRecognizer("file", engine, endpoint or EndpointConfig())
    try:
        return [t for t in rec.push(resample(samples, rate_hz), final=True) if t.final]
    finally:
        rec.close()
