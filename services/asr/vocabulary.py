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
WORDS_FILE = LM_FILE.with_name("mission-words.txt")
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
    """Write the trigram model the PocketSphinx engine loads and, beside it, the word list for
    Vosk's grammar (``w2w asr-lm`` rebuilds both; the service reads them, never the generator)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    sentences = spoken_sentences(known=known)
    path.write_text(arpa(sentences), encoding="utf-8")
    path.with_name(WORDS_FILE.name).write_text("\n".join(phrase_list(sentences)) + "\n", encoding="utf-8")
    return path


def mission_words(path: Path = WORDS_FILE) -> list[str]:
    return [w for w in path.read_text(encoding="utf-8").split() if w]
