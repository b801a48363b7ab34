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


# Whisper takes no word list: it is biased by text it continues from. A mission said the way the
# generator says them, numbers in words (Whisper then writes numbers in words too, which it was
# measured to get right more often than digits: "forty four point six one two" against "44.61"),
# then the command words it would otherwise spell as everyday words ("lawn mower", "loiter").
WHISPER_EXAMPLE = ("start at thirty eight point seven nine six nine north seventy five point one five three eight "
                   "west, dive to five meters, move north for one hundred meters, circle twice clockwise with a "
                   "radius of ten meters, run a lawnmower to the left, spiral out, end at thirty eight point "
                   "seven nine six eight north")
WHISPER_HOTWORDS = ("lawnmower", "loiter", "spiral", "survey lines", "altitude", "depth", "seabed",
                    "counterclockwise", "anticlockwise", "spacing", "extent", "radius", "heading", "knots",
                    "recover", "descend", "surface")


def whisper_prompt(path: Path = WORDS_FILE) -> str:
    """The prompt the Whisper engine decodes after: the example, then the hotwords the mission
    vocabulary holds (each of its words, so a word the generator dropped is not prompted)."""
    known = set(mission_words(path))
    hot = [h for h in WHISPER_HOTWORDS if all(w in known for w in h.split())]
    return WHISPER_EXAMPLE + (". " + ", ".join(hot) + "." if hot else ".")
