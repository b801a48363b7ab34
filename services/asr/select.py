"""Which engine runs, from the settings: the one place that knows how each is built."""

from __future__ import annotations

from pathlib import Path

from .engines import Engine, EngineError, PocketSphinxEngine, VoskEngine
from .models import vosk_model_state, whisper_model_state
from .vocabulary import LM_FILE, mission_words, whisper_prompt
from .whisper import WhisperConfig, WhisperEngine

ENGINES = ("auto", "vosk", "whisper", "pocketsphinx")


def choose_engine(kind: str, vosk_model: Path | None, whisper_model: Path | None) -> str:
    """``auto``: Vosk when a model is configured, else Whisper when faster-whisper and a model are
    installed (or W2W_WHISPER_MODEL names one), else PocketSphinx (its wheel carries a model)."""
    if kind not in ENGINES:
        raise EngineError(f"no engine {kind!r}: choose one of {', '.join(ENGINES)}")
    if kind != "auto":
        return kind
    if vosk_model is not None:
        return "vosk"
    if whisper_model_state(whisper_model)[0].ready:
        return "whisper"
    return "pocketsphinx"


def open_engine(kind: str, vosk_model: Path | None, vocabulary: bool = True, whisper_model: Path | None = None,
                whisper: WhisperConfig | None = None) -> Engine:
    """The engine ``choose_engine`` names, built. Raises EngineError saying why it could not start
    (and how to get the model it lacks)."""
    name = choose_engine(kind, vosk_model, whisper_model)
    if name == "vosk":
        return VoskEngine(vosk_model, mission_words() if vocabulary else None)  # it says what is missing
    if name == "whisper":
        state, source = whisper_model_state(whisper_model)
        if source is None:
            raise EngineError(state.detail)
        return WhisperEngine(source, whisper or WhisperConfig(), whisper_prompt() if vocabulary else "")
    return PocketSphinxEngine(LM_FILE if vocabulary else None)


def vosk_hint(vosk_model: Path | None) -> str | None:
    """What to tell the operator about Vosk when another engine runs instead."""
    state = vosk_model_state(vosk_model)
    return None if state.ready else state.detail
