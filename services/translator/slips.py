"""What speech recognisers get wrong in a mission, repaired before normalisation.

A pure function of text, safe on typed text too: each repair fires only where the slip's
reading is the one a mission can have, and leaves anything else as it was.

- "and at <position>" for "end at" (the two sound alike; a mission ends at a position), when
  nothing else ends the mission.
- Homophones of digits inside a decimal said digit by digit ("point seven nine for north":
  four; "to", "too": two; "won": one; "ate": eight) and right before a unit ("for meters",
  "to knots"). Outside those, "for" and "to" are the words they look like.
- Whisper's writing: commas and full stops inside a decimal said digit by digit ("thirty six
  point eight, zero two one north"), a second decimal point in one number ("36.8.021") and
  thousands separators ("1,000 m"). A full stop after a number stays: the normaliser reads it as
  the end of a sentence, which it is in typed text.
- Number words written together or apart: "forty-five", "fortyfive" (forty five), "six ty",
  "fif teen" (sixty, fifteen).
- Counts heard as words: "for circles" (four), "to turns each" (two), where a count noun follows;
  "extend" for "extent" after a length ("a hundred meter, extend").
"""

from __future__ import annotations

import re

DIGIT_WORDS = frozenset("zero oh one two three four five six seven eight nine".split())
HOMOPHONES = {"for": "four", "fore": "four", "to": "two", "too": "two", "won": "one", "ate": "eight"}
UNITS = frozenset("m meter meters metre metres ft foot feet yard yards yd km kilometer kilometers kilometre "
                  "kilometres knot knots kn kt kts degree degrees deg".split())
HEMISPHERES = frozenset("north south east west n s e w".split())
TENS = ("twenty", "thirty", "forty", "fifty", "sixty", "seventy", "eighty", "ninety")
UNITS_WORDS = ("one", "two", "three", "four", "five", "six", "seven", "eight", "nine")
# a recogniser splits a number word at its suffix: "six ty", "fif teen", "thir ty"
_SPLIT = {f"{a} {b}": a + b for a, b in [
    ("twen", "ty"), ("thir", "ty"), ("for", "ty"), ("four", "ty"), ("fif", "ty"), ("six", "ty"), ("seven", "ty"),
    ("eigh", "ty"), ("eight", "y"), ("nine", "ty"), ("thir", "teen"), ("four", "teen"), ("fif", "teen"),
    ("six", "teen"), ("seven", "teen"), ("eigh", "teen"), ("nine", "teen")]}
_SPLIT_FIX = {"fourty": "forty", "eightty": "eighty"}
_END_WORDS = re.compile(r"\b(?:end|ending|finish|finishing|recover|recovery|surface at|return to)\b", re.I)
_NUMBERISH = re.compile(rf"^(?:\d[\d.]*|{'|'.join([*DIGIT_WORDS, *TENS, 'ten', 'eleven', 'twelve', 'hundred'])})"
                        rf"(?:teen)?$")


def _glued_number_words(text: str) -> str:
    """forty-five / fortyfive -> forty five."""
    tens, ones = "|".join(TENS), "|".join(UNITS_WORDS)
    return re.sub(rf"\b({tens})-?({ones})\b", r"\1 \2", text, flags=re.I)


def _split_number_words(text: str) -> str:
    for split, joined in _SPLIT.items():
        text = re.sub(rf"\b{split}\b", _SPLIT_FIX.get(joined, joined), text, flags=re.I)
    return text


def _whisper_writing(text: str) -> str:
    # 1,000 -> 1000; not "-33.8480,151.2650" (a pair) nor "0.9,545.4" (a list of decimals)
    text = re.sub(r"(?<![\d.,])(\d{1,3}),(\d{3})(?![\d.,])", r"\1\2", text)
    text = re.sub(r"\b(\d+\.\d+)\.(\d+)\b", r"\1\2", text)  # 36.8.021 -> 36.8021
    return text


