"""Whisper (faster-whisper's model on CTranslate2) behind the engines' stream interface.

Whisper reads windows of audio, not frames, so a stream keeps the utterance's audio and
re-decodes it as it grows (a rolling window): a partial transcript at most every
``partial_interval_s`` of new audio, less often when decoding is slow (never more than half the
stream's time is spent decoding). Words that two decodes in a row agree on are committed: a
partial never takes them back, and later decodes are forced to start with them (the decoder
reads a forced prefix in one pass, so a long window costs little more than its new words). At the end of the utterance the final text is a decode of the
whole window; when the last decode already reached past the end of speech (it ran while the
silence that ends the utterance was being counted) it is reused, so the final costs nothing.

The encoder is given as many frames as the window holds plus ``pad_s``, not Whisper's fixed
30 s: measured here on 16 s of espeak speech, 0.42 s to encode against 1.68 s, the same text.
A window longer than ``max_window_s`` is cut after its committed words (word timestamps), whose
text is kept and given to the next decodes as context.
"""

from __future__ import annotations

import math
import re
import time
from typing import Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from .audio import RATE_HZ
from .endpoint import EndpointConfig, Endpointer
from .engines import EngineError, EngineInfo
from .models import WhisperSource

FRAMES_PER_S = 100  # Whisper's mel frames: a 10 ms hop
MAX_FRAMES = 3000  # Whisper's 30 s
MAX_PROMPT_TOKENS = 223  # Whisper's limit for the previous-text prompt
MAX_DECODER_TOKENS = 448
LEAD_S = 0.3  # audio kept before the first speech (a word's onset may be quieter than the detector's threshold)
TAIL_S = 0.3  # audio kept after the last speech frame (the word's decay)
MIN_UNHEARD_S = 0.1  # less new audio than this at the end does not warrant another decode


class WhisperConfig(BaseModel):
    """How the Whisper engine decodes (the service's W2W_WHISPER_* settings)."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    device: Literal["auto", "cpu", "cuda"] = "auto"
    compute_type: Literal["int8", "int8_float32", "float32", "float16", "int8_float16"] = "int8"
    cpu_threads: int = Field(default=2, ge=1, le=64)
    beam_size: int = Field(default=1, ge=1, le=10, description="for the partials while the operator speaks")
    # the decode that gives the final (at a pause, or at the end). Measured on 40 espeak missions
    # (2 cores): beam 5 gave 23 exact against greedy's 21, but the final came 2.15 s after speech
    # (p50) against 1.30 s — past the 1.5 s the operator waits at most — so greedy is the default
    final_beam_size: int = Field(default=1, ge=1, le=10)
    partial_interval_s: float = Field(default=1.0, ge=0.2, le=10.0)
    max_window_s: float = Field(default=25.0, ge=5.0, le=28.0)
    pad_s: float = Field(default=1.0, ge=0.0, le=5.0)
    no_speech_max: float = Field(default=0.6, gt=0.0, le=1.0, description="above this no-speech probability a decode is empty")


def encoder_frames(n_samples: int, pad_s: float) -> int:
    """Mel frames to encode for ``n_samples`` of audio: the audio plus a pad, in whole seconds
    (fewer distinct shapes for the encoder), at most Whisper's 30 s."""
    need = n_samples / RATE_HZ * FRAMES_PER_S + pad_s * FRAMES_PER_S
    return int(min(MAX_FRAMES, math.ceil(need / FRAMES_PER_S) * FRAMES_PER_S))


def _plain(word: str) -> str:
    return re.sub(r"[^\w.']", "", word.lower()).rstrip(".")


def agreed_prefix(a: list[str], b: list[str]) -> int:
    """How many leading words two hypotheses share, ignoring case and punctuation."""
    n = 0
    for x, y in zip(a, b):
        if _plain(x) != _plain(y):
            break
        n += 1
    return n


def cut_loop(words: list[str], min_block: int = 3) -> list[str]:
    """The words before Whisper starts repeating itself: a block of ``min_block`` or more words
    said twice in a row. It does so on a window cut mid-word ("nine to five nine to five"); a
    mission never says three words twice in a row (a coordinate repeated is never adjacent)."""
    plain = [_plain(w) for w in words]
    for i in range(min_block, len(plain)):
        for p in range(min_block, i + 1):
            if plain[i:i + p] == plain[i - p:i]:
                return words[:i]
    return words


