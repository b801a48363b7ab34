"""Where a recognition model is expected and what to tell the operator when it is not there."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

VOSK_MODEL_NAME = "vosk-model-small-en-us-0.15"


@dataclass(frozen=True)
class ModelState:
    ready: bool
    detail: str


def how_to_get_vosk(path: Path | None) -> str:
    where = f"the folder {path}" if path else "a folder of your choice"
    return (f"no Vosk model loaded. To get one: download {VOSK_MODEL_NAME}.zip from the Vosk models page "
            f"(alphacephei.com/vosk/models), unzip it into {where}, then start the ASR service with "
            f"W2W_VOSK_MODEL=<that folder> (or --vosk-model <that folder>). Nothing is downloaded automatically.")


def vosk_model_state(path: Path | None) -> ModelState:
    if path is None:
        return ModelState(False, how_to_get_vosk(None))
    if not path.is_dir():
        return ModelState(False, f"{path} does not exist. " + how_to_get_vosk(path))
    if not (path / "am").is_dir() and not (path / "conf").is_dir():
        return ModelState(False, f"{path} is not a Vosk model folder (no am/ or conf/ inside). " + how_to_get_vosk(path))
    try:
        import vosk  # noqa: F401
    except ImportError:
        return ModelState(False, "the vosk package is not installed: pip install 'word2wave[speech]'")
    return ModelState(True, f"Vosk model at {path}")
