"""What speech recognisers get wrong in a mission: the slips repaired before normalisation, and
(``heard_doubts``, at the end) the values they are known to mishear, marked in a transcript.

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
- Counts heard as words: "for circles" (four), "to turns each" (two), "clockwise to turn at"
  (two turns), where a count noun follows; "extend" for "extent" after a length ("a hundred
  meter, extend"); "six to meters" (sixty: nobody says "six two meters").
- "then" heard as "end" or "and": "end at west for ninety meters" / "end, spiral out" before the
  mission's real end (an "end" that a command or a compass word follows is "then" when a later
  one ends at a position), and "… and then at <position>" or "then at <position>" at the mission's
  last position when nothing else ends it (the end).
- "for" heard as "four" between a heading and its distance: "heading zero seven two four eighty
  meters", "head three fifty four two hundred meters" (for 80 m, for 200 m): a distance of its
  own follows the "four".
- Whisper's pauses in a compass word ("east, south east for …") and words it hears for a few
  others ("encounter clockwise": then counter clockwise; "folding": holding, before a value;
  "move along to the left": mow the lawn to the left, which a move cannot be; "pacing" after a
  length: spacing; "six out one hundred …" inside a position: south, the hemisphere).
"""

from __future__ import annotations

import re

from shared.language import FIELDS, Mission, spec_of

DIGIT_WORDS = frozenset("zero oh one two three four five six seven eight nine".split())
HOMOPHONES = {"for": "four", "fore": "four", "to": "two", "too": "two", "won": "one", "ate": "eight"}
UNITS = frozenset("m meter meters metre metres ft foot feet yard yards yd km kilometer kilometers kilometre "
                  "kilometres knot knots kn kt kts degree degrees deg".split())
HEMISPHERES = frozenset("north south east west n s e w".split())
TENS = ("twenty", "thirty", "forty", "fifty", "sixty", "seventy", "eighty", "ninety")
UNITS_WORDS = ("one", "two", "three", "four", "five", "six", "seven", "eight", "nine")
TEENS_WORDS = frozenset("ten eleven twelve thirteen fourteen fifteen sixteen seventeen eighteen nineteen".split())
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
    # (a group led by a zero is no thousands: "hdg 090,250m" is a cell, then the next)
    text = re.sub(r"(?<![\d.,])([1-9]\d{0,2}),(\d{3})(?![\d.,])", r"\1\2", text)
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


# verbs that take "for" or "to" themselves: "asked for yards", "converted to metres", "go on to lines"
_TAKES_FOR_OR_TO = frozenset("ask asks want wants wait waits look looks call calls go goes come comes on up back "
                             "switch switched over".split())


def _verb_before(word: str) -> bool:
    w = word.lower().strip(",.;: ")
    return w in _TAKES_FOR_OR_TO or (len(w) > 4 and w.endswith(("ed", "ing")))


def _before_units(words: list[str]) -> list[str]:
    """"for meters", "to knots": a digit the recogniser heard as a word, right before a unit,
    unless a number already stands before it ("ten to meters" is not two meters) or a verb
    that takes the word ("asked for yards")."""
    out = list(words)
    for i, w in enumerate(words[:-1]):
        bare = w.lower()
        if bare in HOMOPHONES and words[i + 1].lower().rstrip(",.") in UNITS:
            before = words[i - 1].lower().rstrip(",.") if i else ""
            if not _NUMBERISH.match(before) and not _verb_before(before):
                out[i] = HOMOPHONES[bare]
    return out


def _bare(w: str) -> str:
    return w.lower().strip(",.;:")


def _is_number_word(w: str) -> bool:
    b = _bare(w).lstrip("-").rstrip("°")
    return bool(_NUMBERISH.match(b)) or b in TEENS_WORDS


def _is_position_at(words: list[str], j: int) -> bool:
    """A position starts at ``words[j]``: numbers (said or written; "minus", "point", "degrees"
    among them), then a hemisphere word or "latitude"/"longitude" — not a unit."""
    if j < len(words) and _bare(words[j]) in ("latitude", "lat"):
        return True
    k = j
    while k < len(words) and (_is_number_word(words[k]) or _bare(words[k]) in ("minus", "point", "degrees", "and")):
        k += 1
    return k > j and k < len(words) and (_bare(words[k]) in HEMISPHERES or _bare(words[k]).startswith(("latitude",
                                                                                                         "longitude")))


def _and_at_is_end_at(text: str) -> str:
    """"and at 38.79 north …" at a mission's last position, when nothing else ends it."""
    if _END_WORDS.search(text):
        return text
    matches = list(re.finditer(r"\b(?:and then|and|then) at (?=(?:minus |-)?(?:\d|" + "|".join([*TENS, *UNITS_WORDS, "zero", "ten",
                                                                            "eleven", "twelve", "latitude"])
                               + r"))", text, flags=re.I))
    if not matches:
        return text
    m = matches[-1]
    if not _is_position_at(text[m.end():].split(" "), 0):
        return text
    return text[:m.start()] + "end at " + text[m.end():]