def token_budget(n_samples: int) -> int:
    """Most tokens a window may decode to: generous for speech (about 3 words a second), short
    enough that a model that loops on a phrase (tiny.en does) stops soon."""
    return int(min(MAX_DECODER_TOKENS - MAX_PROMPT_TOKENS - 4, 16 + 8 * n_samples / RATE_HZ))


class _Decoder:
    """One loaded model: audio and context text in, text out."""

    def __init__(self, source: WhisperSource, cfg: WhisperConfig, prompt: str) -> None:
        try:
            from faster_whisper import WhisperModel
            from faster_whisper.tokenizer import Tokenizer
        except ImportError:
            raise EngineError("the faster-whisper package is not installed: pip install faster-whisper==1.2.1") from None
        files = source.files()
        try:
            self.model = WhisperModel(source.name if files else str(source.folder), device=cfg.device,
                                      compute_type=cfg.compute_type, cpu_threads=cfg.cpu_threads, files=files)
        except (RuntimeError, ValueError, OSError) as exc:  # CTranslate2 says what is wrong with the files
            raise EngineError(f"Whisper could not load {source.name}: {exc}") from None
        self.tok = Tokenizer(self.model.hf_tokenizer, self.model.model.is_multilingual, task="transcribe",
                             language="en")
        self.cfg = cfg
        self.prompt = prompt

    def _prompt_tokens(self, context: str, prefix: list[str]) -> tuple[list[int], int]:
        """The decoder's prompt and how many of its tokens are the forced prefix."""
        text = " " + " ".join(p for p in (self.prompt, context) if p).strip()
        previous = self.tok.encode(text)[-(MAX_PROMPT_TOKENS - 1):]
        forced = self.tok.encode(" " + " ".join(prefix)) if prefix else []
        return [self.tok.sot_prev, *previous, *self.tok.sot_sequence, self.tok.no_timestamps, *forced], len(forced)

    def decode(self, x: np.ndarray, context: str = "", prefix: list[str] | None = None, beam_size: int = 1) -> str:
        """``x``: 16 kHz float samples in [-1, 1]; ``prefix``: words the text must start with
        (the committed ones): the decoder reads them in one pass instead of writing them token
        by token, which is most of a long window's decoding time (0.84 s of 1.54 s for 21 s)."""
        import ctranslate2

        feats = self.model.feature_extractor(x)
        frames = encoder_frames(len(x), self.cfg.pad_s)
        f = np.zeros((1, feats.shape[0], frames), dtype=np.float32)
        k = min(frames, feats.shape[1])
        f[0, :, :k] = feats[:, :k]
        enc = self.model.model.encode(ctranslate2.StorageView.from_array(f), to_cpu=False)
        prompt, n_forced = self._prompt_tokens(context, prefix or [])
        # CTranslate2 counts the prompt in the decoding length, and gives back the forced prefix
        res = self.model.model.generate(enc, [prompt], beam_size=beam_size,
                                        max_length=min(MAX_DECODER_TOKENS, len(prompt) + token_budget(len(x))),
                                        suppress_blank=True, suppress_tokens=[-1], return_no_speech_prob=True)[0]
        if res.no_speech_prob > self.cfg.no_speech_max and not prefix:
            return ""
        return self.tok.decode([t for t in res.sequences_ids[0] if t < self.tok.eot]).strip()

    def timed_words(self, x: np.ndarray, context: str = "") -> list[tuple[str, float]]:
        """(word, end time in s) for a window being cut: rare, so faster-whisper's own path."""
        segments, _ = self.model.transcribe(x, language="en", beam_size=self.cfg.beam_size, initial_prompt=
                                            " ".join(p for p in (self.prompt, context) if p), word_timestamps=True,
                                            condition_on_previous_text=False, vad_filter=False)
        return [(w.word.strip(), float(w.end)) for s in segments for w in (s.words or [])]


