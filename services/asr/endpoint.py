"""Where speech stops: an energy detector with a noise floor that follows the room.

Frames of 30 ms are speech when their level stands well above the floor (the quietest recent
frames). An utterance ends after ``silence_s`` without speech, once at least ``min_speech_s``
of speech was heard — so a breath between "thirty eight point" and "seven nine" does not cut
the mission in two, and a door slam alone does not make a transcript.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .audio import RATE_HZ

FRAME = int(0.03 * RATE_HZ)


@dataclass
class EndpointConfig:
    silence_s: float = 0.8
    min_speech_s: float = 0.25
    ratio_db: float = 12.0  # speech: this far above the noise floor
    min_level_db: float = 30.0  # and above this absolute level (dB re 1 LSB), for digital silence


class Endpointer:
    def __init__(self, cfg: EndpointConfig | None = None) -> None:
        self.cfg = cfg or EndpointConfig()
        self._pending = np.zeros(0, dtype=np.float32)
        self._floor_db = None
        self.speech_frames = 0
        self.silent_frames = 0
        self.samples_in = 0  # 16 kHz samples framed so far (the stream's clock)
        self.speech_end = None  # sample index just after the last speech frame, None before any

    def reset(self) -> None:
        self.speech_frames = self.silent_frames = 0

    def push(self, x: np.ndarray) -> bool:
        """Feed 16 kHz samples; True when the utterance has just ended."""
        buf = np.concatenate([self._pending, x])
        n = len(buf) // FRAME
        self._pending = buf[n * FRAME:]
        ended = False
        for frame in buf[: n * FRAME].reshape(n, FRAME) if n else ():
            level = 10 * np.log10(float(np.mean(frame.astype(np.float64) ** 2)) + 1.0)
            # the floor falls at once to a quieter frame and rises slowly (3 dB a second)
            self._floor_db = level if self._floor_db is None else min(level, self._floor_db + 0.1)
            speech = level > max(self._floor_db + self.cfg.ratio_db, self.cfg.min_level_db)
            self.samples_in += FRAME
            if speech:
                self.speech_end = self.samples_in
                self.speech_frames += 1
                self.silent_frames = 0
            else:
                self.silent_frames += 1
            if (self.speech_frames * FRAME >= self.cfg.min_speech_s * RATE_HZ
                    and self.silent_frames * FRAME >= self.cfg.silence_s * RATE_HZ):
                ended = True
                self.reset()
        return ended