_COMMAND_WORDS = frozenset("spiral circle circles loiter orbit run go head move dive descend climb ascend rise "
                           "lawnmower mow survey track proceed travel transit turn do make hold steer cruise drive "
                           "continue".split())
_COMPASS = frozenset("north south east west northeast northwest southeast southwest".split())
_NOT_A_VERB_BEFORE = frozenset("the a an its this that each either far other north south east west northern "
                               "southern eastern western deep shallow near to of".split())


def _after_end(words: list[str], i: int) -> int:
    """Where what an "end" at ``words[i]`` ends at starts: after "at", unless a comma closed it."""
    j = i + 1
    if not words[i].endswith((",", ".")) and j < len(words) and _bare(words[j]) == "at":
        j += 1
    return j


def _then_heard_as_end(text: str) -> str:
    """"end at west for ninety meters, …, end at <position>": the earlier "end" is "then"."""
    words = text.split(" ")
    ends = [i for i, w in enumerate(words) if _bare(w) == "end"]
    real = [i for i in ends if _is_position_at(words, _after_end(words, i))]
    if len(ends) < 2 or not real:
        return text
    for i in ends:
        if i >= real[-1] or (i and _bare(words[i - 1]) in _NOT_A_VERB_BEFORE):
            continue
        j = _after_end(words, i)
        if j < len(words) and (_bare(words[j]) in _COMMAND_WORDS or _bare(words[j]) in _COMPASS):
            words[i] = "then" + words[i][3:]  # keeps a comma Whisper wrote after it
            words[i + 1:j] = [""] * (j - i - 1)
    return " ".join(w for w in words if w)


_DISTANCE_START = re.compile(
    rf"^(?:(?:a|one|two|three|four|five|six|seven|eight|nine|\d+) (?:hundred|thousand)\b|(?:{'|'.join(TENS)})\b"
    rf"|(?:{'|'.join(sorted(TEENS_WORDS))})\b|\d+\b)")
_HEADING_WORDS = frozenset("heading bearing course head hdg brg crs steer".split())


def _for_heard_as_four(text: str) -> str:
    """"heading zero seven two four eighty meters": for eighty meters. The "four" is "for" when
    a heading's numbers come before it and a distance of its own (a number, then a unit) after."""
    words = text.split(" ")
    for i, w in enumerate(words):
        if _bare(w) not in _HEADING_WORDS:
            continue
        j = i + 2 if i + 1 < len(words) and _bare(words[i + 1]) in ("of", "on", "at") else i + 1
        k = j  # words[j:k]: the numbers said after the heading word, up to a pause
        while k < len(words) and _is_number_word(words[k]) and (k == j or not words[k - 1].endswith(",")):
            k += 1
        tail = [_bare(x) for x in words[k:k + 3]]
        has_unit = bool(tail) and (tail[0] in UNITS or (tail[0] == "and" and len(tail) > 2 and tail[2] in UNITS))
        for f in range(j + 1, k):
            if has_unit and words[f].lower() == "four" and _DISTANCE_START.match(" ".join(map(_bare, words[f + 1:k]))):
                words[f] = "for"
                break
    return " ".join(words)


def _compass_and_small_words(text: str) -> str:
    # "east, south east for": a compass word Whisper paused inside (no distance between them)
    # (right after a verb of going and before the distance: "north, north-east and east" is a list)
    text = re.sub(r"\b((?:head|heading|go|move|travel|steer|proceed|transit|run|cruise) (?:north|south|east|west)), "
                  r"((?:north|south)[ -]?(?:east|west) (?:for\b|\d))", r"\1 \2", text, flags=re.I)
    text = re.sub(r"\bencounter[ -]?clockwise\b", "then counterclockwise", text, flags=re.I)
    numbers = "|".join([*TENS, *UNITS_WORDS, "zero", "ten"])
    text = re.sub(rf"\bfolding (?=(?:at )?(?:a |\d|{numbers}))", "holding ", text, flags=re.I)
    text = re.sub(r"\bmove along (?=to the (?:left|right)\b)", "mow the lawn ", text, flags=re.I)
    text = re.sub(r"\b(meters?|metres?|m|feet|ft|yards?),? pacing\b", r"\1 spacing", text, flags=re.I)
    # a latitude's hemisphere heard as "out": "… point nine five one six out one hundred and …"
    return re.sub(rf"\bpoint((?: (?:{'|'.join(DIGIT_WORDS)}))+) out (?=(?:{numbers}|a hundred)\b)", r"point\1 south ",
                  text, flags=re.I)


