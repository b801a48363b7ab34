"""Audio in the recognisers' form: 16 kHz mono signed 16-bit, from whatever came in.

Stereo is mixed down; other rates are resampled with a windowed-sinc low-pass (so 48 kHz
speech does not fold its upper band into the recogniser's range) and interpolation. WAV files
are read with the standard library: 8, 16, 24 or 32-bit integer PCM.
"""

from __future__ import annotations

import wave
from pathlib import Path

import numpy as np

from shared.language import W2WError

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


def _lowpass(x: np.ndarray, cutoff: float, taps: int = 63) -> np.ndarray:
    """``cutoff`` as a fraction of the sample rate (0 < cutoff < 0.5)."""
    n = np.arange(taps) - (taps - 1) / 2
    h = 2 * cutoff * np.sinc(2 * cutoff * n) * np.hamming(taps)
    return np.convolve(x, h / h.sum(), mode="same")


def resample(x: np.ndarray, from_hz: int, to_hz: int = RATE_HZ) -> np.ndarray:
    if from_hz == to_hz or not len(x):
        return x
    if to_hz < from_hz:
        x = _lowpass(x, 0.45 * to_hz / from_hz)
    n_out = int(round(len(x) * to_hz / from_hz))
    t = np.arange(n_out) * (from_hz / to_hz)
    return np.interp(t, np.arange(len(x)), x).astype(np.float32)


def to_pcm16(x: np.ndarray) -> bytes:
    return np.clip(np.round(x), -32768, 32767).astype("<i2").tobytes()


class Resampler:
    """Chunk by chunk, for a stream: each output sample is made once, when the input around it
    (half the filter on either side) has arrived, so chunk edges leave no seam."""

    HALF = 32  # half the low-pass filter's length, in input samples

    def __init__(self, from_hz: int, channels: int, to_hz: int = RATE_HZ) -> None:
        self.from_hz, self.channels, self.to_hz = from_hz, channels, to_hz
        self._ratio = from_hz / to_hz
        self._buf = np.zeros(0, dtype=np.float32)
        self._buf_start = 0  # input index of _buf[0]
        self._next = 0  # the next output sample's index

    def push(self, data: bytes, flush: bool = False) -> np.ndarray:
        x = pcm16_to_mono(data, self.channels)
        if self.from_hz == self.to_hz:
            return x
        self._buf = np.concatenate([self._buf, x])
        filtered = _lowpass(self._buf, 0.45 / self._ratio) if self._ratio > 1 else self._buf
        limit = self._buf_start + len(self._buf) - (0 if flush else self.HALF)
        last = int(np.floor((limit - 1) / self._ratio)) if limit > 0 else -1
        ks = np.arange(self._next, last + 1)
        out = np.interp(ks * self._ratio - self._buf_start, np.arange(len(self._buf)), filtered).astype(np.float32)
        self._next += len(ks)
        drop = max(0, int(self._next * self._ratio) - self._buf_start - 2 * self.HALF)
        self._buf, self._buf_start = self._buf[drop:], self._buf_start + drop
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