class _WhisperStream:
    def __init__(self, decoder: _Decoder, clock=time.perf_counter) -> None:
        self._dec = decoder
        self._clock = clock  # a test's stand-in clock makes decoding "slow"
        self._cfg = decoder.cfg
        self._speech = Endpointer(EndpointConfig())  # only for where speech is, not where it ends
        self._reset()

    def _reset(self) -> None:
        self._buf = np.zeros(0, dtype=np.float32)
        self._t0 = self._speech.samples_in  # the stream clock at the window's first sample
        self._heard = False  # speech in this utterance yet
        self._prefix: list[str] = []  # words of audio already cut from the window
        self._hyp: list[str] = []  # the last decode of the window
        self._stable: list[str] = []  # the window's committed words
        self._shown: list[str] = []  # the partial: the last decode that kept the committed words
        self._decoded_to = 0  # window samples the last decode covered
        self._due = int(self._cfg.partial_interval_s * RATE_HZ)

    def _speech_end(self) -> int | None:
        end = self._speech.speech_end
        return None if end is None or end <= self._t0 else end - self._t0

    def _window_end(self) -> int:
        """Where the window's useful audio ends: a little after the last speech."""
        end = self._speech_end()
        return len(self._buf) if end is None else min(len(self._buf), end + int(TAIL_S * RATE_HZ))

    def _decode(self, final: bool = False) -> None:
        """``final``: this decode may be the utterance's final text (at a pause or at the end)."""
        upto = self._window_end()
        t = self._clock()
        beam = self._cfg.final_beam_size if final else self._cfg.beam_size
        words = cut_loop(self._dec.decode(self._buf[:upto], " ".join(self._prefix[-40:]), self._stable, beam).split())
        spent_s = self._clock() - t
        # LocalAgreement: what this decode and the last both say is committed; a decode that
        # contradicts a committed word is not shown (the final, a decode of it all, may differ)
        n = agreed_prefix(self._hyp, words)
        if n > len(self._stable):
            self._stable = words[:n]
        if agreed_prefix(self._stable, words) == len(self._stable):
            self._shown = words
        self._hyp = words
        self._decoded_to = upto
        self._due = int(max(self._cfg.partial_interval_s, 2 * spent_s) * RATE_HZ)

    def _cut(self) -> None:
        """The window is too long for Whisper: keep the committed words' text and drop their audio."""
        words = self._dec.timed_words(self._buf, " ".join(self._prefix[-40:]))
        keep = max(0, min(len(self._stable), len(words) - 3))  # the last words may be cut mid-word
        if keep == 0:  # nothing committed: cut half the window, keeping its words as heard
            keep = max(1, len(words) // 2)
        cut = min(len(self._buf), int(words[keep - 1][1] * RATE_HZ)) if words else len(self._buf) // 2
        self._prefix += [w for w, _ in words[:keep]]
        self._buf = self._buf[cut:]
        self._t0 += cut
        self._hyp, self._stable, self._shown, self._decoded_to = [], [], [], 0

    def _text(self) -> str:
        return " ".join([*self._prefix, *self._shown])

    def accept(self, pcm16: bytes) -> str:
        x = np.frombuffer(pcm16, dtype="<i2").astype(np.float32)
        self._speech.push(x)
        self._buf = np.concatenate([self._buf, x / 32768.0])
        if not self._heard:
            if self._speech_end() is None:  # silence before speech: keep only its last LEAD_S
                lead = int(LEAD_S * RATE_HZ)
                if len(self._buf) > lead:
                    self._t0 += len(self._buf) - lead
                    self._buf = self._buf[-lead:]
                return ""
            self._heard = True
        if len(self._buf) > self._cfg.max_window_s * RATE_HZ:
            self._cut()
        end = self._speech_end()
        silent_since = len(self._buf) - end if end is not None else 0
        # decode when enough new audio came, or once at the start of a pause (it may be the end:
        # then it is the final, decoded as the final is)
        pause = silent_since >= TAIL_S * RATE_HZ and self._decoded_to < self._window_end()
        if pause or self._window_end() - self._decoded_to >= self._due:
            self._decode(final=pause)
        return self._text()

    def finish(self) -> str:
        # a decode that stopped short of the window's end by less than a syllable is the final
        # (the detector may find one more quiet frame of a word's decay after it)
        if self._heard and self._window_end() - self._decoded_to > MIN_UNHEARD_S * RATE_HZ:
            self._decode(final=True)
        words = [*self._prefix, *self._hyp] if self._heard else []
        self._reset()
        return " ".join(words)

    def close(self) -> None:
        self._buf = np.zeros(0, dtype=np.float32)


class WhisperEngine:
    def __init__(self, source: WhisperSource, cfg: WhisperConfig | None = None, prompt: str = "") -> None:
        """``prompt``: text in the operator's register that Whisper continues from (the mission
        vocabulary); empty for none."""
        self._decoder = _Decoder(source, cfg or WhisperConfig(), prompt)
        self.info = EngineInfo("whisper", source.name, vocabulary=bool(prompt))

    def open_stream(self) -> _WhisperStream:
        return _WhisperStream(self._decoder)