def _repair_line(line: str) -> str:
    # split on single spaces so that joining gives back the line's own spacing
    words = _before_units(_decimal_runs(line.split(" ")))
    return " ".join(words)


_COUNT_NOUNS = r"(?:circles|rings|loops|legs|turns|laps|orbits|spirals|passes|lines|sides|revolutions)"


def _counts_and_words(text: str) -> str:
    def count(digit: str):
        return lambda m: m.group(0) if _verb_before(m.group(1) or "") else (m.group(1) or "") + digit
    text = re.sub(rf"\b(\S+ )?for (?={_COUNT_NOUNS}\b)", count("four "), text, flags=re.I)
    text = re.sub(rf"\b(\S+ )?(?:to|too) (?={_COUNT_NOUNS}\b)", count("two "), text, flags=re.I)
    text = re.sub(r"\b(?:to|too) (turn|lap) each\b", r"two \1s each", text, flags=re.I)
    text = re.sub(r"\b((?:counter|anti)?[ -]?clockwise) (?:to|too) turns?\b(?! each)", r"\1 two turns", text, flags=re.I)
    text = re.sub(rf"\b(six|seven|eight|nine) (?:to|too) (?=(?:{'|'.join(sorted(UNITS))})\b)", r"\1ty ", text, flags=re.I)
    # "fourteen meters, spacing, and a hundred meter, extend": the survey's extent
    return re.sub(r"\b(meters?|metres?|m|feet|foot|ft|yards?)\b(,?) extend\b", r"\1\2 extent", text, flags=re.I)


def repair(text: str) -> str:
    """The text with the recogniser slips above repaired; typed text comes back as it was (its
    lines too: a line break is a command break to the normaliser)."""
    text = _counts_and_words(_whisper_writing(_split_number_words(_glued_number_words(text))))
    text = _compass_and_small_words(text)
    text = "\n".join(_for_heard_as_four(_then_heard_as_end(_repair_line(line))) for line in text.split("\n"))
    return _and_at_is_end_at(text)


# -- values a recogniser may have misheard --------------------------------------------------------

_TEEN_TY = {13: ("thirteen", "thirty"), 14: ("fourteen", "forty"), 15: ("fifteen", "fifty"),
            16: ("sixteen", "sixty"), 17: ("seventeen", "seventy"), 18: ("eighteen", "eighty"),
            19: ("nineteen", "ninety")}
_DIGIT_NAMES = ("zero", "one", "two", "three", "four", "five", "six", "seven", "eight", "nine")
# lengths a dropped "-ty" makes implausibly short ("forty meters" heard "four meters")
_LENGTHS = ("distance_m", "radius_m", "spacing_m", "extent_m")
_HEARD_FIELDS = ("bearing_deg", *_LENGTHS, "z_m", "turns")


def _sounds_like(value: float | None, name: str, said: set[str]) -> str | None:
    """Why ``value`` may have been heard wrong, or None: a number said with a "-teen" or a "-ty"
    (fifteen/fifty, one hundred and forty/fourteen), or a one-digit length (its "-ty" lost).
    ``said``: the transcript's words and digit strings — a bearing read from "west" is not 270
    heard as "two seventy"."""
    if value is None or value != int(value):
        return None
    last = int(value) % 100
    for teen, (a, b) in _TEEN_TY.items():
        if last == teen and (a in said or str(int(value)) in said):
            return f"'{a}' and '{b}' sound alike"
        if last == 10 * (teen - 10) and (b in said or str(int(value)) in said):
            return f"'{b}' and '{a}' sound alike"
    digit = _DIGIT_NAMES[int(value)] if value < 10 else ""
    if name in _LENGTHS and 4 <= value <= 9 and (digit in said or str(int(value)) in said):
        return f"'{digit}' may be '{_TEEN_TY[10 + int(value)][1]}' with its end not heard"
    return None


def heard_doubts(mission: Mission, text: str) -> list[tuple[int, str]]:
    """(command index, reason) for each command of a mission read from a speech recogniser's
    transcript with a value recognisers are known to mishear: the operator who spoke it confirms
    it (measured on espeak speech, Whisper heard "fifteen" as "fifty" and "forty" as "four")."""
    said = set(re.findall(r"[a-z]+|\d+", text.lower()))
    out = []
    for i, cmd in enumerate(mission.commands):
        why = [f"{FIELDS[name].label} {getattr(cmd, name):g}: {reason}" for name in spec_of(cmd).args
               if name in _HEARD_FIELDS and (reason := _sounds_like(getattr(cmd, name), name, said)) is not None]
        if why:
            out.append((i, "heard from speech — " + "; ".join(why) + " — check it"))
    return out
