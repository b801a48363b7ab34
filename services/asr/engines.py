"""Recognition engines behind one interface: a stream takes 16 kHz mono PCM and gives partial
text as it goes and the final text when the utterance ends.

- Vosk: a Kaldi model from a folder (W2W_VOSK_MODEL); with the vocabulary on, its phrase-list
  grammar holds the mission words (small models only: big ones have a static graph).
- PocketSphinx: its wheel carries an English acoustic model, so speech works on a fresh
  machine; with the vocabulary on it decodes with a trigram model of mission phrasing
  (`vocabulary.py`) instead of its general English one.
"""

from __future__ import annotations

import json
import threading
from dataclasses import dataclass
from pathlib import Path
from typing import Protocol

from shared.errors import W2WError

from .audio import RATE_HZ
from .models import vosk_model_state

POOL_SIZE = 4  # idle PocketSphinx decoders kept warm


class EngineError(W2WError):
    """An engine that cannot start with what it was given."""


class Stream(Protocol):
    def accept(self, pcm16: bytes) -> str: ...  # the text so far (partial)

    def finish(self) -> str: ...  # the utterance's final text; the stream is ready for the next

    def close(self) -> None: ...  # the stream is done: the engine may hand its resources to the next


@dataclass(frozen=True)
class EngineInfo:
    name: str
    model: str
    vocabulary: bool
    sample_rate_hz: int = RATE_HZ


class Engine(Protocol):
    info: EngineInfo

    def open_stream(self) -> Stream: ...


class _VoskStream:
    def __init__(self, rec) -> None:
        self._rec = rec
        self._done: list[str] = []  # Vosk ends segments on its own pauses; the utterance is ours

    def accept(self, pcm16: bytes) -> str:
        if self._rec.AcceptWaveform(pcm16):
            seg = json.loads(self._rec.Result()).get("text", "")
            if seg:
                self._done.append(seg)
            return " ".join(self._done)
        partial = json.loads(self._rec.PartialResult()).get("partial", "")
        return " ".join([*self._done, partial] if partial else self._done)

    def finish(self) -> str:
        last = json.loads(self._rec.FinalResult()).get("text", "")
        text = " ".join([*self._done, last] if last else self._done)
        self._done = []
        return text

    def close(self) -> None:
        self._rec = None  # a Kaldi recogniser is cheap to make: nothing to hand back


class VoskEngine:
    def __init__(self, model_path: Path, words: list[str] | None = None) -> None:
        state = vosk_model_state(model_path)
        if not state.ready:
            raise EngineError(state.detail)
        import vosk

        vosk.SetLogLevel(-1)
        try:
            self._model = vosk.Model(str(model_path))
        except Exception as exc:  # noqa: BLE001 -- vosk raises a bare Exception when Kaldi cannot load the files
            raise EngineError(f"Vosk could not load the model at {model_path}: {exc}") from None
        self._grammar = json.dumps([*words, "[unk]"]) if words else None
        self.info = EngineInfo("vosk", str(model_path), vocabulary=bool(words))

    def open_stream(self) -> _VoskStream:
        import vosk

        rec = (vosk.KaldiRecognizer(self._model, RATE_HZ, self._grammar) if self._grammar
               else vosk.KaldiRecognizer(self._model, RATE_HZ))
        return _VoskStream(rec)


class _SphinxStream:
    def __init__(self, decoder, give_back) -> None:
        self._d = decoder
        self._give_back = give_back
        self._in_utt = False

    def accept(self, pcm16: bytes) -> str:
        if not self._in_utt:
            self._d.start_utt()
            self._in_utt = True
        self._d.process_raw(pcm16, False, False)
        hyp = self._d.hyp()
        return hyp.hypstr if hyp else ""

    def finish(self) -> str:
        if not self._in_utt:
            return ""
        self._d.end_utt()
        self._in_utt = False
        hyp = self._d.hyp()
        return hyp.hypstr if hyp else ""

    def close(self) -> None:
        if self._d is None:
            return
        if self._in_utt:
            self._d.end_utt()  # an abandoned utterance must not leak into the next stream's
            self._in_utt = False
        decoder, self._d = self._d, None
        self._give_back(decoder)


class PocketSphinxEngine:
    def __init__(self, lm: Path | None = None) -> None:
        """``lm``: an ARPA model to decode with; None: the wheel's general English model."""
        try:
            from pocketsphinx import Config, get_model_path
        except ImportError:
            raise EngineError("the pocketsphinx package is not installed: pip install 'word2wave[speech]'") from None
        if lm is not None and not Path(lm).is_file():
            raise EngineError(f"no language model at {lm}: build it with `w2w asr-lm`")
        self._config = Config(loglevel="FATAL", **({"lm": str(lm)} if lm else {}))
        self.info = EngineInfo("pocketsphinx", f"{get_model_path()}/en-us" + (f" + {Path(lm).name}" if lm else ""),
                               vocabulary=lm is not None)
        # Making a decoder loads the acoustic and language models (~1.8 s here): a fresh mic
        # session takes a warm one from the pool instead of waiting, and one is made up front.
        self._idle: list = []
        self._lock = threading.Lock()
        self._give_back(self._new_decoder())

    def _new_decoder(self):
        from pocketsphinx import Decoder

        return Decoder(self._config)

    def _give_back(self, decoder) -> None:
        with self._lock:
            if len(self._idle) < POOL_SIZE:
                self._idle.append(decoder)

    def open_stream(self) -> _SphinxStream:
        with self._lock:
            decoder = self._idle.pop() if self._idle else None
        return _SphinxStream(decoder or self._new_decoder(), self._give_back)


def pocketsphinx_words() -> set[str]:
    """Words the bundled English model can pronounce."""
    from pocketsphinx import get_model_path

    with open(Path(get_model_path()) / "en-us" / "cmudict-en-us.dict", encoding="utf-8") as f:
        return {line.split(" ", 1)[0] for line in f if line.strip()}
