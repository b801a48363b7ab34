"""Which engine runs, from the settings: the one place that knows how each is built."""

from __future__ import annotations

from pathlib import Path

from .engines import Engine, EngineError, PocketSphinxEngine, VoskEngine
from .models import vosk_model_state
from .vocabulary import LM_FILE, mission_words


def open_engine(kind: str, vosk_model: Path | None, vocabulary: bool = True) -> Engine:
    """``auto``: Vosk when its model is there, else PocketSphinx. Raises EngineError saying why
    none could start (and, for Vosk, how to get a model)."""
    if kind == "vosk" or (kind == "auto" and vosk_model is not None):
        return VoskEngine(vosk_model, mission_words() if vocabulary else None)  # it says what is missing
    if kind not in ("auto", "pocketsphinx"):
        raise EngineError(f"no engine {kind!r}: choose auto, vosk or pocketsphinx")
    return PocketSphinxEngine(LM_FILE if vocabulary else None)


def vosk_hint(vosk_model: Path | None) -> str | None:
    """What to tell the operator about Vosk when another engine runs instead."""
    state = vosk_model_state(vosk_model)
    return None if state.ready else state.detail

