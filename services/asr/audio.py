"""Audio in the recognisers' form: 16 kHz mono signed 16-bit, from whatever came in.

Stereo is mixed down; other rates are resampled by libsoxr (python-soxr), whose filters keep
what 16 kHz can hold, reject what it cannot (48 kHz speech does not fold its upper band into
the recogniser's range, 8 kHz speech gains no mirror image above 4 kHz) and keep their state
from chunk to chunk when streaming. WAV files are read with the standard library: 8, 16, 24
or 32-bit integer PCM.
"""

from __future__ import annotations

import wave
from pathlib import Path

import numpy as np
import soxr

from shared.errors import W2WError

RATE_HZ = 16_000


class AudioError(W2WError):
    """Audio that cannot be read or used (not PCM, empty, odd byte count)."""


def pcm16_to_mono(data: bytes, channels: int) -> np.ndarray:
    if len(data) % (2 * channels):
        raise AudioError(f"{len(data)} bytes is not a whole number of {channels}-channel 16-bit frames")
    x = np.frombuffer(data, dtype="<i2")
    if channels > 1:
        x = x.reshape(-1, channels).mean(axis=1)
    return x.astype(np.float32)


# libsoxr's "high quality" recipe. Measured to 16 kHz (tests/test_asr_audio.py): flat within
# 0.02 dB up to 7.4 kHz (-3 dB at 7.6 kHz), more than the recognisers use; what 16 kHz cannot
# hold, and the mirror image upsampling makes, below -140 dB.
QUALITY = "HQ"


def resample(x: np.ndarray, from_hz: int, to_hz: int = RATE_HZ) -> np.ndarray:
    """A whole signal at another rate (mono float samples)."""
    if from_hz == to_hz or not len(x):
        return x
    return soxr.resample(np.asarray(x, dtype=np.float32), from_hz, to_hz, quality=QUALITY)


def to_pcm16(x: np.ndarray) -> bytes:
    return np.clip(np.round(x), -32768, 32767).astype("<i2").tobytes()


class Resampler:
    """Chunk by chunk, for a stream: libsoxr's streaming resampler keeps its filter's state
    between chunks, so chunk edges leave no seam and the stream comes out as the whole would.
    ``flush`` (the chunk that ends an utterance) drains what the filter still holds and starts
    afresh, so the same stream can go on with another utterance."""

    def __init__(self, from_hz: int, channels: int, to_hz: int = RATE_HZ) -> None:
        self.from_hz, self.channels, self.to_hz = from_hz, channels, to_hz
        self._stream = (None if from_hz == to_hz else
                        soxr.ResampleStream(from_hz, to_hz, 1, dtype="float32", quality=QUALITY))

    def push(self, data: bytes, flush: bool = False) -> np.ndarray:
        x = pcm16_to_mono(data, self.channels)
        if self._stream is None:
            return x
        out = self._stream.resample_chunk(x, last=flush)
        if flush:
            self._stream.clear()
        return out


def read_wav(path: Path | str) -> tuple[np.ndarray, int]:
    """(mono float samples at the file's rate, that rate). Raises AudioError naming the problem."""
    try:
        with wave.open(str(path), "rb") as w:
            channels, width, rate, n = w.getnchannels(), w.getsampwidth(), w.getframerate(), w.getnframes()
            data = w.readframes(n)
    except FileNotFoundError:
        raise AudioError(f"{path}: no such file") from None
    except (wave.Error, EOFError) as exc:
        raise AudioError(f"{path} is not a PCM WAV file ({exc})") from None
    if n == 0 or not data:
        raise AudioError(f"{path} holds no audio")
    if width == 1:
        x = (np.frombuffer(data, np.uint8).astype(np.float32) - 128) * 256
    elif width == 2:
        x = np.frombuffer(data, "<i2").astype(np.float32)
    elif width == 3:
        b = np.frombuffer(data, np.uint8).reshape(-1, 3)
        x = ((b[:, 0].astype(np.int32) | (b[:, 1].astype(np.int32) << 8) | (b[:, 2].astype(np.int32) << 16))
             << 8 >> 8).astype(np.float32) / 256
    elif width == 4:
        x = np.frombuffer(data, "<i4").astype(np.float32) / 65536
    else:
        raise AudioError(f"{path}: {8 * width}-bit samples are not supported")
    if channels > 1:
        x = x[: len(x) - len(x) % channels].reshape(-1, channels).mean(axis=1)
    return x, rate
