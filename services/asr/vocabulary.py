"""The mission vocabulary the recognisers are biased to, from the translator's own generator.

The same generator that teaches the translator how operators speak (numbers in words, compass
points, units, command words, fillers) supplies the recogniser's phrase list (Vosk) and its
language model (PocketSphinx), so the two stay in step when a phrasing is added.
"""

from __future__ import annotations

import re
from pathlib import Path

from .lm import arpa

LM_FILE = Path(__file__).with_name("data") / "mission-3gram.arpa"
LM_EXAMPLES = 20_000
LM_SEED = 123


def spoken_sentences(n: int = LM_EXAMPLES, seed: int = LM_SEED, known: set[str] | None = None) -> list[list[str]]:
    """Word lists of the generator's spoken-style missions (and what it must refuse), keeping
    only sentences whose every word is in ``known`` (a recogniser's pronouncing dictionary)."""
    from services.translator.corpus import generate

    out = []
    for ex in generate(n, seed=seed):
        if ex.style != "spoken":
            continue
        words = re.sub(r"[^a-z' ]", " ", ex.text.lower()).split()
        if words and (known is None or all(w in known for w in words)):
            out.append(words)
    return out


def phrase_list(sentences: list[list[str]]) -> list[str]:
    """Every word said, for a recogniser that takes a word list (Vosk's grammar)."""
    return sorted({w for s in sentences for w in s})


def build_lm(path: Path = LM_FILE, known: set[str] | None = None) -> Path:
    """Write the trigram model the PocketSphinx engine loads (``w2w asr-lm`` rebuilds it)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(arpa(spoken_sentences(known=known)), encoding="utf-8")
    return path