def _decimal_runs(words: list[str]) -> list[str]:
    """Inside "point d d d": homophones become digits and punctuation between digits goes."""
    out: list[str] = []
    i = 0
    while i < len(words):
        w = words[i]
        out.append(w)
        i += 1
        if w.lower().strip(",.") != "point" or w.endswith((",", ".")):
            continue
        while i < len(words):
            bare = words[i].lower().rstrip(",.")
            nxt = words[i + 1].lower().rstrip(",.") if i + 1 < len(words) else ""
            if bare in DIGIT_WORDS:
                # a comma or full stop after a digit is Whisper's pause, unless the run ends there
                keep = nxt not in DIGIT_WORDS and nxt not in HOMOPHONES
                out.append(words[i] if keep else bare)
            elif bare in HOMOPHONES and (nxt in DIGIT_WORDS or nxt in HOMOPHONES or nxt in HEMISPHERES
                                         or nxt in UNITS or nxt == ""):
                # "point seven nine for north": a digit; "point five for ninety meters": the word
                out.append(HOMOPHONES[bare] + words[i][len(bare):])
            else:
                break
            i += 1
    return out


def _before_units(words: list[str]) -> list[str]:
    """"for meters", "to knots": a digit the recogniser heard as a word, right before a unit,
    unless a number already stands before it ("ten to meters" is not two meters)."""
    out = list(words)
    for i, w in enumerate(words[:-1]):
        bare = w.lower()
        if bare in HOMOPHONES and words[i + 1].lower().rstrip(",.") in UNITS:
            before = words[i - 1].lower().rstrip(",.") if i else ""
            if not _NUMBERISH.match(before):
                out[i] = HOMOPHONES[bare]
    return out


def _and_at_is_end_at(text: str) -> str:
    """"and at 38.79 north …" at a mission's last position, when nothing else ends it."""
    if _END_WORDS.search(text):
        return text
    matches = list(re.finditer(r"\band at (?=(?:minus |-)?(?:\d|" + "|".join([*TENS, *UNITS_WORDS, "zero", "ten",
                                                                            "eleven", "twelve", "latitude"])
                               + r"))", text, flags=re.I))
    if not matches:
        return text
    m = matches[-1]
    # a position: a hemisphere word or a second number follows within a few words
    tail = text[m.end():].split()[:12]
    if not any(t.lower().strip(",.") in HEMISPHERES or t.lower().startswith("longitude") for t in tail):
        return text
    return text[:m.start()] + "end at " + text[m.end():]


def _repair_line(line: str) -> str:
    # split on single spaces so that joining gives back the line's own spacing
    words = _before_units(_decimal_runs(line.split(" ")))
    return " ".join(words)


_COUNT_NOUNS = r"(?:circles|rings|loops|legs|turns|laps|orbits|spirals|passes|lines|sides|revolutions)"


def _counts_and_words(text: str) -> str:
    text = re.sub(rf"\bfor (?={_COUNT_NOUNS}\b)", "four ", text, flags=re.I)
    text = re.sub(rf"\b(?:to|too) (?={_COUNT_NOUNS}\b)", "two ", text, flags=re.I)
    text = re.sub(r"\b(?:to|too) (turn|lap) each\b", r"two \1s each", text, flags=re.I)
    # "fourteen meters, spacing, and a hundred meter, extend": the survey's extent
    return re.sub(r"\b(meters?|metres?|m|feet|foot|ft|yards?)\b(,?) extend\b", r"\1\2 extent", text, flags=re.I)


def repair(text: str) -> str:
    """The text with the recogniser slips above repaired; typed text comes back as it was (its
    lines too: a line break is a command break to the normaliser)."""
    text = _counts_and_words(_whisper_writing(_split_number_words(_glued_number_words(text))))
    return _and_at_is_end_at("\n".join(_repair_line(line) for line in text.split("\n")))
