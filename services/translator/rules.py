"""A second, rule-based reading of the normalised text.

The model reads missions the way the generator says them; operators say them in ways nobody
here wrote down. This reader knows no sentences, only the language's pieces: which words head a
command (circle, spiral, lawnmower, dive …), which words give a number its role (radius,
spacing, "off the bottom" …), where a command ends (a full stop, a line, "then", a second
compass point) and how lists and distributive words share values ("radii of 10, 20 and 30 m,
once each"). It works on the normaliser's output, so units, coordinates and spoken numbers are
already settled.

Its reading is compared with the model's: where they agree the translation is trusted; where
they differ, the commands that differ are marked uncertain (see ``translate.py``). Each reading
also carries its own doubts: a default it had to assume, or a number whose role it guessed.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

from pydantic import ValidationError

from shared.language import Adjust, Circle, End, Mission, Move, Spiral, Start, Track

from .errors import NoStartError, TranslationError
from .normalize import COMPASS_DEG, Normalized
from .ripples import read_rings

# words that head a command of one kind
HEADS = {
    "Cr": {"ripple", "ripples", "circle", "circles", "circling", "circled", "orbit", "orbits", "orbiting", "orbited", "loiter", "loiters",
           "loitering", "loop", "loops", "looping", "ring", "rings", "circuit", "circuits", "pirouette"},
    "Sp": {"spiral", "spirals", "spiraling", "spiralling", "spiraled", "helix", "corkscrew", "coil"},
    "Tr": {"track", "tracks", "tracking", "lawnmower", "lawnmowers", "lawn", "mow", "mowing", "boustrophedon",
           "raster", "bous", "boustro", "tracklines", "transects", "transect", "zigzag", "zig", "ladder", "grid", "swath", "swaths",
           "lanes", "lines", "sweep", "sweeps", "passes", "mower", "survey", "serpentine", "racetrack"},
    "Az": {"dive", "dives", "diving", "descend", "descends", "descending", "submerge", "submerges", "sink", "ascend",
           "ascends", "ascending", "climb", "climbs", "climbing", "rise", "rises", "rising", "adjust", "adjusts",
           "surface", "drop", "drops", "dropping", "settle", "settles", "level", "sinks", "sinking", "descended",
           "dived", "dove"},
}
# heads of a change of depth that go down: "dive to 12 m" is a depth, no guess
DESCENDING = {"dive", "dives", "diving", "descend", "descends", "descending", "descended", "dived", "dove",
              "submerge", "submerges", "sink", "sinks", "sinking", "drop", "drops", "dropping"}
KIND_OF_HEAD = {w: k for k, ws in HEADS.items() for w in ws}
# verbs of going: they start a command whose kind its values decide (a move, or "go down to 5 m")
MOVE_VERBS = {"move", "moves", "moving", "go", "goes", "going", "head", "heads", "transit", "transits", "transiting",
              "proceed", "proceeds", "proceeding", "travel", "travels", "traveling", "travelling", "cruise", "cruising",
              "steer", "steers", "drive", "drives", "driving", "run", "runs", "navigate", "continue", "continues",
              "swim", "fly", "sail", "advance", "push", "traverse", "motor", "steam", "leg", "come",
              "shift", "translate", "jog", "step", "press", "carry", "cross", "nudge", "hop", "dash",
              "drift", "glide", "creep", "mv", "reposition", "relocate", "displace", "send", "sends"}
STRONG_BREAKS = {"then", "next", "afterwards", "afterward", "finally", "subsequently", "followed", "later",
                 "thereafter", "lastly"}
LIGHT_VERBS = {"do", "does", "make", "run", "fly", "perform", "complete", "repeat", "again", "same"}
REPEAT_WORDS = {"repeat", "repeats", "repeated", "repeating", "again", "redo", "another", "same"}
# "a second circle like the first / the last / the previous one": which one it repeats
LIKE_WHICH = {"first", "last", "previous", "earlier", "one", "other", "sec"}
SAME_VALUE = "same-value"  # "same" naming a value said before ("at the same speed"), not a command
# after a compass word, a word that makes it a place: "north-west of the dock", "the west coast"
PLACE_NOUNS = {"of", "coast", "side", "shore", "bank", "wall", "edge", "flank", "corner", "face", "faces",
               "slope", "rim", "entrance", "breakwater", "quay", "pier", "harbour", "harbor", "mole"}
# a shape said before its legs: its speed, depth and side length belong to the legs that follow
POLYGONS = {"square", "rectangle", "triangle", "diamond", "pentagon", "hexagon", "heptagon", "octagon", "polygon",
            "box", "trapezoid", "parallelogram", "rhombus", "star"}
DISTRIBUTIVE = {"each", "all", "both", "every", "throughout", "apiece", "them", "alike"}
RETURN_WORDS = {"return", "returning", "returns", "back", "home", "started", "began", "launched", "origin"}

# role cues: a word near a number that says what the number is
CUES = {
    "radius": {"radius", "radii", "radiuses", "wide"},
    "spacing": {"spacing", "spaced", "apart", "separation", "separated", "interval", "intervals", "offset",
                "offsets", "stepover", "stepping", "pitch", "between"},
    "extent": {"extent", "covering", "cover", "covers", "total", "across", "width", "span", "spanning",
               "overall", "swath", "coverage", "area", "long", "length", "over"},
    "depth": {"depth", "deep", "below", "beneath", "under", "underwater", "down", "submerged", "subsurface",
              "deeper", "shallower"},
    "alt": {"altitude", "above", "off", "bottom", "seabed", "seafloor", "floor", "bed", "height", "clearance",
            "elevation", "agl", "alt", "higher", "lower"},
    "speed": {"speed", "velocity", "pace", "spd"},
    "turns": {"times", "turns", "turn", "laps", "lap", "loops", "revolutions", "revolution", "rounds", "round",
              "orbits", "rotations", "rotation", "circuits", "cycles", "passes", "circles", "spirals", "coils"},
    "bear": {"heading", "bearing", "course", "azimuth", "direction", "true", "hdg", "brg", "headings", "bearings",
             "courses"},
    "dist": {"distance", "ahead", "forward", "away", "further", "onward", "onwards", "out"},
}
# cue words that only ever follow their number ("8 m above the bottom", "20 m apart"): in "… above
# the bottom: 300 m to the north-east" the 300 is not an altitude
POST_CUES = {"bottom", "seabed", "seafloor", "floor", "bed", "apart", "deep"}
CUE_ROLES: dict[str, list[str]] = {}
for _role, _words in CUES.items():
    for _w in _words:
        CUE_ROLES.setdefault(_w, []).append(_role)
# words that may stand between a cue and its number: "a depth of about 5 m", "radius is 10"
FILLER = {"of", "a", "an", "the", "to", "at", "is", "about", "approximately", "roughly", "around", "some", "set",
          "be", "by", "with", "and", "approx", "circa", "nominal", "constant", "steady", "maintain", "hold",
          "keeping", "keep", "holding", "target", "its", "line", "lines", "lane", "lanes", "track", "sea",
          "please", "exactly", "just", "only", "for", "in", "on", "must", "should", "we", "want", "that",
          "held", "kept", "opened", "raised", "increased", "reduced", "lowered", "changed"}
# ("with the altitude held at 4 m", "with the altitude opened up to 3 m for the spiral")
ROLES_OF = {"Mv": ("bear", "dist", "speed", "depth", "alt"), "Tr": ("spacing", "extent", "depth", "alt"),
            "Az": ("depth", "alt"), "Cr": ("turns", "radius", "depth", "alt"), "Sp": ("turns", "radius", "depth", "alt")}
REQUIRED = {"Mv": ("dist",), "Tr": ("spacing", "extent"), "Cr": ("radius",), "Sp": ("radius",), "Az": ()}
LENGTH_ROLES = {"dist", "depth", "alt", "spacing", "extent", "radius"}
UNIT_ROLES = {"deg": {"bear"}, "mps": {"speed"}, "m": {"dist", "depth", "alt", "spacing", "extent", "radius"}}
TURN_WORDS = {"times", "turns", "turn", "laps", "lap", "loops", "revolutions", "revolution", "rounds", "orbits",
              "rotations"}
COUNT_NOUNS = {"legs", "circles", "loops", "orbits", "spirals", "rings", "lines", "lanes", "passes", "sides",
               "bearings", "headings", "courses", "radii",
               "run", "leg", "pass", "transit"}  # "one straight 500 m run west"
# verbs that make a depth or altitude said before a leg its own command: "hold an altitude of 3 m, steer …"
HOLD_VERBS = {"hold", "keep", "maintain", "stay", "remain"}


@dataclass
class Value:
    index: int  # into norm.numbers
    pos: int  # word position
    end: int  # position of the last word of the number (its unit, if any)
    role: str = ""
    cue: str = ""  # the word that gave the role


@dataclass
class Segment:
    head: str | None = None  # command kind from a head word
    verb: bool = False  # a verb of going without a kind
    repeat: bool = False
    values: list[Value] = field(default_factory=list)
    compass: list[str] = field(default_factory=list)
    sides: list[str] = field(default_factory=list)
    dirs: list[str] = field(default_factory=list)
    words: list[str] = field(default_factory=list)
    strong_before: bool = True  # a sentence boundary before it
    strong_after: bool = True
    before_start: bool = False  # said before the start position: context ("the team wants one long run")
    head_word: str = ""
    ignored: list[int] = field(default_factory=list)  # numbers that describe a place, not the mission
    leads: bool = False  # a depth change said "while" the next leg is flown: the leg's depth
    sentence: int = 0  # which sentence of the text it is in
    kind_guess: str = ""  # why its kind was guessed, where no word said it
    repeat_pos: int = -1  # where its repeat word is
    start: int = 0  # the words it was read from: norm.words[start:stop]
    stop: int = 0
    positions_seen: int = 0  # how many positions came before it ended
    moved_before: bool = False  # said after a pattern, done before it ("before the box, though, …")
    retrace: bool = False  # "come back the way it went", "on the reciprocal": the last leg backwards
    places: list[tuple[Value, str]] = field(default_factory=list)  # "120 m south of the launch": a length, a point

    def empty(self) -> bool:
        return not (self.values or self.compass or self.sides or self.dirs or self.head or self.repeat or self.retrace)


@dataclass
class Reading:
    mission: Mission
    doubts: dict[int, str]  # command index -> why this reader is unsure of it
    used: set[int]  # numbers used
    # commands whose doubts are notes, not guesses: the text refers back ("repeat that spiral 10 m
    # shallower") or tells a story before the start. The operator should look, but nothing was
    # guessed — and the model, which never saw such text, is no better judge of it
    notes: set[int] = field(default_factory=set)

    # commands with a length said without its unit ("radius 20"): normal in shorthand, and in a
    # transcript, where every unit is said, the mark of a slip ("fifty foot" heard "fifty four")
    unitless: dict[int, str] = field(default_factory=dict)

    def guessed(self) -> bool:
        return any(i not in self.notes for i in self.doubts)


@dataclass
class Cmd:
    kind: str
    values: dict[str, float] = field(default_factory=dict)
    direction: str | None = None
    side: str | None = None
    compass: str | None = None
    doubts: list[str] = field(default_factory=list)
    distributive: str = ""  # the word that shares this command's values with its run ("both", "each" …)
    surfacing: bool = False  # headed by "surface": a depth of 0 m unless one is said
    said: set[str] = field(default_factory=set)
    unitless: list[str] = field(default_factory=list)  # lengths said without their unit
    sentence: int = 0  # the sentence it was said in
    sources: dict[str, int] = field(default_factory=dict)  # which number of the text each value is
    first_leg: str = ""  # a depth change said of "the first leg" ("leg") or "the first one" ("one") of legs beside it

    def bearing(self) -> float | None:
        """A leg's bearing: its compass word's, else the number said for it."""
        return float(COMPASS_DEG[self.compass]) if self.compass is not None else self.values.get("bear")


def _is(tok: str, prefix: str) -> bool:
    return tok.startswith(prefix) and tok.endswith(">")


SUBJECTS = {"vehicle", "auv", "it", "she", "robot", "glider", "sub", "unit", "boat", "drone"}
DETERMINERS = {"the", "every", "each", "that", "this", "those", "these", "our", "its", "all"}
AFTER_WORDS = {"after", "once", "when", "following", "until", "before", "finishing", "completing", "past", "behind"}


def _reference(words: list[str], breaks: list[str], i: int) -> bool:
    """Whether head word ``i`` names a command said already: "after the last ring", "on every ring",
    "once the outer ring is finished" — a determiner (and up to two words) before it, and either a
    word of time before that or no number after it in its sentence."""
    j = i - 1
    while j >= 0 and i - j <= 3 and words[j] not in DETERMINERS and not words[j].startswith("<") and (
            words[j] not in KIND_OF_HEAD and words[j] not in MOVE_VERBS and words[j] not in LIGHT_VERBS):
        if words[j] in SUBJECTS:
            return False  # "the vehicle spirals out …": a verb with its subject
        j -= 1
    if j < 0 or words[j] not in DETERMINERS or any(breaks[k] for k in range(j + 1, i + 1)):
        return False
    if {"same", "identical", "mirror", "another", "new"} & set(words[j + 1:i]):
        return False  # "and the same orbit": a repeat, read as one; "the mirror-image lawnmower": a new one
    if j > 0 and words[j - 1] in AFTER_WORDS:
        return True
    # "… spiral out …, and for the spiral please keep her 3 m above the bottom": that spiral, said
    # before (not "that leg sets the lines for the lawnmower, which steps …": first said there)
    start = next((k for k, x in enumerate(words) if _is(x, "<p")), len(words))
    if j > 0 and words[j - 1] in ("for", "during") and any(
            KIND_OF_HEAD.get(words[k]) == KIND_OF_HEAD[words[i]] and any(breaks[m] for m in range(k + 1, j))
            for k in range(start, j - 1)):
        return True
    if j > 0 and (words[j - 1] in LIGHT_VERBS or words[j - 1] in REPEAT_WORDS or words[j - 1] in MOVE_VERBS):
        return False  # "do the circle at 20 m", "repeat the spiral"
    k = i + 1
    while k < len(words) and breaks[k] != ";" and words[k] not in STRONG_BREAKS and not words[k].startswith("<p"):
        if words[k].startswith("<n"):
            return False
        k += 1
    return True


# nouns for a command said again without its kind: "does the same pattern again"
REPEATED_NOUNS = {"there", "again", "here", "thing", "pattern", "survey", "routine", "sequence", "procedure", "way",
                  "manoeuvre", "maneuver", "job", "run", "one", "ones", "at", "on", "over", "around", "for"}


def _repeat_same(words: list[str], breaks: list[str], i: int) -> bool:
    """Whether "same" at ``i`` says a command again ("the same spiral", "same two rings", "the same
    box again", "and the same there") rather than a value ("at the same depth")."""
    if i > 1 and words[i - 2] in ("are", "is", "be", "were", "was", "look", "looks", "stay", "stays"):
        return False  # "so all three sides are the same": a comparison
    j = i + 1
    if j < len(words) and _is(words[j], "<n"):
        j += 1  # "the same two rings"
    while j < len(words) and words[j] in COUNT_ADJECTIVES:
        j += 1
    nxt = words[j] if j < len(words) else ""
    if i > 0 and words[i - 1] == "the" and (nxt == "" or (i + 1 < len(breaks) and breaks[i + 1])):
        return True  # "… and then the same."
    return nxt in REPEATED_NOUNS or nxt in KIND_OF_HEAD or nxt in POLYGONS or nxt in COUNT_NOUNS - {"legs", "leg"}


def _legs_follow(words: list[str], breaks: list[str], i: int, norm: Normalized | None) -> bool:
    """Whether legs are still to be said after word ``i``, past a break: a compass point or a
    bearing word before the next position ("three 300 m legs at 1.5 m/s, headings 060, …"; not
    "six legs of 80 m on bearings …", whose bearings are its own)."""
    broken = False
    before_start = not any(_is(x, "<p") for x in words[:i])
    for j in range(i + 1, len(words)):
        w = words[j]
        broken = broken or bool(breaks[j])
        if _is(w, "<p"):
            if before_start:
                before_start = False  # a list's title: "Reef outline (all legs at 1.2 m/s) | 1. Start … | 2. N 140 m"
                continue
            return False
        if broken and (w in ("heading", "bearing", "course", "headings", "bearings", "courses") or (
                norm is not None and _is(w, "<w") and norm.slots[int(w[2:-1])] in COMPASS_DEG)):
            return True
    return False


def _head_kind(words: list[str], i: int, cur: Segment, breaks: list[str] | None = None,
               norm: Normalized | None = None) -> str | None:
    """The kind of command word ``i`` heads, if any, given the segment it falls in ("Poly" for a
    shape said before its legs). Words that can head a command but here do not are told apart."""
    w = words[i]
    breaks = breaks or [""] * len(words)
    kind = KIND_OF_HEAD.get(w)
    if w in ("zigzag", "zig") and norm is not None and _legs_follow(words, breaks, i, norm) and not any(
            x in ("spacing", "extent", "apart", "lines", "side") for x in words[i + 1:i + 8]):
        return "Poly"  # "a zig zag of four legs, 100 m each, alternating NE and SE": the legs, not a lawnmower
    if w in ("swath", "swaths", "coverage") and cur.head == "Tr" and i > 1 and words[i - 1] == "m" and _is(words[i - 2], "<n"):
        return None  # "lines every 20 m across an 80 m swath": the lawnmower's width, not another one
    if w in POLYGONS:
        kind = "Poly"
    if w == "survey" and not (i + 1 < len(words) and words[i + 1] in {"lines", "line", "pattern", "grid", "lanes",
                                                                       "legs", "tracks", "passes", "mower"}) and not (
            norm is not None and cur.head != "Tr" and any(
                _is(x, "<w") and norm.slots[int(x[2:-1])] in ("left", "right") for x in words[i + 1:i + 7])):
        kind = None  # "survey the area" heads nothing; "survey lines", "survey to the left: …" is a lawnmower
    if w in ("lines", "passes", "lanes", "grid", "sweep", "sweeps", "ladder", "square", "box") and cur.head == "Tr":
        kind = None
    if w in ("lines", "lanes", "passes", "tracks", "legs", "transect", "transects", "grid", "survey", "loop", "box",
             "circuit") and i > 0 and words[i - 1] in ("the", "those", "these", "this", "that", "our") and not (
            cur.repeat or (i > 1 and words[i - 2] in LIGHT_VERBS)):
        kind = None  # "after the lines", "close the loop", "the end of the transect": said already, not a new one
    if kind in ("Cr", "Sp", "Tr") and _reference(words, breaks, i):
        kind = None
    if kind == "Cr" and cur.head == "Cr" and w in ("circle", "ring", "loop") and i > 2 and not breaks[i] and (
            words[i - 1] in ("radius", "diameter") or (words[i - 1] == "m" and words[i - 3] in ("a", "an"))):
        kind = None  # "orbit a 120 ft diameter circle three times": the circle the verb heads
    if kind in ("Cr", "Sp", "Tr") and i > 1 and words[i - 2] == "the" and words[i - 1] in (
            "outer", "inner", "outermost", "innermost", "last", "final", "first") and set(
            words[max(0, i - 6):i]) & {"after", "finished", "completed", "done", "completing", "finishing"}:
        kind = None  # "after it has finished the outer ring, bring it up …": the ring said
    if w in ("do", "fly", "make", "perform", "complete") and i + 2 < len(words) and _is(words[i + 1], "<n") and (
            words[i + 2] in TURN_WORDS - {"times"}) and not {"spiral", "spirals", "spiralling"} & set(words[i + 3:i + 8]):
        kind = "Cr"  # "… and at 10 m depth do one lap each on radii of 20, 40 and 60 m"
    if w in ("legs", "sides", "transects", "transits", "runs") and cur.head is None and not cur.compass and not cur.verb and not _selecting(cur) and (
            set(words[max(0, i - 4):i]) & (DISTRIBUTIVE - {"them"}) or any(_is(x, "<n") for x in words[max(0, i - 3):i])
            or (cur.empty() and not cur.words)) and _legs_follow(words, breaks, i, norm):
        kind = "Poly"  # "all four sides at 1.5 m/s and 8 m above the bottom: …", "three 300 m legs at 1.5 m/s"
    if w in ("lines", "line") and i + 1 < len(words) and words[i + 1] == "up":
        kind = None  # "so that it lines up along the cable"
    side_next = i + 1 < len(words) and (_is(words[i + 1], "<w") or _is(words[i + 1], "<n"))
    if w == "track" and not side_next and ({"her", "his", "its", "their", "own", "on"} & set(words[max(0, i - 3):i])
                                           or (i > 0 and _is(words[i - 1], "<w"))):
        kind = None  # "follows her track", "came off on a north-westerly track": a path; not "… north-east, track right"
    if kind == "Az" and {"no", "without", "not", "never"} & set(words[max(0, i - 3):i]):
        return None  # "… — no depth change for any of it"
    if w in ("drop", "drops", "dropping") and i + 1 < len(words) and words[i + 1] in ("into", "in", "onto"):
        return None  # "drop into a lawnmower": the pattern begins, no depth change
    if kind == "Az" and w != "surface" and i > 0 and words[i - 1] in DETERMINERS and not breaks[i] and not (
            i > 1 and (words[i - 2] in LIGHT_VERBS or words[i - 2] in REPEAT_WORDS)):
        kind = None  # "finish the dive with a spiral": the whole mission, not a depth change
    if w in ("change", "set", "alter", "modify", "switch") and i + 1 < len(words) and (words[i + 1] in (
            "depth", "altitude", "to") or (words[i + 1] == "the" and words[i + 2:i + 3] in (["depth"], ["altitude"]))):
        kind = "Az"  # "change altitude to 3 m", "set depth 10", "set the depth to 5 m" (not "to set the line direction")
    if w in ("down", "up") and i > 0 and (words[i - 1] in MOVE_VERBS | {"get", "gets", "getting"} or (
            words[i - 1] in ("it", "her", "vehicle", "auv") and i > 1 and words[i - 2] in (
                "take", "bring", "get", "send", "put"))):
        kind = "Az"  # "go down to 5 m", "come up to 2 m"
    if w == "surface" and i > 0 and words[i - 1] in ("the", "below", "beneath", "under"):
        kind = None  # "5 m below the surface" is a depth, not a command
    if w in ("turn", "turns", "round", "rounds", "loops", "circles", "spirals", "passes") and cur.head in ("Cr", "Sp", "Tr") and not (
            cur.head == "Tr" and w in ("loops", "circles", "spirals")):
        kind = None  # a count of the command already under way (but "… lawnmower …, then makes two circles …")
    if w == "loop" and cur.head in ("Cr", "Sp"):
        kind = None
    if w in ("circle", "circles", "orbit", "orbits") and cur.head in ("Cr", "Sp") and i > 1 and not breaks[i] and (
            _is(words[i - 1], "<n") or (words[i - 1] in ("full", "complete", "whole") and _is(words[i - 2], "<n"))):
        kind = None  # "loiter one full circle clockwise": the loiter's turns
    if w in DESCENDING and i > 0 and not breaks[i] and words[i - 1] in (
            "seabed", "bottom", "seafloor", "floor", "slope", "shelf", "ground", "terrain", "reef", "wall"):
        kind = None  # "because the seabed drops off": the ground, not the vehicle
    if w == "lawn" and words[i - 2:i] == ["mow", "the"]:
        kind = None  # "mow the lawn" is one lawnmower
    return kind


def _segments(norm: Normalized) -> tuple[list[Segment], list[int]]:
    words, breaks = norm.words, norm.breaks or [""] * len(norm.words)
    segs: list[Segment] = []
    positions: list[int] = []
    cur = Segment()
    sentence, start_sentence, last_position_sentence = 0, -1, -1

    def close(next_strong: bool) -> None:
        nonlocal cur
        cur.strong_after = next_strong
        cur.before_start = not positions
        cur.stop = i
        cur.positions_seen = len(positions)
        if not cur.empty():
            segs.append(cur)
        cur = Segment(strong_before=next_strong, ignored=cur.ignored if cur.empty() else [], sentence=sentence,
                      start=cur.start if cur.empty() else i, places=cur.places if cur.empty() else [])

    i = 0
    while i < len(words):
        w = words[i]
        brk = breaks[i] if i < len(breaks) else ""
        if brk == ";":
            sentence += 1
        if w == "then" and _list_goes_on(words, breaks, i, norm):
            cur.words.append("then")  # "at 15 m radius then 30 then 45": one list, said with "then"
            i += 1
            continue
        if brk == ";" or w in STRONG_BREAKS:
            close(True)
        elif brk == "," and cur.head == "Poly" and cur.values and not (_is(w, "<n") and _is(words[i - 1], "<n")) \
                and w not in DISTRIBUTIVE and not (_is(w, "<n") and set(words[i + 1:i + 4]) & (
                    Z_CUES | {"off", "mps"})) and not all(
                    not norm.units[v.index] and _count_noun(words, v.end + 1) for v in cur.values):
            # "a box at 2 m altitude, all legs at 1.2 m/s: …", "all legs 60 m at 0.8 m/s, 2 m off the
            # bottom: …" are still the shape
            close(False)  # "a 200 m square at 1 m/s: north …": the shape's words end at the break
        elif brk == ",":
            cur.strong_after = False
        if w in STRONG_BREAKS:
            i += 1
            continue
        if (w in ("the", "both", "all") and i + 1 < len(words) and words[i + 1] in SELECTORS or (
                w in ("long", "short", "longer", "shorter", "inner", "outer") and brk and i + 1 < len(words)
                and words[i + 1] in COUNT_NOUNS | {"things", "ones"})) and (
                cur.values or cur.dirs or cur.compass) and (brk or words[i - 1] in ("and", "with")) and not _selecting(cur) and not any(
                a == "the" and b in SELECTORS for a, b in zip(cur.words, cur.words[1:])) and (
                cur.head not in ("Cr", "Sp") or any(norm.units[v.index] == "m" and words[v.end + 1:v.end + 2] != []
                                                    and words[v.end + 1] not in CUES["depth"] | CUES["alt"]
                                                    for v in cur.values)):
            # … but "two rings around it, three laps each, the first on a 15 m radius and the second on
            # 30 m" says the rings' radii: still the rings
            close(False)  # "radii of 8, 16 and 24 m, the first two clockwise and the last …": what picks some out
        if w == "again" and cur.dirs and not cur.values and cur.words[:1] == ["the"] and i > 0 and _is(
                words[i - 1], "<w"):
            i += 1  # "… the third clockwise again": as the first was, no repeat
            continue
        if w in ("while", "whilst") and cur.head == "Az" and cur.values and not cur.compass:
            cur.leads = True  # "dive to 10 m while heading west 200 m"
            close(False)
            i += 1
            continue
        if _is(w, "<p"):
            if not positions:
                start_sentence = sentence
            nxt_brk = breaks[i + 1] if i + 1 < len(breaks) else ";"
            if not (cur.head and not cur.values and not cur.repeat and not positions and nxt_brk != ";"
                    and "from" in cur.words[-4:]):
                close(True)  # … but "it spirals out from the start point, <p>, three turns …" goes on
            positions.append(int(w[2:-1]))
            last_position_sentence = sentence
            i += 1
            continue
        kind = _head_kind(words, i, cur, breaks, norm)
        if kind is not None:
            if cur.head is None and _is_leg(cur, norm):
                moved = _z_for_next(cur, norm, i) if kind in ("Cr", "Sp", "Tr") else []
                close(False)  # "east for 100 m, circle …": the leg is complete
                cur.values = moved  # "north 150 m and, 4 m off the bottom, circle …": the circle's
            if cur.repeat and not cur.values and i - cur.repeat_pos > 3:
                pass  # "the same again so that it zig-zags": a description, not what is repeated
            elif cur.repeat and not cur.values:
                cur.head, cur.head_word = kind, w  # "repeat that circle": the repeat names what it repeats
            elif cur.head is None and not cur.verb:
                cur.head, cur.head_word = kind, w
            elif cur.head is None and cur.verb and not cur.compass and all(
                    not norm.units[v.index] and _count_noun(words, v.end + 1) for v in cur.values):
                cur.head = kind  # "go and circle", "fly three concentric circles"
            elif cur.head is None and cur.verb and not cur.compass and kind in ("Cr", "Sp", "Tr") and cur.values and all(
                    v.role in ("depth", "alt") for v in cur.values):
                cur.head = kind  # "…, 5 m above the seabed, run a lawnmower": the depth it was said with
            elif cur.head == kind and not cur.values and not cur.dirs:
                pass  # "circle, loiter …": one command said twice
            elif cur.head == "Cr" and kind == "Cr" and cur.head_word in ("ripple", "ripples") and not (
                    cur.dirs or any(v for v in cur.values if norm.units[v.index] != "m"
                                    and _count_noun(words, v.end + 1) != w)):
                # "a ripple: a 40 m diameter circle clockwise, then …": the first circle; "a ripple of
                # three rings, 50, 100 and 150 m": the rings are the ripple
                cur.head_word = w
            elif cur.head is None and cur.verb and kind in ("Az", "Poly") and not cur.compass:
                cur.head = kind  # "go down to 5 m", "run a 200 m square": the verb's values are the shape's
            else:
                last = cur.values[-1] if cur.values else None
                count = [last] if last is not None and not norm.units[last.index] and norm.numbers[last.index] in range(
                    1, 21) and words[last.pos - 1] not in CUE_ROLES and all(
                    _is(x, "<w") or x in COUNT_ADJECTIVES for x in words[last.end + 1:i]) else []
                if count:
                    # "come up to 5 m above the seabed and put two circles …", "… ascend to 6 m and do one
                    # clockwise loop": the circles' count
                    cur.values.pop()
                # "… lawnmower …, and when the lines are done makes two counter-clockwise circles": the circles'
                turning = [x for x in words[max(0, i - 3):i] if _is(x, "<w") and norm.slots[int(x[2:-1])] in ("cw", "ccw")
                           ] if kind in ("Cr", "Sp") and cur.head not in ("Cr", "Sp") else []
                moved_dirs = cur.dirs[-len(turning):] if turning and len(cur.dirs) >= len(turning) else []
                if moved_dirs:
                    cur.dirs = cur.dirs[:-len(moved_dirs)]
                close(False)
                cur.head = kind
                cur.values = count
                cur.dirs = moved_dirs
            cur.words.append(w)
            i += 1
            continue
        if w in MOVE_VERBS and i > 0 and words[i - 1] in ("without", "no", "any", "not", "never"):
            w = ""  # "without any transit": no leg
        if w == "head" and i > 0 and words[i - 1] in DETERMINERS | {"a", "coral", "well", "reef", "pier", "jetty", "rock"}:
            w = ""  # "around the coral head with radii of …": a thing, not a leg
        if w == "leg" and i > 0 and words[i - 1] in DISTRIBUTIVE - {"them"} | SELECTORS:
            w = ""  # "each leg at 0.8 m/s", "the first leg at 8 m depth": the legs said, no new one
        if w in MOVE_VERBS and i > 0 and words[i - 1] in ("being", "be", "is", "are", "were", "was"):
            cur.words.append(w)  # "all legs being run at a depth of 5 m": said of the legs, no new one
            i += 1
            continue
        if w in ("all", "every", "each", "everything") and brk and (
                w == "everything" or _names_the_run(words, i + 1, len(words))) and cur.values and (
                _is_leg(cur, norm) or (w == "everything" and cur.head in ("Tr", "Cr", "Sp"))):
            # "…, and finally 200 m west, all legs being run at 5 m depth", "…, then north 150 m, everything at
            # 1.5 m/s and 5 m deep": the run's, not the last leg's
            close(False)
        if w in ("leg", "transit", "run") and i > 0 and (words[i - 1] in ("that", "this", "its", "same") or (
                words[i - 1] == "the" and words[i + 1:i + 2] in (["line"], ["leg"], ["track"], ["direction"]))):
            # (and "to the left of the transit line": a line named, no new leg)
            cur.words.append(w)  # "that leg is the template for …": the leg said, named
            i += 1
            continue
        if w in MOVE_VERBS and not (w in ("make", "come", "run", "carry", "step", "leg")
                                    and cur.head is not None and not (cur.head == "Az" and cur.values)):
            # … but "dive to 10 m, run south-east 500 m": the depth change is complete, a leg begins
            if cur.head is not None or cur.compass or _core_move(cur, norm):
                # "go 250 m east and, 5 m above the seabed, run a lawnmower …": the lawnmower's
                ahead = next((KIND_OF_HEAD[x] for x in words[i + 1:i + 4] if x in KIND_OF_HEAD), None)
                moved = _z_for_next(cur, norm, i) if ahead in ("Cr", "Sp", "Tr") and cur.head is None and _is_leg(
                    cur, norm) else []
                close(False)
                cur.values = moved
            cur.verb = True
            cur.words.append(w)
            i += 1
            continue
        nxt_word = words[i + 1] if i + 1 < len(words) else ""
        if w == "same" and not _repeat_same(words, breaks, i):
            w = SAME_VALUE  # "the same speed", "of the same kind": a reference to a value, not a repeat
        if w == "identical" and nxt_word in KIND_OF_HEAD:
            w = "same"  # "one last identical orbit"
        if w == "again" and cur.values and (cur.compass or cur.head or cur.verb or all(
                norm.units[v.index] == "mps" for v in cur.values) or set(cur.words) & {"bearing", "heading", "course"}):
            w = ""  # "back west the same 120 m, again at 0.8 m/s", "… 4 m off the seabed again": as before
        if (w == "like" and cur.head in ("Cr", "Sp", "Tr") and not cur.repeat and nxt_word in ("the", "that", "this")
                and i + 2 < len(words) and (words[i + 2] in LIKE_WHICH or KIND_OF_HEAD.get(words[i + 2]) == cur.head)):
            # "then a second circle like the first but with a radius 10 m larger": a repeat with changes
            cur.repeat = True
            cur.repeat_pos = i
            cur.words.append(w)
            i += 1
            continue
        if w in REPEAT_WORDS and (w != "another" or nxt_word in KIND_OF_HEAD):
            if w != "another" and (cur.compass or cur.values) and not (cur.repeat and w == "again" and not cur.values):
                # (but "repeat the last leg, south again 500 m" is one repeat)
                close(False)  # "… then do the same spiral again": a head alone becomes the repeat
            cur.repeat = w != "another"
            cur.repeat_pos = i
            cur.words.append(w)
            i += 1
            continue
        if _is(w, "<w"):
            slot = norm.slots[int(w[2:-1])]
            if slot in COMPASS_DEG and i + 1 < len(words) and (words[i + 1] in PLACE_NOUNS or (
                    words[i + 1] == "end" and i > 0 and words[i - 1] == "the" and not breaks[i + 1])):  # "at the north end"
                cur.words.append(slot)  # "somewhere north-west of the dock": a place, not a leg
                if cur.values and cur.values[-1].end in (i - 1, i - 2 if words[i - 1] == "due" else i - 1) and \
                        norm.units[cur.values[-1].index] == "m" and words[i + 1] == "of":
                    place = cur.values.pop()
                    cur.ignored.append(place.index)  # "roughly 300 m west of the wellhead": where it is
                    cur.places.append((place, slot))
                i += 1
                continue
            if slot in COMPASS_DEG and i > 0 and words[i - 1] in ("step", "steps", "stepping", "stepped") and (
                    cur.head == "Tr" or (segs and segs[-1].head == "Tr") or "lines" in cur.words):
                cur.words.append(slot)  # "a lawnmower to starboard (on that heading the lines step south)": why
                i += 1
                continue
            if slot in COMPASS_DEG:
                if cur.compass or cur.head == "Poly" or (cur.head not in (None, "Az") and not cur.verb) or any(
                        v for v in cur.values if norm.units[v.index] == "deg") or (
                        brk and _has_bearing(cur, norm) and _has_distance(cur, norm)):
                    close(False)  # (… and "380m hdg 300, N 380m": a leg said whole, then the next)
                cur.compass.append(slot)
            elif slot in ("left", "right"):
                cur.sides.append(slot)
            else:
                if ((cur.dirs and (cur.values or cur.head)) or (cur.head in (None, "Mv") and _is_leg(cur, norm))) and (
                        not _selecting(cur)):
                    close(False)  # "… go north 150 m and finish with a ccw spiral": the spiral's direction
                    last = segs[-1] if segs else None
                    if (last is not None and last.values and i >= 3 and words[i - 1] in TURN_WORDS
                            and last.values[-1].pos == i - 2 and words[i - 3] in ("a", "an")):
                        cur.values.append(last.values.pop())  # "… where it completes a 3-turn | ccw spiral": its turns
                cur.dirs.append(slot)
            i += 1
            continue
        if (w == "radius" and brk == "," and "radius" in cur.words and cur.head in ("Cr", "Sp", None)
                and any(not norm.units[v.index] and words[v.end + 1:v.end + 2] == ["times"] for v in cur.values)):
            close(False)  # "circles cw: r=10m x2, r=20m x2, r=30m x1": each radius with its turns
        if w in ("heading", "bearing", "course", "azimuth", "headings", "bearings") and i + 1 < len(words) and _is(
                words[i + 1], "<n") and (_is_leg(cur, norm) or cur.head not in (None, "Az", "Poly") or (
                    brk and cur.words[:1] in (["depth"], ["altitude"]) and len(cur.values) == 1) or (
                    cur.head == "Az" and cur.values and not cur.compass)):
            # "… 3 times, heading 090 300 m": a bearing starts the next leg; "dep 30ft, hdg 315 …": a cell;
            # "dive to fifteen meters course zero four five for six hundred meters": a depth change, then a leg
            close(True)
        if _is(w, "<n"):
            k = int(w[2:-1])
            end = i + 1 if norm.units[k] and i + 1 < len(words) and words[i + 1] == norm.units[k] else i
            if cur.values and norm.numbers[cur.values[-1].index] == norm.numbers[k] and norm.units[k] in ("m", "mps") and (
                    norm.units[k] == norm.units[cur.values[-1].index]) and set(
                    words[cur.values[-1].end + 1:i]) <= {"which", "is", "that", "thats", "ie", "i", "e", "or", "so"}:
                # "half a nautical mile — 0.5 nmi —", "at half a metre per second, which is 0.5 m/s": said twice
                cur.ignored.append(k)
                i = end + 1
                continue
            if (not norm.units[k] and end + 1 < len(words) and words[end + 1] in TURN_WORDS
                    and any(x.end + 1 < len(words) and words[x.end + 1] in TURN_WORDS
                            and not (cur.head and words[x.end + 1] == cur.head_word) for x in cur.values)):
                close(False)  # "once with 45 m and once more with 60 m": a second count of turns
            elif (not norm.units[k] and norm.numbers[k] in (1, 2, 3, 4, 5) and end + 2 < len(words) and not _selecting(cur)
                  and words[end + 1] in ("at", "with") and _is(words[end + 2], "<n")
                  and norm.units[int(words[end + 2][2:-1])] == "m" and any(
                      _counts_turns(words, x.end) or (
                          not norm.units[x.index] and words[x.end + 1] in ("at", "with")) for x in cur.values)):
                close(False)  # "one turn at a 15 m radius, one at 30 m": the next circle
            if (not norm.units[k] and cur.head is None and _has_bearing(cur, norm) and _has_distance(cur, norm)
                    and _distance_follows(words, end, norm)):
                close(False)  # "060 for 120 m, 150 for 80 m": the next bearing starts the next leg
            if norm.units[k] == "m" and _is_leg(cur, norm) and cur.head in (None, "Poly") and _has_distance(
                    cur, norm) and not _cued(words, i, end, breaks):
                close(False)  # "SE 60 m, 60 m SW": a second distance starts the next leg
            cur.values.append(Value(index=k, pos=i, end=end))
            i = end + 1
            continue
        cur.words.append(w)
        if cur.verb and (w in RETRACE_WORDS or (w in ("came", "went", "come") and cur.words[-3:-1] in (
                ["way", "it"], ["way", "she"], ["way", "we"]))):
            cur.retrace = True  # "then come back the way it went", "back on the reciprocal"
        i += 1
    close(True)
    if len(positions) >= 2:
        # words after the end position that say no value ("please don't go any further south, there's
        # a cable there") are the story's, not the mission's
        segs = [seg for seg in segs if seg.positions_seen < len(positions) or seg.values or seg.head]
        # … and so are the sentences after the end position's, when the mission was told before it
        # ("… finish at <p>. Ferries run every 40 minutes.", "… recover at <p>. It's minus 12 on deck."),
        # unless one gives the legs a value of the mission ("Note: all legs at 1.2 m/s and 5 m depth")
        if any(not seg.before_start and seg.positions_seen < len(positions) and (seg.values or seg.head) for seg in segs):
            after = [seg for seg in segs if seg.positions_seen == len(positions) and seg.sentence > last_position_sentence]
            kept = {s.sentence for s in after if (set(s.words) & {"throughout", "legs", "leg", "sides", "side", "rings",
                                                                  "circles", "orbits", "lines", "lanes", "passes"}
                                                  and any(norm.units[v.index] in ("m", "mps", "deg") for v in s.values))
                    or any(norm.units[v.index] in ("m", "mps") and set(norm.words[max(0, v.pos - 3):v.pos]) & (
                        DISTRIBUTIVE - {"them"} | {"everything"}) for v in s.values)}  # "(all at 1.8 m/s, …)"
            dropped = [seg for seg in after if seg.sentence not in kept]
            segs = [seg for seg in segs if seg not in dropped]
            if segs:  # their numbers are the story's: no command is to use them
                segs[-1].ignored += [k for seg in dropped for k in [*seg.ignored, *(v.index for v in seg.values)]]
    for seg in segs:
        if seg.before_start:
            for v in list(seg.values):
                if _names_a_place(words, v, norm):
                    seg.values.remove(v)
                    seg.ignored.append(v.index)  # "Baltic 2 array", "Formosa 1, off Miaoli": a name
        if seg.before_start and seg.sentence == start_sentence and seg.values and not set(seg.words) & STORY_WORDS:
            seg.before_start = False  # "at 1.3 m/s and 25 m depth, starting from <p>, steer …": the mission's
    return segs, positions


# words of the mission's own language: a bare number after any other word, before the start
# position, is part of a name ("Hornsea 3", "Formosa 1, off Miaoli") and no value
MISSION_WORDS = (set(CUE_ROLES) | FILLER | set(KIND_OF_HEAD) | MOVE_VERBS | LIGHT_VERBS | REPEAT_WORDS | STRONG_BREAKS
                 | TURN_WORDS | COUNT_NOUNS | POLYGONS | DISTRIBUTIVE | HOLD_VERBS | DETERMINERS | DESCENDING
                 | {"x", "by", "from", "then", "legs", "leg", "first", "second", "third", "last"})


def _names_a_place(words: list[str], v: Value, norm: Normalized) -> bool:
    """Whether a number said before the start position is part of a name: a whole number without a
    unit, right after a word that is not of the mission and not followed by a count's noun."""
    number = norm.numbers[v.index]
    if norm.units[v.index] or number != int(number) or v.pos == 0:
        return False
    before = words[v.pos - 1]
    after = words[v.end + 1] if v.end + 1 < len(words) else ""
    return (before.isalpha() and before not in MISSION_WORDS
            and after not in TURN_WORDS | COUNT_NOUNS | {"times", "x", "m", "ft"})


REPEAT_NOTE = "a repeat of an earlier command"
ORDER_NOTE = "said after the pattern or leg it comes before ('before the box, though, …'): put before it"
SAME_HEADING_NOTE = "the bearing of the leg before ('on the same heading')"
# words of the story around a mission, not of the mission: "so we keep it short and on the surface: start at …"
STORY_WORDS = {"we", "i", "our", "us", "they", "want", "wants", "need", "needs", "client", "team", "because", "since"}
# a sentence that names a pattern with one of these, and says nothing else, tells why, not what
REMARK_WORDS = {"is", "are", "was", "were", "has", "have", "had", "prefer", "prefers", "why", "because", "than",
                "instead", "rather"}


def _counts_turns(words: list[str], end: int) -> bool:
    """Whether the number ending at ``end`` counts turns: "2 turns", "2 ccw turns", "two full turns"."""
    j = end + 1
    while j < len(words) and (_is(words[j], "<w") or words[j] in ("full", "complete", "whole")):
        j += 1
    return j < len(words) and words[j] in TURN_WORDS


def _list_goes_on(words: list[str], breaks: list[str], i: int, norm: Normalized) -> bool:
    """Whether "then" at ``i`` joins a list of bare numbers ("headings 30 then 90 then 150") rather
    than starting the next command: a number with a unit or a role word before it, then only a bare
    number and another joiner or the end of the sentence."""
    if not (i > 0 and i + 1 < len(words) and _is(words[i + 1], "<n") and not norm.units[int(words[i + 1][2:-1])]):
        return False
    before = words[i - 1]
    if not (_is(before, "<n") or (before in ("m", "mps", "deg") and i > 1 and _is(words[i - 2], "<n")) or (
            before in CUE_ROLES and any(_is(w, "<n") for w in words[max(0, i - 4):i - 1]))):
        return False  # "headings 30 then 90", "at 15 m then 30", "at 15 m radius then 30"
    after = words[i + 2] if i + 2 < len(words) else ""
    return after in ("then", "and", "end", "") or after.startswith("<p") or bool(
        i + 2 < len(breaks) and breaks[i + 2])


COUNT_ADJECTIVES = {"concentric", "full", "more", "identical", "nested", "complete", "separate", "equal", "clockwise",
                    "counterclockwise", "further", "additional", "straight"}


def _skip_adjectives(words: list[str], j: int) -> str:
    """The first word from ``j`` on that is no compass word or count adjective."""
    while j < len(words) and (_is(words[j], "<w") or words[j] in COUNT_ADJECTIVES):
        j += 1
    return words[j] if j < len(words) else ""


def _count_noun(words: list[str], j: int) -> str:
    while j < len(words) and (_is(words[j], "<w") or words[j] in COUNT_ADJECTIVES):
        j += 1
    if j + 1 < len(words) and _is(words[j], "<n") and words[j + 1] in ("m", "mps"):
        j += 2  # "three 150 m legs"
    return words[j] if j < len(words) and words[j] in COUNT_NOUNS | {"circles", "orbits", "loops", "spirals"} else ""


def _fits_unit(roles: list[str], unit: str) -> bool:
    allowed = UNIT_ROLES.get(unit)
    return allowed is None or any(r in allowed for r in roles)


Z_CUES = CUES["depth"] | CUES["alt"] | CUES["radius"] | CUES["spacing"] | CUES["extent"] | {"deep", "altitude"}


def _cued(words: list[str], pos: int, end: int, breaks: list[str] | None = None) -> bool:
    """Whether a number has a role word right before or after it ("at a depth of 40 m", "5 m deep");
    not one that ends the phrase of the number before a break ("at 25 m depth: 200 m north")."""
    after = words[end + 1] if end + 1 < len(words) else ""
    j = pos - 1
    while j >= 0 and words[j] in FILLER:
        j -= 1
    before = j >= 0 and words[j] in CUE_ROLES and words[j] not in POST_CUES and not (
        breaks and breaks[pos] and j > 0 and (words[j - 1] in ("m", "mps") or _is(words[j - 1], "<n")))
    return after in Z_CUES or after in ("of", "the") or before


def _distance_follows(words: list[str], end: int, norm: Normalized) -> bool:
    j = end + 1
    while j < len(words) and words[j] in ("for", "of", "over", "a", "about"):
        j += 1
    return j < len(words) and _is(words[j], "<n") and norm.units[int(words[j][2:-1])] == "m"


def _has_distance(seg: Segment, norm: Normalized) -> bool:
    return any(norm.units[v.index] == "m" and not _cued(norm.words, v.pos, v.end, norm.breaks) for v in seg.values)


def _z_for_next(seg: Segment, norm: Normalized, head_pos: int) -> list[Value]:
    """The depth or altitude at the end of a leg's segment that the command after it is said with:
    "go west 150 m and at 12 m depth circle …", "goes east 40 m and, at the bommie, 2 m off the
    bottom, it spirals …" — after an "and" that follows the leg's own numbers, with nothing but its
    cue words, a subject or a place between it and the next command's head. Taken out of ``seg``."""
    if len(seg.values) < 2:
        return []
    last = seg.values[-1]
    words = norm.words
    _cue_roles(norm, seg.values)
    if last.role not in ("depth", "alt") or norm.units[last.index] != "m":
        return []
    between = words[seg.values[-2].end + 1:last.pos]
    # ("… at 1.2 m/s, and then, keeping 3 m above the seabed, circle …": the circle's, after "then")
    told_next = bool({"then", "keeping", "holding"} & set(between))
    if not ({"and"} | HOLD_VERBS) & set(between) or (not told_next and (
            seg.values[-2].role in ("depth", "alt", "speed") or norm.units[seg.values[-2].index] == "mps")):
        return []  # "at 1.2 m/s and 25 m depth circle …": the leg's attributes, said together
    after = set(words[last.end + 1:head_pos])
    if not after <= Z_CUES | FILLER | SUBJECTS | {"bottom", "seabed", "seafloor", "off", "above", "m"}:
        return []
    return [seg.values.pop()]


def _is_leg(seg: Segment, norm: Normalized) -> bool:
    """A headless segment that already says a leg: a compass point or a bearing, and a number."""
    bearing = seg.compass or any(norm.units[v.index] == "deg" for v in seg.values) or (
        set(seg.words) & {"heading", "bearing", "course", "azimuth"} and seg.values) or _bare_bearing(seg, norm) or (
        _on_bearing(seg, norm))
    return bool(bearing)


def _on_bearing(seg: Segment, norm: Normalized) -> bool:
    """ "150 m on 110": a number without a unit after "on", beside a distance, is the leg's bearing."""
    return _core_move(seg, norm) and any(
        not norm.units[v.index] and 0 <= norm.numbers[v.index] < 360 and v.pos > 0 and _bearing_after(norm.words, v.pos)
        for v in seg.values)


def _bearing_after(words: list[str], pos: int) -> bool:
    """Whether the unitless number at ``pos`` is a bearing by the word before it: "150 m on 110", and "150 m
    at 072" right after a length."""
    return words[pos - 1] == "on" or (words[pos - 1] == "at" and pos > 2 and words[pos - 2] == "m"
                                      and _is(words[pos - 3], "<n"))


def _has_bearing(seg: Segment, norm: Normalized) -> bool:
    """Whether a headless segment already has its bearing ("bearing 020" names the number after it,
    so a segment holding only the word has none yet)."""
    return bool(seg.compass) or _bare_bearing(seg, norm) or _on_bearing(seg, norm) or any(
        norm.units[v.index] == "deg" or _bearing_cued(norm.words, v.pos) for v in seg.values)


def _bearing_cued(words: list[str], pos: int) -> bool:
    j = pos - 1
    while j >= 0 and words[j] in ("of", "a", "the", "to", "is", "on", "at"):
        j -= 1
    return j >= 0 and words[j] in CUES["bear"]


def _bare_bearing(seg: Segment, norm: Normalized) -> bool:
    """ "060 for 120 m", "/ 045 300m /": a number without a unit, a bearing's size, just before a distance."""
    vals, words = seg.values, norm.words
    return any(not norm.units[a.index] and 0 <= norm.numbers[a.index] < 360 and norm.units[b.index] == "m"
               and all(words[j] in ("for", "over", "a", "about", "of") for j in range(a.end + 1, b.pos))
               for a, b in zip(vals, vals[1:]))


def _core_move(seg: Segment, norm: Normalized) -> bool:
    return any(norm.units[v.index] == "m" for v in seg.values)


def _cue_roles(norm: Normalized, values: list[Value]) -> None:
    """Give each number the role its nearby cue words say (see the module doc). Cues are looked for
    within the sentence only: "depth 6 ; bearing 060" gives 6 no bearing."""
    words = norm.words
    breaks = norm.breaks or [""] * len(words)

    def sentence_break(j: int) -> bool:  # a full stop, a line or a separator before word j
        return j < len(breaks) and breaks[j] == ";"

    pre: dict[int, tuple[int, list[str]]] = {}
    post: dict[int, tuple[int, list[str]]] = {}
    for n, v in enumerate(values):
        # a cue before the number, across filler: "at a depth of 5", "radius 10", "spacing: 20"
        j = v.pos - 1
        while j >= 0 and not sentence_break(j + 1) and words[j] in FILLER:
            j -= 1
        # (not one that ends another number's phrase before a pause: "a rectangle at 3 m altitude: 400 m east, …")
        told_before = j >= 2 and words[j - 1] in ("m", "mps", "deg") and _is(words[j - 2], "<n") and any(
            breaks[k] for k in range(j + 1, v.pos + 1))
        if j >= 0 and not sentence_break(j + 1) and words[j] in CUE_ROLES and (n == 0 or j > values[n - 1].end) and (
                words[j] not in POST_CUES) and not told_before and not (j > 0 and words[j - 1] == "same"):
            pre[n] = (j, CUE_ROLES[words[j]])  # (not "the same distance on 290": a value named, not this one)
        # a cue right after it: "5 m depth", "20 m apart", "3 m off the bottom", "10 m radius"
        j = v.end + 1
        while (j + 1 < len(words) and words[j] in ("of", "the", "in", "from", "above", "below", "line", "lane", "track")
               and words[j + 1] in CUE_ROLES and not sentence_break(j) and not sentence_break(j + 1)):
            j += 1
        if (j < len(words) and not sentence_break(j) and words[j] in CUE_ROLES
                and (n + 1 >= len(values) or j < values[n + 1].pos)
                # "… 300, speed 1.2 m/s", "depth 6: heading 000 400 yd": a cue after a pause that leads
                # straight into the next number is that number's
                # (the words, not the segment's values: the next number may be in the next segment)
                and not (breaks[j] and j + 1 < len(words) and _is(words[j + 1], "<n"))
                and not (n + 1 < len(values) and values[n + 1].pos == j + 2
                         and set(CUE_ROLES[words[j]]) & set(CUE_ROLES.get(words[j + 1], ())))):
            # … but in "spacing 10 m total extent 60 m" "total" goes with the cue after it, to 60
            post[n] = (j, CUE_ROLES[words[j]])
    claimed: set[int] = set()  # cue words already given to the number before them
    for n, v in enumerate(values):
        unit = norm.units[v.index]
        fits = UNIT_ROLES.get(unit)
        own_post, own_pre = post.get(n), pre.get(n)
        if own_pre and own_pre[0] in claimed:
            own_pre = None
        # a cue word between this number and the next belongs to the next unless the next has a
        # cue of its own (or a unit that says its role): "radius 10 m depth 5 m", "10 m radius 2 times"
        if own_post and n + 1 < len(values) and pre.get(n + 1) and pre[n + 1][0] == own_post[0]:
            nxt = values[n + 1]
            # (a depth cue before a unitless number whose own cue after it leads into the one after
            # it is that number's: "hdg 180 800m dpt 9 spd 1.5")
            nxt_has_other = ((n + 1) in post and not (
                not norm.units[nxt.index] and unit and set(own_post[1]) <= {"depth", "alt"} and n + 2 < len(values)
                and pre.get(n + 2)
                and pre[n + 2][0] == post[n + 1][0])) or norm.units[nxt.index] in ("mps", "deg")
            fits_next = _fits_unit(own_post[1], norm.units[nxt.index])
            # "20 m apart for a 100 m": the cue touches this number and not the next; "radius 10 m
            # depth 5 m": this number has its own cue before it, so the one between is the next's
            gap_after_this = own_post[0] - v.end - 1
            gap_before_next = nxt.pos - own_post[0] - 1
            # "at 10 m depth, 250 m on bearing 210": a break between the cue and the next number ends it
            # (and "at three meters altitude two hundred meters per side": a number said after "at" keeps a cue that
            # touches both)
            closer_to_this = gap_after_this < gap_before_next or (
                gap_after_this == gap_before_next and v.pos > 0 and words[v.pos - 1] == "at") or any(
                breaks[k] for k in range(own_post[0] + 1, min(nxt.pos + 1, len(breaks))))
            # … and "spaced 35 m across a 175 m block": a number with a cue of its own before it (not
            # the last number's, as in "10 m radius 1 times") leaves a different cue after it to the next
            own_cue = own_pre and not (own_pre[0] > 0 and (
                words[own_pre[0] - 1] in ("m", "mps", "deg") or _is(words[own_pre[0] - 1], "<n")))
            if fits_next and (not closer_to_this or (own_cue and own_pre and _fits_unit(own_pre[1], unit)
                                                     and not set(own_pre[1]) & set(own_post[1]))) and (
                    not nxt_has_other or (own_pre and _fits_unit(own_pre[1], unit)) or not _fits_unit(own_post[1], unit)):
                own_post = None
        choices: list[str] = []
        cue_word = ""
        for cue in (own_post, own_pre):
            if cue:
                found = [r for r in cue[1] if fits is None or r in fits]
                if found and not cue_word:
                    cue_word = words[cue[0]]
                choices += found
        if unit == "mps":
            choices = ["speed"]
        elif unit == "deg":
            choices = ["bear"]
        number = norm.numbers[v.index]
        if not unit and (not own_post or words[own_post[0]] in ("bearings", "headings", "courses", "radii")) and (
                number == int(number) and 1 < number <= 20) and not (
                v.end + 1 < len(breaks) and breaks[v.end + 1]) and _skip_adjectives(
                words, v.end + 1) in COUNT_NOUNS - {"leg", "run", "pass", "transit"}:
            choices = []  # "ripple out with four concentric orbits", "on each of five bearings": a count
        if not unit and not own_post and number == int(number) and 0 < number <= 50 and not (
                v.end + 1 < len(breaks) and breaks[v.end + 1]) and _skip_adjectives(words, v.end + 1) in (
                TURN_WORDS - COUNT_NOUNS - {"circles", "orbits", "loops", "spirals"}):
            choices = ["turns"]  # "spiral out in four clockwise turns": its turns, whatever is before it
        if own_post and choices and choices[0] in own_post[1]:
            claimed.add(own_post[0])
        if choices:
            v.role, v.cue = choices[0], cue_word
        elif not unit and _count_noun(words, v.end + 1) and not sentence_break(v.end + 1):
            v.role, v.cue = "count", _count_noun(words, v.end + 1)  # "6 legs", "3 clockwise circles"; not "…on 350. Run"
        elif not unit and v.pos > 0 and words[v.pos - 1] in ("all", "both") and number == int(number) and number < 20:
            v.role, v.cue = "count", "all"  # "…, once each, all three counter-clockwise"
    for v in values:
        # "start at <p> at 5 m, go north …", "east for 150 m at 12 m, then …": right after a position
        # or a leg's distance, where the vehicle is, its depth ("circle twice at 10 m" keeps its
        # radius, "once at 20 m, once at 40 m" are radii)
        # (the words, not this segment's values: "at 12 m" may be a segment of its own)
        after = v.pos >= 2 and _is(words[v.pos - 2], "<p") or (
            v.pos >= 3 and words[v.pos - 2] == "m" and _is(words[v.pos - 3], "<n")
            and any(_is(w, "<w") for w in words[max(0, v.pos - 6):v.pos - 3]))
        if not v.role and after and _bare_at_length(norm, v.index):
            v.role, v.cue = "depth", "at"
    # a list shares its cue: "bearings 000, 060 and 120", "radii 10, 20 and 30 m"
    for a, b in zip(values, values[1:]):
        joined = all(words[j] in ("and", "or", "then") for j in range(a.end + 1, b.pos))
        if joined and not any(sentence_break(j) for j in range(a.end + 1, b.pos + 1)):
            # the unit may be said with the first only: "at 15 m radius then 30 then 45"
            if a.role and not b.role and norm.units[b.index] in (norm.units[a.index], ""):
                b.role, b.cue = a.role, a.cue


BARE_AT_GUESS = "'at' a length with no depth or altitude word: a depth assumed"


def _bare_at_length(norm: Normalized, k: int) -> bool:
    """Number ``k`` is said "at <n> m" and nothing more before a comma or the sentence's end
    ("… at 5 m, go north …", "for 150 m at 12 m, then …"): a depth, by the only reading that
    a length said so has (a recogniser drops the "depth" after it; so do hurried operators)."""
    words, breaks = norm.words, norm.breaks or [""] * len(norm.words)
    try:
        pos = words.index(f"<n{k}>")
    except ValueError:
        return False
    end = pos + 1  # its unit
    return (norm.units[k] == "m" and pos > 0 and words[pos - 1] == "at" and end < len(words) and words[end] == "m"
            and (end + 1 >= len(words) or bool(breaks[end + 1])))


def _kind(seg: Segment, prev: Cmd | None, norm: Normalized) -> str | None:
    if seg.head:
        if seg.head == "Tr" and seg.compass and not seg.sides:
            return "Mv"  # "track north 100 m": a leg
        if seg.head == "Tr" and not seg.sides and _has_bearing(seg, norm) and _has_distance(seg, norm) and not any(
                v.role in ("spacing", "extent") for v in seg.values):
            return "Mv"  # "First transect 1.5 km on 100 at 3 knots": a leg
        if seg.head == "Az" and (seg.compass or any(norm.units[v.index] == "deg" for v in seg.values)):
            return "Mv"
        return seg.head
    if seg.compass or any(norm.units[v.index] == "deg" or v.role == "bear" for v in seg.values):
        return "Mv"
    if seg.dirs and prev is not None and prev.kind in ("Cr", "Sp"):
        return prev.kind
    if any(v.role == "turns" and (v.cue in TURN_WORDS or _counts_turns(norm.words, v.end)) for v in seg.values) and any(
            norm.units[v.index] == "m" for v in seg.values) and not (prev is not None and prev.kind in ("Cr", "Sp")):
        seg.kind_guess = "no command word: a circle assumed from its turns and radius"
        return "Cr"  # "… north 300 m, then one turn at a 15 m radius clockwise": turns and a radius make a circle
    vals = [v for v in seg.values if v.role != "count"]
    for v in vals:  # "500 m on 045": a bare bearing after "on", beside a distance
        if (not v.role and not norm.units[v.index] and 0 <= norm.numbers[v.index] < 360 and v.pos > 0
                and _bearing_after(norm.words, v.pos) and (any(norm.units[x.index] == "m" for x in vals) or any(
                    a == SAME_VALUE and b in ("distance", "length") for a, b in zip(seg.words, seg.words[1:])))):
            # (or beside "the same distance": "then come back the same distance on 290")
            v.role = "bear"
            return "Mv"
    if (len(vals) >= 2 and not vals[0].role and not norm.units[vals[0].index] and (
            norm.units[vals[1].index] == "m" or norm.words[vals[0].end + 1:vals[1].pos] == ["for"])
            and 0 <= norm.numbers[vals[0].index] < 360 and not seg.dirs and not seg.sides
            and not {"at", "with"} & set(norm.words[vals[0].end + 1:vals[1].pos])):  # not "one at 20 m"
        vals[0].role = "bear"  # "/ 072 60m alt5 /", "060 for 120 m": a leg, bearing then distance
        return "Mv"
    roles = {v.role for v in seg.values if v.role}
    if not seg.verb and "radius" in roles and roles <= {"radius", "turns", "depth", "alt"} and not (
            prev is not None and prev.kind in ("Cr", "Sp")):  # (after a circle: that circle again, as the caller reads it)
        seg.kind_guess = "no command word: a circle assumed from its radius"
        return "Cr"  # "3. Radius 15 m" under "rings (all cw, one lap each)"
    if seg.verb and not roles - {"depth", "alt"} and roles:
        return "Az"
    if seg.verb:
        return "Mv"
    return None


def _assign(kind: str, seg: Segment, norm: Normalized) -> tuple[list[Cmd], set[int]]:
    """Values of one segment to one command, or several when a role is given as a list; and the
    numbers it placed (a number it could give no role is left for the caller to refuse)."""
    by_role: dict[str, list[float]] = {}
    doubts: list[str] = []
    free = []
    for v in seg.values:
        if v.role == "count":
            continue
        if v.role == "dist" and kind in ("Cr", "Sp") and norm.units[v.index] == "m":
            v.role = "radius"  # "spiral outwards clockwise, five turns, out to 50 m"
        if v.role and v.role in ROLES_OF[kind]:
            by_role.setdefault(v.role, []).append(v.index)
        elif v.role in ("depth", "alt") and kind in ROLES_OF:
            by_role.setdefault(v.role, []).append(v.index)
        else:
            free.append(v)
    free_metres = any(norm.units[v.index] == "m" for v in free)
    for v in free:
        unit = norm.units[v.index]
        value = norm.numbers[v.index]
        role = None
        if kind == "Mv":
            if unit in ("", "deg") and "bear" not in by_role and not seg.compass and 0 <= value < 360 and unit != "m":
                if any(norm.units[x.index] == "m" for x in seg.values if x is not v) or unit == "deg":
                    role = "bear"
            if role is None and (unit == "m" or (unit == "" and not free_metres)):
                role = "dist"  # a bare number is a distance only where no distance in metres was said
        elif kind in ("Cr", "Sp"):
            if unit == "" and value == int(value) and 0 < value <= 50 and "turns" not in by_role and (
                    "radius" in by_role or any(norm.units[x.index] == "m" for x in seg.values if x is not v)):
                role = "turns"
            elif unit == "m" or (unit == "" and not free_metres):
                role = "radius"
        elif kind == "Tr":
            if unit in ("", "m"):
                role = "?tr"
        elif kind == "Az":
            if unit in ("", "m"):
                role = "depth"
                if not (seg.head_word in DESCENDING or "down" in seg.words) or unit == "":
                    doubts.append(f"{value:g} m read as a depth")
        if role is None:
            continue
        if role != "?tr" and unit == "" and kind != "Az":
            doubts.append(f"{value:g} has no unit; read as the {role}")
        by_role.setdefault(role, []).append(v.index)
    # survey lines: of two numbers said without a role, the smaller is the spacing (spacing <= extent)
    if "?tr" in by_role:
        free_tr = by_role.pop("?tr")
        missing = [r for r in ("spacing", "extent") if r not in by_role]
        if len(free_tr) >= 2 and len(missing) == 2:
            a, b = sorted(free_tr[:2], key=lambda k: norm.numbers[k])
            by_role["spacing"], by_role["extent"] = [a], [b]
            doubts.append("spacing and extent told apart by size")
        elif missing:
            by_role[missing[0]] = free_tr[:1]
            doubts.append(f"{norm.numbers[free_tr[0]]:g} m read as the {missing[0]}")
    for ks in by_role.values():
        ks.sort(key=lambda k: next(v.pos for v in seg.values if v.index == k))
    # "three circles of 10, 20 and 30 m": a count of commands, not of turns
    # ("loops r12 r24 r36 ccw x3 each": each one's turns)
    counted = [v for v in seg.values if v.index in by_role.get("turns", ())
               and (v.cue in ("", "circles", "loops", "orbits", "spirals", "rings") or (
                   v.cue == "times" and len(by_role.get("turns", ())) == 1))  # "loop it four times, radii of 6, 12, 18, 24 m"
               and " ".join(norm.words[v.end + 1:v.end + 3]) not in ("times each", "times apiece")]
    if kind in ("Cr", "Sp") and counted and len(by_role.get("radius", [])) == norm.numbers[counted[0].index] > 1:
        by_role["turns"].remove(counted[0].index)
        if not by_role["turns"]:
            del by_role["turns"]
    circles = [v for v in seg.values if v.role == "count" and v.cue in ("circles", "loops", "orbits", "laps")]
    if kind == "Cr" and circles and "turns" not in by_role and len(by_role.get("radius", [])) == 1 and len(
            seg.dirs) <= 1:
        by_role["turns"] = [circles[0].index]  # "two anticlockwise circles of 12 m radius": one circle, twice
    count = max([len(v) for v in by_role.values()] + [len(seg.compass) or 1, len(seg.dirs) if kind in ("Cr", "Sp") else 1])
    cmds = []
    for n in range(count):
        c = Cmd(kind=kind, doubts=list(doubts))
        for role, ks in by_role.items():
            k = ks[n] if len(ks) == count else ks[0] if len(ks) == 1 else ks[n] if n < len(ks) else None
            if k is not None and role in LENGTH_ROLES and not norm.units[k]:
                c.unitless.append(f"{norm.numbers[k]:g} has no unit; read as the {role}")
            if k is not None:
                c.sources[role] = k
            if len(ks) == count:
                c.values[role] = norm.numbers[ks[n]]
            elif len(ks) == 1 and role in ("depth", "alt") and n > 0:
                pass  # "four orbits of 10, 25, 40 and 55 m, 2 m off the seabed": the first goes there, the rest hold it
            elif len(ks) == 1:
                c.values[role] = norm.numbers[ks[0]]
            elif n < len(ks):
                c.values[role] = norm.numbers[ks[n]]
                c.doubts.append(f"{role} list and command count differ")
        if seg.compass:
            c.compass = seg.compass[min(n, len(seg.compass) - 1)]
        if seg.sides:
            c.side = seg.sides[-1]
        if seg.dirs:
            c.direction = seg.dirs[min(n, len(seg.dirs) - 1)]
        c.distributive = _distributive_word(seg.words)
        c.surfacing = kind == "Az" and seg.head_word == "surface"
        c.said = set(c.values)
        cmds.append(c)
    placed = {k for ks in by_role.values() for k in ks} | {v.index for v in seg.values if v.role == "count"}
    return cmds, placed


def read(norm: Normalized) -> Reading:
    """The rule-based reading of a normalised text; TranslationError when it finds no mission."""
    try:
        return _read(norm)
    except ValidationError as exc:  # a command the language's models refuse (say, a NaN)
        raise TranslationError(f"no valid command: {exc.errors()[0]['msg']}") from None


END_WORDS = {"end", "ends", "ending", "finish", "finishes", "finishing", "recover", "recovers", "recovery",
             "terminate", "terminates", "pickup", "pick", "home", "return", "returns", "back", "recovered", "recovering",
             "finished", "ended", "terminated", "collected", "retrieved", "retrieve"}


def _words_before(norm: Normalized, position: int, n: int) -> list[str]:
    at = norm.words.index(f"<p{position}>")
    return norm.words[max(0, at - n):at]


def _ends_at(norm: Normalized, position: int) -> bool:
    """Whether the words just before position ``position`` say the mission ends there."""
    before = [w for w in _words_before(norm, position, 3) if w not in (
        "at", "to", "the", "up", "on", "position", "point", "is", "will", "be")]  # (and "the end point is <p>")
    return bool(before) and before[-1] in END_WORDS


def _starts_at(norm: Normalized, position: int) -> bool:
    """Whether the words just before position ``position`` say the mission starts there."""
    return bool({"start", "starts", "launch", "launches", "begin", "begins", "deploy"} & set(_words_before(norm, position, 5)))


def _read(norm: Normalized) -> Reading:
    segs, positions = _segments(norm)
    if not positions:
        raise TranslationError("no start position")
    if len(positions) == 1 and _ends_at(norm, positions[0]):
        # "launched from the survey launch once it reaches the estuary … recover at <p>": where it
        # ends is said, where it starts is not
        raise NoStartError("no start position: the only position given is where the mission ends")
    # "recovered at <p>, after she has run … from where we put her in, which is <p>": the end said
    # first, and the other position not said to be an end, is the start
    swapped = len(positions) >= 2 and _ends_at(norm, positions[0]) and (_starts_at(norm, positions[-1]) or (
        len(positions) == 2 and not _ends_at(norm, positions[-1])))
    if swapped:
        # "… We'll recover at <p>. Start is the dock at <p>, of course.": the words say which end is
        # which; taken as they say, and said to be so
        positions = [positions[-1], *positions[1:-1], positions[0]]
    # what is said before the start position is the story around the mission ("we need two
    # identical spiral searches for the lost mooring"): read as context, and said to be so
    context = [seg for seg in segs if seg.before_start]
    segs = [seg for seg in segs if not seg.before_start]
    segs = _done_before(segs)
    told = _told_before(context, segs, norm)
    named = [seg.head for seg in context if seg.head in ("Cr", "Sp", "Tr") and not seg.values]
    first = segs[0] if segs else None
    if len(named) == 1 and first is not None and not (first.head or first.verb or first.compass) and first.values:
        _cue_roles(norm, first.values)
        roles = {v.role for v in first.values}
        if roles <= set(ROLES_OF[named[0]]) and roles & {"turns", "radius", "spacing", "extent"}:
            first.head = named[0]  # "Please spiral out over the rock at <p>: start there, 2 m off the seabed, 4 turns …"
    cmds: list[Cmd] = []
    used: set[int] = {k for seg in context + segs for k in seg.ignored}
    pending: list[Segment] = []  # attribute-only segments waiting for the command they belong to
    shape: dict[str, float] = {}  # what a shape said before its legs gives them ("a 200 m square at 1 m/s")
    shape_legs = shape_n = shape_all = 0
    shape_sides: list[float] = []  # "a rectangle 200 m by 80 m": its sides' lengths, in turn
    last_new: list[Cmd] = []  # the commands the last segment made
    read_to = 0  # segments before this one were read with the one before them (a set of rings)
    for s_i, seg in enumerate(segs):
        if s_i < read_to:
            continue
        _cue_roles(norm, seg.values)
        prev = cmds[-1] if cmds else None
        nxt = segs[s_i + 1] if s_i + 1 < len(segs) else None
        if (seg.repeat and nxt is not None and seg.words[-1:] in (["further"], ["farther"], ["another"]) and nxt.compass
                and not (nxt.head or nxt.verb or nxt.repeat) and nxt.sentence == seg.sentence and all(
                    norm.words[v.pos + 2:v.pos + 3] in (["further"], ["farther"]) for v in nxt.values)):
            # "the same spiral again, centred 100 m further | east", "… and once more another | 50 m further east"
            seg.compass += nxt.compass
            seg.values += nxt.values
            read_to = s_i + 2
            nxt = segs[s_i + 2] if s_i + 2 < len(segs) else None
        rings = _ring_set(segs, s_i, pending, norm)
        if rings is not None:
            new, read_to, placed = rings
            used |= placed
            pending, shape, shape_legs = [], {}, 0
            cmds.extend(new)
            last_new = new
            continue
        there = _goes_there(seg, segs[:s_i], context, norm)
        if there is not None:
            # "the bommie sits 120 m south-south-east of the launch spot …, so please send it there
            # first": the leg to the place described; "the second buoy lies 400 m due north of the
            # first, and there I'd like the same again": that leg, then what is done there
            value, slot = there
            value.role = "dist"
            used.add(value.index)
            if seg.head is None and not seg.repeat and not _has_distance(seg, norm):
                seg.values.insert(0, value)
                seg.compass.append(slot)
                seg.verb = True
                seg.kind_guess = PLACE_NOTE  # (a note on the leg it makes: where the words put it)
            else:
                leg = Cmd(kind="Mv", values={"dist": norm.numbers[value.index]}, compass=slot, doubts=[PLACE_NOTE],
                          sentence=seg.sentence, said={"dist"})
                cmds.append(leg)
                prev = leg
        elif (prev is not None and prev.kind == "Mv" and last_new == [prev] and s_i > 0 and not segs[s_i - 1].verb
              and _names_there(seg) and not prev.values.keys() & {"depth", "alt"} and seg.values
              and all(v.role in ("depth", "alt", "speed") and v.role not in prev.values for v in seg.values)
              and not (seg.head or seg.compass or seg.repeat)):
            # "the first buoy is 600 m due east: she should go there at 7 m depth and …": that leg's
            _merge(prev, seg, norm)
            used.update(v.index for v in seg.values)
            continue
        if (seg.compass and not (seg.head or seg.verb or seg.values or seg.dirs or seg.sides) and nxt is not None
                and not nxt.compass and _has_bearing(nxt, norm) and _has_distance(nxt, norm)
                and not (s_i > 0 and segs[s_i - 1].compass and segs[s_i - 1].sentence == seg.sentence)):
            # "the swell is from the north-west, so … head 315 for 400 m": why, not where (but not the
            # last of a shape's points: "a 70 m square: north, east, south, west. … cut across on 045 for 99 m")
            continue
        if (seg.compass and not (seg.head or seg.values or seg.dirs or seg.sides) and seg.words[:1] in (
                ["before"], ["until"], ["when"]) and any(later.compass == seg.compass for later in segs[s_i + 1:])):
            continue  # "Before it sets off west, bring it up to 4 m; then … go west 200 m": the leg said later
        if (seg.compass and not (seg.head or seg.values or seg.dirs or seg.sides) and not seg.strong_after
                and nxt is not None and nxt.verb and not nxt.head and not nxt.compass and not _has_bearing(nxt, norm)
                and _has_distance(nxt, norm)):
            nxt.compass = seg.compass  # "turn east and run 180 m": one leg
            continue
        if seg.head == "Az" and not seg.values and nxt is None and not _participle(seg) and (
                "up" in seg.words or (seg.head_word == "surface" and seg.words[-2:] == ["surface", "at"])):
            continue  # "… and bring her up at <end>", "surface at <end>": the recovery, not a depth change
        if seg.repeat and seg.head is None and seg.values and not seg.strong_after and nxt is not None and (
                nxt.verb or nxt.compass) and nxt.head is None:
            seg.repeat = False  # "then again, at 1.5 m/s but at 3 m depth, head northwest 500 m": as before
        if seg.repeat and seg.head is None and prev is not None and seg.values and (
                (prev.kind != "Mv" and any(norm.units[v.index] == "m" and v.role not in ("depth", "alt")
                                           and " ".join(norm.words[v.pos + 2:v.pos + 3]) not in GROWING
                                           for v in seg.values))
                or (seg.verb and (seg.compass or _has_bearing(seg, norm)) and _has_distance(seg, norm))
                or (not seg.strong_before and all(v.role in ("speed", "depth", "alt") for v in seg.values))):
            # "then the same again: another 150 m on 060 …" says what it repeats; "… the same 1200 m,
            # again at 2 m/s but at 5 m depth" is the leg's own speed and depth
            seg.repeat = False
        if seg.repeat and seg.head in ("Cr", "Sp") and seg.dirs and any(
                v.role == "radius" or (norm.units[v.index] == "m" and v.role not in ("depth", "alt"))
                for v in seg.values) and any(v.role == "turns" for v in seg.values):
            seg.repeat = False  # "fly the same three rings as on T-112: clockwise, once each, 12, 24 and 36 m": all said
        if seg.repeat and seg.words == ["again"] and not seg.strong_before and prev is not None and not seg.values:
            continue  # "…, and finally 1.5 km on 280 at 3 knots again": that value again, not the leg
        if seg.repeat and prev is not None:
            cmds += _repeat(seg, cmds, norm, used)
            continue
        if seg.head in ("Cr", "Sp", "Tr") and prev is not None and prev.kind == seg.head and seg.values and (
                _describes_last(seg, prev, norm)):
            _merge(prev, seg, norm)  # "circle it twice. The circle should be 40 m in diameter": what it lacked
            used.update(v.index for v in seg.values)
            continue
        if (seg.head in ("Cr", "Sp", "Tr") and not (seg.values or seg.dirs or seg.sides or seg.repeat)
                and any(later.head == seg.head for later in segs[s_i + 1:])):
            continue  # "the students voted for a proper lawnmower, so …": the lawnmower is said, with its values, later
        if (seg.head in ("Cr", "Sp", "Tr") and not (seg.values or seg.dirs or seg.sides or seg.repeat or seg.compass)
                and prev is not None and prev.kind == seg.head):
            continue  # "…, and, wherever the lawnmower finishes, orbit …": the one just said
        if seg.head in ("Cr", "Sp", "Tr") and prev is not None and not pending and _remark(seg, segs, norm):
            # "…, which is why we prefer a spiral to straight lines here", "the wave focusing there has
            # scoured a ring around the head": a pattern named in a remark is not flown; said so
            prev.doubts.append(REMARK_NOTE)
            continue
        if _select(seg, cmds, norm, used):
            continue
        if prev is not None and _z_for_run(seg, cmds, norm, used) and not seg.values:
            continue
        if (len(last_new) > 1 and last_new[-1] is prev and not (seg.head or seg.verb or seg.compass or seg.strong_before)
                and seg.values and all(norm.units[v.index] == "mps" for v in seg.values) and len(seg.values) == 1):
            for c in last_new:  # "80 m on bearings 0, 72, 144, 216 and 288, in that order, at 1.3 m/s": every leg's
                c.values["speed"] = norm.numbers[seg.values[0].index]
                c.sources["speed"] = seg.values[0].index
            used.add(seg.values[0].index)
            continue
        if seg.head == "Poly":
            if seg.compass or any(v.role == "bear" for v in seg.values) or _on_bearing(seg, norm):
                seg.head = "Mv"  # "a hexagon of 100 m sides on headings 0, 60, …": the legs themselves
            else:
                shape = {}
                # "both of the first two legs at 0.8 m/s: …": the shape's values for that many legs only
                shape_n = next((int(norm.numbers[v.index]) for v in seg.values if v.role == "count"
                                and "first" in seg.words), 0)
                # "all three straight legs in this plan run at 1.5 m/s": every leg, whatever comes between
                shape_all = next((int(norm.numbers[v.index]) for v in seg.values if v.role == "count"
                                  and set(seg.words) & {"all", "every", "each"}), 0)
                if not shape_all and not shape_n and set(seg.words) & {"all", "every"} and seg.head_word in (
                        "legs", "sides"):
                    shape_all = len(norm.words)  # "All straight legs at 1.3 m/s.": every leg the text says
                lengths = [v for v in seg.values if norm.units[v.index] in ("m", "") and v.role in ("", "dist")]
                shape_sides = [norm.numbers[v.index] for v in lengths] if len(lengths) == 2 and "by" in norm.words[
                    lengths[0].pos + 1:lengths[1].pos] else []
                # "At 1.4 m/s and 6 m off the bottom, fly a box of 90 m sides: west, north, …": the shape's
                for v in [v for p in pending for v in p.values] + seg.values:
                    if shape_sides and v in lengths:
                        used.add(v.index)
                        continue
                    role = v.role or ("dist" if norm.units[v.index] in ("m", "") else "")
                    if role in ("extent", "radius"):
                        role = "dist"  # "all four legs are 250 m long": a length of a shape's legs is their distance
                    if role in ROLES_OF["Mv"]:
                        shape[role] = norm.numbers[v.index]
                        used.add(v.index)
                pending = []
                continue
        if (seg.head == "Az" and seg.values and not seg.compass and not seg.strong_before and not seg.leads
                and _participle(seg) and prev is not None and prev.kind == "Mv"
                and not prev.values.keys() & {"depth", "alt"} and (set(seg.words) & {"on", "during", "along", "as", "while"} or (
                    "for" in seg.words and set(norm.words[seg.start:seg.stop + 1]) & {
                        "transit", "leg", "way", "run", "passage"}))):
            # "run her on 315 for 500 m, descending to 40 m on that leg", "…, going down to 18 m as she goes",
            # "… north 800 m, climbing to 10 m depth for the transit": the leg's depth
            for v in seg.values:
                v.role = v.role if v.role in ("depth", "alt") else "depth"
                prev.values[v.role] = norm.numbers[v.index]
                prev.said.add(v.role)
                used.add(v.index)
            continue
        if seg.head == "Az" and seg.values and not seg.compass and not seg.strong_after and nxt is not None and (
                seg.leads or _participle(seg)) and (nxt.compass or nxt.verb or nxt.head in ("Tr", "Cr", "Sp")) and (
                nxt.head in (None, "Tr", "Cr", "Sp")):
            # "going down to 10 m on the way, the vehicle runs north 300 m": the depth of that leg
            for v in seg.values:
                v.role = v.role if v.role in ("depth", "alt") else "depth"
                used.add(v.index)
            pending.append(seg)
            continue
        run = _trailing_run(cmds, lambda c, kind=prev.kind: c.kind == kind) if prev is not None else []
        roles = {v.role for v in seg.values}
        if (prev is not None and len(run) >= 2 and roles and not (seg.head or seg.verb or seg.compass or seg.sides)
                and set(seg.words) & {"each", "apiece", "all"}
                and all(r in ROLES_OF[prev.kind] and not any(r in c.said for c in run) for r in roles)
                and all(d == prev.direction for d in seg.dirs)):
            # "circ r10 ccw, r20 ccw, r30 ccw (1 turn ea)": what none of the run said, each of them does
            for c in run:
                for v in seg.values:
                    c.values[v.role] = norm.numbers[v.index]
                    c.said.add(v.role)
            used.update(v.index for v in seg.values)
            continue
        if (prev is not None and prev.kind == "Mv" and seg.verb and not (seg.head or seg.compass or seg.repeat)
                and seg.values and not _has_bearing(seg, norm) and not _has_distance(seg, norm)
                and set(seg.words) & {"every", "each", "all"}
                and set(norm.words[seg.start:seg.stop]) & {"leg", "legs", "side", "sides"}
                and all(v.role in ("speed", "depth", "alt") for v in [v for p in pending for v in p.values] + seg.values)):
            # "… then north 80 m to close it. Keep it 2 m off the bottom and run every leg at 1.5 m/s": the legs'
            run = _trailing_run(cmds, lambda c: c.kind == "Mv")
            for v in [v for p in pending for v in p.values] + seg.values:
                used.add(v.index)
                if v.role == "speed":
                    for c in run:
                        c.values["speed"] = norm.numbers[v.index]
                        c.said.add("speed")
                elif not any(c.values.keys() & {"depth", "alt"} for c in run):
                    run[0].values[v.role] = norm.numbers[v.index]
                    run[0].said.add(v.role)
            pending = []
            continue
        kind = _kind(seg, prev, norm)
        before = segs[s_i - 1] if s_i > 0 else None
        if (kind == "Tr" and not seg.sides and before is not None and before.sides and not before.head
                and before.sentence == seg.sentence and not before.strong_after):
            seg.sides = before.sides  # "… and the block is extended to the right of the baseline by a | lawnmower …"
        if (kind == "Mv" and seg.head is None and not seg.verb and not seg.compass and not _has_distance(seg, norm)
                and not seg.strong_after and nxt is not None and nxt.verb and nxt.head is None
                and not _has_bearing(nxt, norm) and _has_distance(nxt, norm)):
            pending.append(seg)  # "on course 160, 6 m above the seabed, it should run 300 m": that leg's
            used.update(v.index for v in seg.values)
            continue
        like: Cmd | None = None  # the command an elliptical one repeats, but for what it says
        if kind is None and _respectively(seg, last_new, norm):
            # "on bearings 20, 110, 200 and 290, with legs of 300, 450, 300 and 450 m respectively"
            for c, v in zip(last_new, seg.values):
                role = _listed_z(seg) or v.role or ("dist" if c.kind == "Mv" else "radius")
                c.values[role] = norm.numbers[v.index]
                c.said.add(role)
                used.add(v.index)
            continue
        if (kind is None and prev is not None and prev.kind in ("Cr", "Sp") and "radius" not in prev.values
                and len(seg.values) == 1 and norm.units[seg.values[0].index] == "m"
                and seg.values[0].role in ("", "radius") and not (seg.head or seg.verb or seg.compass)):
            # "Circles, all clockwise, one turn each: | a. 10 m | b. 20 m": the first line is the circle's radius
            prev.values["radius"] = norm.numbers[seg.values[0].index]
            prev.sources["radius"] = seg.values[0].index
            prev.said.add("radius")
            used.add(seg.values[0].index)
            continue
        if kind is None:
            roles = {v.role for v in seg.values}
            attrs_only = (seg.values or seg.dirs or seg.sides) and not seg.compass
            nxt = segs[s_i + 1] if s_i + 1 < len(segs) else None
            z_only = bool(roles) and roles <= {"depth", "alt"} and not seg.dirs and not seg.sides
            if z_only and seg.strong_before and set(seg.words) & HOLD_VERBS and nxt is not None and (
                    nxt.head or nxt.verb or nxt.compass) and seg.words[-1:] != ["and"]:
                # "keep it 5 yards off the bottom, go 1200 yards …": a command of its own; but "keep
                # 2 m off the bottom and run south 400 m" joins the two into one command
                kind = "Az"
            elif attrs_only:
                if (seg.strong_before or (set(seg.words) & HOLD_VERBS and seg.words[-1:] == ["and"])) and (
                        nxt is not None and not seg.strong_after) and (
                        nxt.head or nxt.verb or nxt.compass):
                    pending.append(seg)
                    for v in seg.values:
                        used.add(v.index)
                    continue
                if (prev is not None and prev.kind == "Mv" and seg.words[:1] in (["all"], ["every"], ["each"], ["both"])
                        and roles and roles <= {"speed", "depth", "alt", "count"} and "speed" in roles
                        and not (seg.dirs or seg.sides)):
                    # "… 200 m on 150. All four at 1.2 m/s and 6 m depth.": every leg of the run just said
                    run = _trailing_run(cmds, lambda c: c.kind == "Mv")
                    for v in seg.values:
                        used.add(v.index)
                        if v.role == "speed":
                            for c in run:
                                c.values.setdefault("speed", norm.numbers[v.index])
                        elif v.role in ("depth", "alt") and not {"depth", "alt"} & set(run[0].values):
                            run[0].values[v.role] = norm.numbers[v.index]
                    continue
                if z_only and prev is not None and set(seg.words) & DISTRIBUTIVE:
                    # "…; all legs 6 m above the bottom": from the first of those legs on
                    first = len(cmds) - 1
                    while first > 0 and cmds[first - 1].kind == prev.kind:
                        first -= 1
                    if not {"depth", "alt"} & set(cmds[first].values):
                        for v in seg.values:
                            cmds[first].values[v.role] = norm.numbers[v.index]
                            used.add(v.index)
                        continue
                if prev is not None and _fits(prev, seg, norm) and not (seg.strong_before and z_only):
                    _merge(prev, seg, norm)  # "move south 60 m, at 2 m altitude"; not "…; dpt 3 ;"
                    for v in seg.values:
                        used.add(v.index)
                    continue
                if z_only:
                    kind = "Az"
                elif (prev is not None and prev.kind in ("Cr", "Sp", "Mv", "Tr") and not seg.strong_before
                      and all(r in ROLES_OF[prev.kind] for r in roles if r)):
                    kind, like = prev.kind, prev  # "twice at 15 m radius and twice at 30 m": the same again
                elif (prev is not None and prev.kind in ("Cr", "Sp") and seg.strong_after and roles
                      and all(r in ROLES_OF[prev.kind] for r in roles if r)):
                    kind, like = prev.kind, prev  # "… at 8 m radius. Then once at 16 m." ends its sentence
                elif nxt is not None and (nxt.head or nxt.verb or nxt.compass):
                    pending.append(seg)
                    for v in seg.values:
                        used.add(v.index)
                    continue
                elif prev is not None and prev.kind in ("Cr", "Sp", "Mv", "Tr"):
                    kind, like = prev.kind, prev  # "circle at 10 m, then at 20 m": the same command again
                else:
                    continue
            else:
                continue
        for p in pending:
            seg.values = p.values + seg.values
            seg.dirs = p.dirs + seg.dirs
            seg.sides = p.sides + seg.sides
            seg.words = p.words + seg.words
        pending = []
        new, placed = _assign(kind, seg, norm)
        used |= placed
        said_words = norm.words[seg.start:seg.stop]
        first_of = next((b for a, b in zip(said_words, said_words[1:])
                         if a == "first" and b in ("leg", "thing", "side", "one", "transit")), "")
        for c in new if kind == "Az" and first_of else ():
            # "…, the first one descending to 20 m depth and the rest holding it"
            c.first_leg = "one" if first_of in ("thing", "one") else "leg"
        for c in new:
            c.sentence = seg.sentence
        if len(new) == 1 and prev is not None and prev.kind == kind:
            _z_to_run_start(new[0], seg, cmds, norm)
        elif len(new) == 1 and prev is not None:
            _z_for_both(new[0], prev, seg, norm)
        for c in new if seg.kind_guess else ():
            c.doubts.append(seg.kind_guess)
        for c in new if seg.moved_before else ():
            c.doubts.append(ORDER_NOTE)
        _same_values(seg, new, cmds, context, norm)
        _retrace(seg, new, cmds)
        for c in new if like is not None else ():
            c.direction = c.direction or like.direction
            c.side = c.side or like.side
            c.compass = c.compass if c.compass or "bear" in c.values else like.compass
            for role in ("turns", "bear"):
                if role in like.values and role not in c.values and not (role == "bear" and c.compass):
                    c.values[role] = like.values[role]
        if (kind == "Mv" and prev is not None and prev.kind == "Mv" and prev.compass is None
                and "bear" not in prev.values and all(c.compass or "bear" in c.values for c in new)):
            # "6 legs, 50 m each at 1.2 m/s, headings 000/060/…": the legs said before their bearings
            cmds.pop()
            for c in new:
                for role, value in prev.values.items():
                    c.values.setdefault(role, value)
                    c.said.add(role)
        if kind != "Mv" and not (shape_all and shape_legs < shape_all):
            shape, shape_legs, shape_sides = {}, 0, []
        for c in new if kind == "Mv" and shape and shape_legs >= 2 and len(new) == 1 and seg.compass else ():
            # "Square, 300 m sides, N-E-S-W, at 20 m depth": said after the last side's point, the shape's
            z_said = [v for v in seg.values if v.role in ("depth", "alt") and any(
                norm.breaks[k] for k in range(seg.start + 1, v.pos + 1))]
            first_leg = cmds[-shape_legs] if shape_legs <= len(cmds) else None
            if len(z_said) == 1 and first_leg is not None and first_leg.kind == "Mv" and not {"depth", "alt"} & set(
                    first_leg.values) and all(c2.kind == "Mv" for c2 in cmds[-shape_legs:]):
                role = z_said[0].role
                first_leg.values[role] = c.values.pop(role)
        for c in new if kind == "Mv" and not (shape_n and shape_legs >= shape_n) else ():
            if shape_sides and "dist" not in c.values:
                c.values["dist"] = shape_sides[shape_legs % 2]  # the long side, the short side, in turn
                c.said.add("dist")
            for role, value in shape.items():
                if role in ("depth", "alt"):
                    if shape_legs == 0 and "depth" not in c.values and "alt" not in c.values:
                        c.values[role] = value  # a depth for the whole shape applies from its first leg
                else:
                    c.values.setdefault(role, value)
                c.said.add(role)
            shape_legs += 1
        if _after_each_leg(seg, new, cmds, norm):
            last_new = new
            continue
        cmds.extend(new)
        last_new = new
    for p in pending:  # attributes said last with nothing after them: the last command's
        if cmds and _fits(cmds[-1], p, norm):
            _merge(cmds[-1], p, norm)
    _first_leg_depths(cmds)
    _relative_depths(cmds, norm)
    _distribute(cmds)
    said_before: dict[str, list[float]] = {}
    for seg in context:
        _cue_roles(norm, seg.values)
        for v in seg.values:
            used.add(v.index)
            if v.role:
                said_before.setdefault(v.role, []).append(norm.numbers[v.index])
    for c in cmds:
        if c.sentence in told:
            c.doubts.append("said before the start position")
    for c in cmds:  # "… 100 m between lines and 400 m of extent. Start at …": a value said with the story
        for role in REQUIRED.get(c.kind, ()):
            if role not in c.values and said_before.get(role):
                c.values[role] = said_before[role].pop(0)
                c.doubts.append(f"its {role} was said before the start position")
    reading = _build(cmds, positions, norm, used)
    if any(seg.values or seg.head or seg.compass for seg in context):
        reading.doubts[0] = "words before the start position were read as context, not as commands"
        reading.notes.add(0)  # the model reads no context better: not a guess that it should settle
    if swapped:
        reading.doubts[0] = "; ".join(filter(None, [reading.doubts.get(0, ""), SWAPPED_NOTE]))
        # told before the end position, which is said first, the commands are all "before the start": a note
        reading.notes |= {i for i, why in reading.doubts.items() if why == "said before the start position"} | {0}
    return reading


def _ring_set(segs: list[Segment], s_i: int, pending: list[Segment], norm: Normalized) -> (
        tuple[list[Cmd], int, set[int]] | None):
    """Rings said as a set from segment ``s_i`` on ("three rings with radii of 10, 20 and 30 m, the
    first two clockwise, the last one anticlockwise, one lap each", and a sentence after it that
    only describes them): a circle each, the segment after them and the numbers used; None where
    they are not such a set (see ``ripples.py``)."""
    first = segs[s_i]
    if first.head != "Cr" or first.compass or first.sides:
        return None
    if any(v.role not in ("depth", "alt") for p in pending for v in p.values) or any(p.dirs or p.sides for p in pending):
        return None
    stop = s_i + 1
    sentence_start = stop
    while stop < len(segs):
        s = segs[stop]
        if s.sentence != segs[stop - 1].sentence:
            lead = norm.words[s.start:s.start + 3]
            if s.sentence != segs[stop - 1].sentence + 1 or not set(lead) & RING_SET_LEADS:
                break
            sentence_start = stop
        if (s.positions_seen != first.positions_seen or s.compass or s.sides or s.head not in (None, "Cr")
                or s.retrace or s.repeat or (s.verb and s.head is None and (s.strong_before or s.sentence != first.sentence
                                                                 or _has_bearing(s, norm)))):
            stop = sentence_start if s.sentence != first.sentence else stop
            break
        stop += 1
        if stop == len(segs) or segs[stop].sentence != s.sentence:
            sentence_start = stop
    # "… and at 10 m depth do one lap each on radii of …": said before the rings, of the first; "it
    # should fly two | rings around the pile": how many
    said_before = [(v.role, norm.numbers[v.index], v.index) for p in pending for v in p.values]
    for v in (v for v in first.values if v.pos < first.start):
        if v.role in ("depth", "alt") or not norm.units[v.index]:
            said_before.append((v.role if v.role in ("depth", "alt") else "count", norm.numbers[v.index], v.index))
    got = read_rings(norm, first.start, segs[stop - 1].stop, said_before)
    if got is None:
        return None
    rings, used = got
    new = [Cmd(kind="Cr", values=dict(r.values), direction=r.direction, said=set(r.values),
               sources=dict(r.sources), sentence=first.sentence, doubts=list(r.doubts)) for r in rings]
    return new, stop, used


# how a sentence that goes on describing a set of rings starts: "All three rings at 6 m depth.",
# "The inner two get one lap each …", "Each ring one turn, clockwise …"
RING_SET_LEADS = {"all", "each", "every", "both", "the", "inner", "outer", "first", "last"}


SWAPPED_NOTE = "the start position is said after the end position: each taken as the words say"


PARTICIPLES = {"going", "diving", "descending", "dropping", "rising", "climbing", "ascending", "sinking", "coming",
               "getting", "settling", "way"}  # "… on the way", "going down to 10 m"


def _done_before(segs: list[Segment]) -> list[Segment]:
    """"… every side at 1.2 m/s. Before the box pattern, though, it has to descend to 30 m": a
    sentence that says what comes before a pattern already told is moved to before it."""
    out = list(segs)
    for seg in segs:
        w = seg.words
        if len(w) < 3 or w[0] != "before" or w[1] not in ("the", "that", "this"):
            continue
        at = out.index(seg)
        target = next((k for k, s in enumerate(out[:at]) if w[2] in s.words and (
            w[2] in POLYGONS or (KIND_OF_HEAD.get(w[2]) == s.head and s.head is not None))), None)
        if target is None:
            continue  # "before the lawnmower, …" with the lawnmower told after: as said
        moved = [s for s in out[at:] if s.sentence == seg.sentence]
        for s in moved:
            s.moved_before = True
        out = [s for s in out if s not in moved]
        out[target:target] = moved
    k = 0
    while k + 1 < len(out):
        seg, nxt = out[k], out[k + 1]
        if _before_that_tail(seg.words) and nxt.sentence == seg.sentence and nxt.head is not None:
            # "she'll go south-west 800 m at 2 knots, but before that leg she should | dive to 8 m"
            nxt.moved_before = True
            out[k], out[k + 1] = nxt, seg
            k += 1
        k += 1
    return out


_BEFORE_TAIL = {"she", "he", "it", "the", "vehicle", "auv", "should", "must", "will", "has", "have", "to", "needs",
                "need", "we", "want", "her", "would", "like", "can", "please", "you", "first"}


def _before_that_tail(words: list[str]) -> bool:
    """Whether a segment ends "…, but before that leg she should" (what follows is done before it)."""
    at = next((k for k in range(len(words) - 2, -1, -1) if words[k] == "before"), None)
    if at is None or words[at + 1] not in ("that", "this", "the") or at + 2 >= len(words):
        return False
    noun = words[at + 2]
    return noun in ("leg", "transit", "run", "one", "move") and all(w in _BEFORE_TAIL for w in words[at + 3:])


PLACE_NOTE = "a leg to the place the text describes ('… lies 400 m north of the first, and there …')"


def _names_there(seg: Segment) -> bool:
    """Whether a segment sends the vehicle "there" ("send it there first", "and there I'd like …")."""
    at = seg.words.index("there") if "there" in seg.words else -1
    return at >= 0 and not (at > 0 and seg.words[at - 1] in ("from", "here"))  # (not "from there")


def _goes_there(seg: Segment, before: list[Segment], context: list[Segment],
                norm: Normalized) -> tuple[Value, str] | None:
    """The place a segment that goes "there" goes to: a length and a compass point said of a place
    ("… sits 120 m SSE of the launch spot"), in it or in the last segment before it that described
    one, none taken yet; None when the segment says its own way or no place was described."""
    if not _names_there(seg) or seg.compass or _has_bearing(seg, norm) or seg.retrace:
        return None
    if seg.head is None and not seg.repeat and _has_distance(seg, norm):
        return None
    for cand in [seg, *reversed(before), *reversed(context)]:
        if cand.places:
            return cand.places.pop(0)
        if cand is not seg and (cand.compass or cand.head or cand.repeat):
            return None  # a leg or a pattern said since: "there" is where that ends
    return None


REMARK_NOTE = "a pattern named in a remark after it ('… which is why we prefer a spiral to straight lines') was not read"


def _remark(seg: Segment, segs: list[Segment], norm: Normalized) -> bool:
    """Whether a segment is part of a sentence that names patterns and says nothing of them — no
    value, direction, side, compass point, repeat or verb of going — and has a word of a remark."""
    sentence = [s for s in segs if s.sentence == seg.sentence]
    return not any(s.values or s.dirs or s.sides or s.compass or s.repeat or s.verb or s.places for s in sentence) and bool(
        REMARK_WORDS & {w for s in sentence for w in norm.words[s.start:s.stop]})


def _participle(seg: Segment) -> bool:
    return bool(set(seg.words) & PARTICIPLES)


def _respectively(seg: Segment, made: list[Cmd], norm: Normalized) -> bool:
    """Whether an attribute-only list gives one value to each of the commands the segment before
    made, in order: as many values, of one unit, a length they all lack or have only by sharing."""
    if len(made) < 2 or len(seg.values) != len(made) or seg.compass or seg.dirs:
        return False
    units = {norm.units[v.index] for v in seg.values}
    if units != {"m"} or len({c.kind for c in made}) != 1:
        return False
    role = "dist" if made[0].kind == "Mv" else "radius" if made[0].kind in ("Cr", "Sp") else ""
    z_role = _listed_z(seg)
    if z_role and "respectively" in seg.words and not any(c.values.keys() & {"depth", "alt"} for c in made):
        return True  # "three circles … with radii of 20, 40 and 60 m, at depths of 10, 8 and 6 m respectively"
    return bool(role) and ("respectively" in seg.words or all(role not in c.values for c in made)) and all(
        v.role in ("", role) for v in seg.values)


def _listed_z(seg: Segment) -> str:
    """"depth" or "alt" where a list of values is said to be depths or altitudes, else ""."""
    return "depth" if "depths" in seg.words else "alt" if {"altitudes", "heights"} & set(seg.words) else ""


def _told_before(context: list[Segment], segs: list[Segment], norm: Normalized) -> set[int]:
    """Commands described in the story before the start position and named after it: "the
    contractor wants rings at 15, 30 and 45 m radius … The AUV starts at <p> … then fly the rings"
    takes the rings' values; a text that says only the start and end after its description ("the
    polygon follows bearings 20, 110 … with legs of 300, 450 … m. The vehicle starts at <p> and
    ends at <p>") is that description. Both change ``segs`` and ``context`` in place; returned: the sentences of
    the segments taken from the story (their commands are marked as such)."""
    def described(i: int) -> list[Segment]:  # a head and the attribute-only segments after it
        out = [context[i]]
        for seg in context[i + 1:]:
            if seg.head or seg.verb or seg.compass or seg.repeat or seg.sentence != context[i].sentence:
                break
            out.append(seg)
        return out

    taken: set[int] = set()
    for seg in segs:
        if seg.head in ("Cr", "Sp", "Tr") and not seg.values and not seg.repeat:
            i = next((i for i in range(len(context) - 1, -1, -1) if context[i].head == seg.head and (
                context[i].values or context[i + 1:i + 2] and context[i + 1].values)), None)
            if i is None:
                continue
            for part in described(i):
                seg.values += part.values
                seg.dirs += part.dirs
                seg.sides += part.sides
                seg.words += part.words
                part.values, part.dirs, part.sides = [], [], []
            seg.sentence = -1 - i  # its own sentence number: the story's
            taken.add(seg.sentence)
    for seg in context:
        _cue_roles(norm, seg.values)
    # "Pentagon, all legs 60 m at 0.8 m/s, 2 m off the bottom: 1. Start … 2. Bearing 000 …": a shape
    # named before the start whose legs, after it, say only their bearings
    shape_at = next((i for i, seg in enumerate(context) if seg.head == "Poly" and seg.values), None)
    for seg in segs if shape_at is not None else ():
        _cue_roles(norm, seg.values)
    legs = [seg for seg in segs if seg.compass or any(v.role == "bear" for v in seg.values)]
    if shape_at is not None and legs and (not any(_has_distance(seg, norm) for seg in segs if seg.head != "Poly") or not any(
            norm.units[v.index] == "m" and v.role not in ("depth", "alt") for v in context[shape_at].values)):
        # ("Reef outline (all legs at 1.2 m/s) | 1. Start … | 2. N 140 m …": what the legs share)
        parts = described(shape_at)
        for part in parts:
            part.before_start = False
            context.remove(part)
            taken.add(part.sentence)
        segs[:0] = parts
    if not any(seg.head or seg.verb or seg.compass or seg.values for seg in segs) and any(
            (seg.head or seg.compass or any(v.role == "bear" for v in seg.values)) and seg.values for seg in context):
        for seg in context:
            seg.before_start = False
            taken.add(seg.sentence)
        segs[:0] = [seg for seg in context]
        context.clear()
    return taken


def _z_in_force(cmds: list[Cmd]) -> tuple[str, float]:
    """The depth or altitude the vehicle holds after these commands (it starts at the surface)."""
    for c in reversed(cmds):
        for role in ("depth", "alt"):
            if role in c.values:
                return role, c.values[role]
    return "depth", 0.0


def _fits(cmd: Cmd, seg: Segment, norm: Normalized) -> bool:
    """Whether an attribute-only segment can complete ``cmd`` (it has no such values yet)."""
    for v in seg.values:
        role = v.role or ("turns" if cmd.kind in ("Cr", "Sp") and not norm.units[v.index] else "")
        if not role or role not in ROLES_OF[cmd.kind]:
            return False
        if role in cmd.said and not (set(seg.words) & DISTRIBUTIVE):
            return False
    if seg.dirs and (cmd.kind not in ("Cr", "Sp") or (cmd.direction and not set(seg.words) & DISTRIBUTIVE)):
        return False
    if seg.sides and cmd.kind != "Tr":
        return False
    return True


def _describes_last(seg: Segment, prev: Cmd, norm: Normalized) -> bool:
    """Whether a segment headed "the circle …" only says what the command of that kind just before
    it lacked: its head word after "the", no direction of its own, and roles that command has not."""
    at = seg.words.index(seg.head_word) if seg.head_word in seg.words else -1
    if at < 1 or seg.words[at - 1] != "the" or seg.dirs or seg.sides:
        return False
    _cue_roles(norm, seg.values)
    roles = [v.role or ("radius" if norm.units[v.index] == "m" and seg.head in ("Cr", "Sp") else "") for v in seg.values]
    return all(r and r in ROLES_OF[prev.kind] and r not in prev.values for r in roles)


# words after a depth or altitude that make it relative to the one held: "3 m shallower than that"
DEEPER, SHALLOWER = {"deeper", "lower"}, {"shallower", "higher"}
RELATIVE_NOTE = "a depth said as a change from the one held before"  # a note (nothing guessed), as REPEAT_NOTE


def _same_values(seg: Segment, new: list[Cmd], cmds: list[Cmd], context: list[Segment], norm: Normalized) -> None:
    """Values said by reference to ones said before: "at the same speed" (or "at that speed", the last
    speed said, in the story before the start too), "at half that speed", "at the same depth as the
    first leg", "again at the first altitude"."""
    first_z = any(a in ("first", "original", "initial", "earlier") and b in ("depth", "altitude")
                  for a, b in zip(seg.words, seg.words[1:]))
    if SAME_VALUE not in seg.words and not first_z:
        return
    if "speed" in seg.words:
        fast = next((c.values["speed"] for c in reversed(cmds) if "speed" in c.values), None)
        if fast is None:
            said = [norm.numbers[v.index] for part in context for v in part.values if norm.units[v.index] == "mps"]
            fast = said[-1] if said else None
        if fast is not None:
            factor = 0.5 if "halved" in seg.words else 2.0 if "doubled" in seg.words else 1.0
            for c in new:
                if "speed" not in c.said:
                    c.values["speed"] = round(fast * factor, 6)
    if {"heading", "bearing", "course", "direction"} & set(seg.words):
        # "then continue on the same heading for another 120 m": the last leg's
        last = next((c for c in reversed(cmds) if c.kind == "Mv"), None)
        bearing = None if last is None else last.bearing()
        for c in new if bearing is not None else ():
            if c.kind == "Mv" and c.compass is None and "bear" not in c.values:
                c.values["bear"] = bearing
                c.doubts.append(SAME_HEADING_NOTE)
    said_same = [k for k, w in enumerate(seg.words) if w == SAME_VALUE]
    if any(seg.words[k + 1:k + 2] == ["direction"] for k in said_same):
        # "… one lap of a wider ring of 30 m radius, same direction": the turn direction of the last one
        turning = next((c.direction for c in reversed(cmds) if c.kind in ("Cr", "Sp") and c.direction), None)
        for c in new:
            if c.kind in ("Cr", "Sp") and c.direction is None:
                c.direction = turning
    if any(seg.words[k + 1:k + 2] in (["radius"], ["size"], ["diameter"]) for k in said_same):
        # "Come up to 10 m and orbit cw twice again at the same radius": the last ring's
        radius = next((c.values["radius"] for c in reversed(cmds) if c.kind in ("Cr", "Sp") and "radius" in c.values),
                      None)
        for c in new if radius is not None else ():
            if c.kind in ("Cr", "Sp") and "radius" not in c.values:
                c.values["radius"] = radius
    track_words = {w for k in said_same for w in seg.words[k + 1:k + 5]} & {"spacing", "extent", "side"}
    earlier = [c for c in cmds if c.kind == "Tr"]
    for c in new if track_words and earlier else ():
        # "… lawnmower to the left with the same spacing and extent as the first block"
        giver = earlier[0] if "first" in seg.words else earlier[-1]
        for role in ("spacing", "extent"):
            if c.kind == "Tr" and role not in c.values and role in giver.values:
                c.values[role] = giver.values[role]
        if c.kind == "Tr" and c.side is None and "side" in track_words:
            c.side = giver.side  # "… a finer lawnmower on the same side"
    z_word = next((w for k in said_same for w in seg.words[k + 1:k + 4] if w in ("depth", "altitude")), None)
    if z_word is not None and "first" not in seg.words:
        # "… come back the way it went, at the same speed and depth": the last one said
        role = "depth" if z_word == "depth" else "alt"
        said = next((c.values[role] for c in reversed(cmds) if role in c.values), None)
        for c in new if said is not None else ():
            if not c.values.keys() & {"depth", "alt"}:
                c.values[role] = said
    if ("depth" in seg.words or "altitude" in seg.words) and ("first" in seg.words or first_z):
        first = next((c for c in cmds if c.values.keys() & {"depth", "alt"}), None)
        for c in new if first is not None else ():
            role = "depth" if "depth" in first.values else "alt"
            if not c.values.keys() & {"depth", "alt"}:
                c.values[role] = first.values[role]  # "… at the same depth as the first leg"


EACH_LEG_NOTE = "one after every leg, as said ('at the end of each leg')"


def _after_each_leg(seg: Segment, new: list[Cmd], cmds: list[Cmd], norm: Normalized) -> bool:
    """"…, and at the end of each leg orbit the well there once", "orbiting once clockwise at the end
    of every leg": a copy of the pattern after each leg of the run just said. True where done."""
    words = norm.words[max(0, seg.start - 6):seg.stop]  # (said before the pattern's head word, too)
    # "each leg", "every side", "after each of the three legs"
    each = any(w in ("each", "every") and set(words[k + 1:k + 5]) & {"leg", "legs", "side", "sides"}
               for k, w in enumerate(words))
    if not (each and len(new) == 1 and new[0].kind in ("Cr", "Sp") and ("end" in words or "after" in words)):
        return False
    run = _trailing_run(cmds, lambda c: c.kind == "Mv")
    if len(run) < 2:
        return False
    start = len(cmds) - len(run)
    rebuilt = cmds[:start]
    for leg in run:
        copy = Cmd(kind=new[0].kind, values=dict(new[0].values), direction=new[0].direction,
                   doubts=[*new[0].doubts, EACH_LEG_NOTE], sentence=new[0].sentence, said=set(new[0].said))
        rebuilt += [leg, copy]
    cmds[:] = rebuilt
    return True


RETRACE_WORDS = {"reciprocal", "retracing", "retrace", "retraces", "retraced"}
RETRACE_NOTE = "the leg before, flown back ('the way it went', 'on the reciprocal')"


def _retrace(seg: Segment, new: list[Cmd], cmds: list[Cmd]) -> None:
    """"Then come back the way it went", "come back on the reciprocal for the same 600 yards", "come
    back east the same distance": the last leg's bearing turned round and its distance, where the
    leg says neither."""
    last = next((c for c in reversed(cmds) if c.kind == "Mv"), None)
    if last is None:
        return
    bearing = last.bearing()
    same_length = SAME_VALUE in seg.words and {"distance", "length", "way"} & set(seg.words)
    for c in new:
        if c.kind != "Mv" or not (seg.retrace or same_length):
            continue
        if seg.retrace and c.compass is None and "bear" not in c.values and bearing is not None:
            c.values["bear"] = (bearing + 180) % 360
            c.doubts.append(RETRACE_NOTE)
        if "dist" not in c.values and "dist" in last.values:
            c.values["dist"] = last.values["dist"]
            if RETRACE_NOTE not in c.doubts:
                c.doubts.append(RETRACE_NOTE)


def _first_leg_depths(cmds: list[Cmd]) -> None:
    """A depth said of "the first leg" is that leg's, not a change of its own: "six legs of 150 m …,
    the first one descending to 20 m depth and the rest holding it" (after the legs), "run the first
    leg at 15 m depth; the rest simply hold that depth. The three legs are …" (before them)."""
    for i in range(len(cmds) - 1, -1, -1):
        c = cmds[i]
        if c.kind != "Az" or not c.first_leg:
            continue
        run = _trailing_run(cmds[:i], lambda x: x.kind == "Mv")
        # ("the first thing after the start is a descent to 12 m" names no leg: only "the first leg" does)
        leg = run[0] if len(run) >= 2 and run[0].sentence == c.sentence else (
            cmds[i + 1] if i + 1 < len(cmds) and cmds[i + 1].kind == "Mv" and c.first_leg == "leg" else None)
        if leg is None or {"depth", "alt"} & set(leg.values):
            continue
        for role in ("depth", "alt"):
            if role in c.values:
                leg.values[role] = c.values[role]  # (not "said" of it: the others hold it, not share it)
        del cmds[i]


def _relative_depths(cmds: list[Cmd], norm: Normalized) -> None:
    """A depth said as a change ("go east 400 m, 2 m deeper", "then 10 m shallower, orbit …", "north
    400 m 3 m shallower than that") is the depth held before the command, changed by it."""
    for i, c in enumerate(cmds):
        for role in ("depth", "alt"):
            k = c.sources.get(role)
            if k is None or role not in c.values:
                continue
            at = next((j for j, w in enumerate(norm.words) if w == f"<n{k}>"), -1)
            after = norm.words[at + 2] if at >= 0 and at + 2 < len(norm.words) and norm.words[at + 1] == "m" else ""
            if after not in DEEPER | SHALLOWER:
                continue
            mode, held = _z_in_force(cmds[:i])
            change = c.values.pop(role) * (1 if after in DEEPER else -1)
            c.values[mode] = held + change if mode == "depth" else held - change
            c.doubts.append(RELATIVE_NOTE)


def _merge(cmd: Cmd, seg: Segment, norm: Normalized) -> None:
    for v in seg.values:
        role = v.role or "turns"
        cmd.values[role] = norm.numbers[v.index]
        cmd.sources[role] = v.index
        cmd.said.add(role)
    if seg.dirs:
        cmd.direction = seg.dirs[-1]
    if seg.sides:
        cmd.side = seg.sides[-1]
    if set(seg.words) & DISTRIBUTIVE:
        cmd.distributive = _distributive_word(seg.words)


def _distributive_word(words: list[str]) -> str:
    # "one turn each" shares only the turns (the list's own business), not a depth said beside it
    return "both" if "both" in words else next((w for i, w in enumerate(words) if w in DISTRIBUTIVE and not (
        w in ("each", "apiece") and i > 0 and words[i - 1] in TURN_WORDS)), "")


def _distribute(cmds: list[Cmd]) -> None:
    """Required values missing in a run of commands of one kind come from the run ("north, east and
    south 100 m"); optional ones only where a distributive word says so ("both at 0.8 m/s")."""
    i = 0
    while i < len(cmds):
        j = i
        while j + 1 < len(cmds) and cmds[j + 1].kind == cmds[i].kind:
            j += 1
        run = cmds[i:j + 1]
        shared = any(c.distributive for c in run)
        for role in ROLES_OF.get(cmds[i].kind, ()):
            givers = [c for c in run if role in c.said and role in c.values]
            if not givers:
                continue
            for n, c in enumerate(run):
                if role in c.values:
                    continue
                # "both legs": the two said with it, the giver and the one before (or, said with the first, after)
                sharing = [g for g in givers if g.distributive and not (
                    g.distributive == "both" and n - run.index(g) not in ((0, 1) if run.index(g) == 0 else (0, -1)))]
                if role == "bear" and c.compass:
                    continue  # a leg said by its compass point has its direction
                if role in REQUIRED.get(c.kind, ()) or (shared and sharing) or (
                        shared and role not in ("depth", "alt", "speed")):
                    later = [g for g in run[n + 1:] if role in g.said and role in g.values]
                    c.values[role] = (later[0] if later else givers[-1]).values[role]
        if shared:
            dirs = [c.direction for c in run if c.direction]
            sides = [c.side for c in run if c.side]
            for c in run:
                c.direction = c.direction or (dirs[-1] if dirs else None)
                c.side = c.side or (sides[-1] if sides else None)
        i = j + 1


def _z(values: dict[str, float]) -> dict:
    if "depth" in values:
        return {"z_mode": "d", "z_m": values["depth"]}
    if "alt" in values:
        return {"z_mode": "a", "z_m": values["alt"]}
    return {}


# words that pick commands out of the run just said: "the first two …, the last …", "the other two",
# "both long legs …, the short ones …", "the inner ring …"
ORDINALS = {"first": 0, "sec": 1, "second": 1, "third": 2, "fourth": 3, "fifth": 4, "sixth": 5}
SELECTORS = set(ORDINALS) | {"last", "other", "others", "rest", "remaining", "long", "longer", "short", "shorter",
                             "inner", "outer", "whole", "middle"}
EVERY_ONE = ("all", "whole", "each", "every", "everything")


def _trailing_run(cmds: list[Cmd], belongs: Callable[[Cmd], bool]) -> list[Cmd]:
    """The commands at the end of ``cmds`` that all belong to the run, in order."""
    run: list[Cmd] = []
    for c in reversed(cmds):
        if not belongs(c):
            break
        run.insert(0, c)
    return run


def _z_for_run(seg: Segment, cmds: list[Cmd], norm: Normalized, used: set[int]) -> bool:
    """A depth said in a clause of its own after the run of commands it belongs to, as the run's,
    from the first of them on: "… then ccw at 24 m, then cw at 36 m; each of them 7 m deep", or
    three legs or more of one sentence followed by ", at 10 m depth". Taken out of ``seg``; whether
    it was. (Said inside the last command's own words, it is ``_z_to_run_start``'s.)"""
    if seg.head or seg.verb or seg.compass or seg.strong_before or seg.repeat:
        return False
    z = [v for v in seg.values if v.role in ("depth", "alt") and norm.units[v.index] == "m"]
    if len(z) != 1:
        return False
    kind = cmds[-1].kind
    run = _trailing_run(cmds, lambda c: c.kind == kind and not c.values.keys() & {"depth", "alt"})
    spread = bool(set(seg.words) & (DISTRIBUTIVE - {"them"}))
    same_sentence = [c for c in run if c.sentence == seg.sentence]
    if len(run) < 2 or not (spread or (len(z) == len(seg.values) and len(same_sentence) >= 3)):
        return False
    first = run[0] if spread else same_sentence[0]
    v = z[0]
    first.values[v.role] = norm.numbers[v.index]
    first.sources[v.role] = v.index
    used.add(v.index)
    seg.values.remove(v)
    return True


def _z_to_run_start(cmd: Cmd, seg: Segment, cmds: list[Cmd], norm: Normalized) -> None:
    """The depth said last, after a comma, in the last of a run of commands of one sentence is the
    run's, from its first ("circle cw at 12 m, then ccw at 24 m, then cw at 36 m, one turn each, 7 m
    deep"; "run 250 m on 045, 250 m on 135, 250 m on 225, 250 m on 315, at 10 m depth")."""
    role = next((r for r in ("depth", "alt") if r in cmd.values and r in cmd.sources), None)
    if role is None:
        return
    k = cmd.sources[role]
    v = next((x for x in seg.values if x.index == k), None)
    if v is None or max(x.pos for x in seg.values) != v.pos:
        return
    others = [x for x in seg.values if x is not v]
    breaks = norm.breaks or [""] * len(norm.words)
    after_comma = bool(others) and any(breaks[j] for j in range(max(x.end for x in others) + 1, v.pos + 1))
    spread = bool({"each", "all"} & set(seg.words))
    run = _trailing_run(cmds, lambda c: c.kind == cmd.kind and not c.values.keys() & {"depth", "alt"}
                        and c.sentence == seg.sentence)
    if not after_comma or len(run) < (1 if spread else 2):
        return
    run[0].values[role] = cmd.values.pop(role)
    run[0].sources[role] = cmd.sources.pop(role)


def _z_for_both(cmd: Cmd, prev: Cmd, seg: Segment, norm: Normalized) -> None:
    """"It runs 600 m on 030° and then lawnmowers to the right …, both 5 m off the seabed": the depth
    said last with "both" is the two commands', from the first (the second holds it)."""
    role = next((r for r in ("depth", "alt") if r in cmd.values and r in cmd.sources), None)
    if role is None or prev.values.keys() & {"depth", "alt"} or prev.sentence != seg.sentence:
        return
    v = next((x for x in seg.values if x.index == cmd.sources[role]), None)
    if v is None or "both" not in norm.words[max(0, v.pos - 2):v.pos]:
        return
    prev.values[role] = cmd.values.pop(role)
    prev.sources[role] = cmd.sources.pop(role)


def _names_the_run(words: list[str], j: int, stop: int) -> bool:
    """Whether the words after "all"/"each" name the commands just said: "all five legs", "each leg",
    "all of them", "all the legs"."""
    k = j
    while k < stop and (words[k] in ("of", "the", "them", "these", "those") or _is(words[k], "<n")):
        k += 1
    return (k < stop and words[k] in COUNT_NOUNS | {"leg", "side", "ring", "circle", "lines"}) or (
        k > j and words[k - 1] == "them")


def _selecting(seg: Segment) -> bool:
    """Whether a segment begins with a selector ("the first two …", "both long legs …")."""
    return bool(seg.words) and (seg.words[0] in SELECTORS or (
        len(seg.words) > 1 and seg.words[0] in ("the", "both", "all") and seg.words[1] in SELECTORS))


def _select(seg: Segment, cmds: list[Cmd], norm: Normalized, used: set[int]) -> bool:
    """Give an attribute-only segment made of selectors ("the first two clockwise and the last
    counter-clockwise", "both long legs at 1.5 m/s and the short ones at 0.8 m/s", "the first two at
    10 m depth and the last two at 14 m") to the commands of the run before it that each selector
    picks. False, and nothing changed, where the segment is not of that shape."""
    said = norm.words[seg.start:seg.stop]
    # "Run the first two legs at 2 m/s and the last two at 1 m/s": a verb before the selectors says no new leg
    verb_first = len(said) > 2 and said[0] in ("run", "fly", "do") and (
        said[1] in SELECTORS or (said[1] == "the" and said[2] in SELECTORS))
    start = seg.start + verb_first
    leads = verb_first or (bool(seg.words) and seg.words[0] in SELECTORS | set(EVERY_ONE))  # "all legs being run at …": no leg
    # "…, every ring counter-clockwise", "each circle at 8 m depth": the word names the run, no new one
    # (the head word closed the segment before it, so "every" is that one's last word)
    every_before = bool(seg.head) and seg.start > 0 and norm.words[seg.start - 1] in EVERY_ONE
    names_run = _names_the_run(norm.words, seg.start, seg.stop) if every_before else (
        leads and seg.words[0] in EVERY_ONE and _names_the_run(norm.words, seg.start + 1, seg.stop))
    # "…; the three legs are flown at 1.4 m/s and 15 m depth": the run, counted
    the_run = (not leads and norm.words[seg.start:seg.start + 1] == ["the"] and seg.start + 2 < seg.stop
               and _is(norm.words[seg.start + 1], "<n") and _names_the_run(norm.words, seg.start + 1, seg.stop))
    leads = leads or the_run
    if ((seg.head not in (None, "Poly") and not names_run) or (seg.head and not _selecting(seg) and not names_run)
            or (seg.verb and not leads) or seg.compass
            or seg.repeat or not (seg.values or seg.dirs) or not cmds):
        return False
    words = norm.words
    groups: list[tuple[str, int, list[Value], list[str]]] = []  # selector, count, values, turn directions
    values = {v.pos: v for v in seg.values}
    before: list[Value] = []
    j = seg.start - 1 if every_before and names_run else start
    while j < seg.stop:
        w = words[j]
        if w in SELECTORS or (w in ("both", "all") and j + 1 < seg.stop and words[j + 1] in SELECTORS) or (
                w in EVERY_ONE and (groups or w == "everything" or _names_the_run(words, j + 1, seg.stop))) or (
                the_run and j == seg.start):
            if w in ("both", "all") and j + 1 < seg.stop and words[j + 1] in SELECTORS:
                j += 1
                w = words[j]
            count = 0
            for at in (j + 1, j - 1):  # "the first two …", "the two long sides …"
                if at in values and not norm.units[values[at].index] and not count and (
                        at == j + 1 or at == seg.start or words[at - 1] == "the"):
                    count = int(norm.numbers[values[at].index])
                    used.add(values.pop(at).index)
                    j = max(j, at)
            groups.append(("whole" if w in EVERY_ONE or w == "the" else w, count, [], []))
        elif j in values and not (j + 1 < seg.stop and words[j + 1] in SELECTORS):
            if not groups:
                before.append(values.pop(j))  # "1.2 m/s on all five legs": only "all" may take these
            else:
                groups[-1][2].append(values.pop(j))
        elif _is(w, "<w") and norm.slots[int(w[2:-1])] in ("cw", "ccw"):
            if not groups:
                return False
            groups[-1][3].append(norm.slots[int(w[2:-1])])
        j += 1
    if not groups or (len(groups) < 2 and groups[0][0] in ("other", "others", "rest", "remaining")) or (
            before and groups[0][0] != "whole"):
        return False
    groups[0][2][:0] = before
    kind = cmds[-1].kind
    run = _trailing_run(cmds, lambda c: c.kind == kind or {c.kind, kind} <= {"Cr", "Sp"})
    if "everything" in seg.words and len(groups) == 1 and groups[0][0] == "whole":
        run = list(cmds)  # "Everything is flown 1 m off the bottom": legs and circles alike
    if len(run) < 2:
        return False
    _cue_roles(norm, seg.values)
    taken: set[int] = set()
    plan: list[tuple[list[int], list[Value], list[str]]] = []
    for word, count, vals, dirs in groups:
        n = count or 1
        if word in ORDINALS:
            picked = list(range(ORDINALS[word], min(len(run), ORDINALS[word] + n)))
        elif word == "last":
            picked = list(range(max(0, len(run) - n), len(run)))
        elif word in ("other", "others", "rest", "remaining"):
            picked = [k for k in range(len(run)) if k not in taken]
        elif word == "whole":
            picked, count = list(range(len(run))), 0
        else:
            role = "dist" if kind == "Mv" else "radius"
            sizes = [c.values.get(role) for c in run]
            if None in sizes or len(set(sizes)) < 2:
                return False
            if word == "middle":  # "the inner one at 3 m, the middle one at 6 m and the outer one at 9 m"
                picked = [k for k, size in enumerate(sizes) if size not in (min(sizes), max(sizes))]  # type: ignore[type-var]
            else:
                pick = max if word in ("long", "longer", "outer") else min
                picked = [k for k, size in enumerate(sizes) if size == pick(sizes)]  # type: ignore[type-var]
        if not picked or (count and len(picked) != count):
            return False
        for v in vals:
            if not v.role and norm.units[v.index] == "mps":
                v.role = "speed"
            elif not v.role and norm.units[v.index] == "m" and plan:
                # "the first two at 3 m depth and the last at 6 m": as the selector before said it
                v.role = next((x.role for x in reversed(plan[-1][1]) if x.role in ("depth", "alt")), "")
            if v.role not in ROLES_OF[run[picked[0]].kind]:
                return False
        taken.update(picked)
        plan.append((picked, vals, dirs))
    for picked, vals, dirs in plan:
        for k in picked:
            c = run[k]
            for v in vals:
                role = v.role
                if role in ("depth", "alt") and k - 1 in picked:
                    continue  # "the first two at 10 m depth": the second holds the depth the first went to
                if role not in ROLES_OF[c.kind]:
                    continue  # "everything at 1.2 m/s": the legs' speed, not the circles'
                if role in ("depth", "alt"):
                    c.values.pop("alt" if role == "depth" else "depth", None)
                c.values[role] = norm.numbers[v.index]
                used.add(v.index)  # not "said": what a selector gave one command is not for the run to share
            if dirs and c.kind in ("Cr", "Sp"):
                c.direction = dirs[-1]
    return True


def _counts_commands(v: Value, norm: Normalized) -> bool:
    """Whether a number says how many commands: "the same two circles", "3 rings"."""
    return v.role == "count" or (not norm.units[v.index] and _count_noun(norm.words, v.end + 1) != "")


def _repeated(seg: Segment, cmds: list[Cmd], norm: Normalized) -> list[Cmd]:
    """The commands a repeat says again: "do the same spiral again" the last of that kind; "the same
    two rings" the last two; "the same box" the legs of the last shape; "go to the second reef and do
    the same there" or "head NW 120 m and do the same pattern again" the pattern flown at the last
    place, not the leg that led here; "run NE 150 m and then SE 150 m, then the same again" all that
    sentence said."""
    prev = cmds[-1]
    counts = [norm.numbers[v.index] for v in seg.values if _counts_commands(v, norm)]
    last_leg = next((c for c in reversed(cmds) if c.kind == "Mv"), None)
    if seg.head == "Poly" and last_leg is not None:
        legs = [c for c in cmds if c.sentence == last_leg.sentence and c.kind == "Mv"]
        if legs:
            return legs
    named = [("Mv" if w in ("leg", "legs", "transit", "pass") else KIND_OF_HEAD[w]) for w in seg.words
             if w in ("leg", "legs", "transit", "pass") or KIND_OF_HEAD.get(w) in ("Cr", "Sp", "Tr")]
    if len(dict.fromkeys(named)) > 1:
        # "then repeat that leg and that same orbit": the last of each, in the order said
        picked = [next((c for c in reversed(cmds) if c.kind == k), None) for k in dict.fromkeys(named)]
        if all(picked):
            return [c for c in picked if c is not None]
    rings = [c for c in cmds if c.kind in ("Cr", "Sp") and "radius" in c.values]
    sized = set(seg.words) & {"smallest", "tightest", "innermost", "inner", "largest", "biggest", "widest",
                              "outermost", "outer"}
    if sized and rings:
        # "then repeat the smallest one 10 m deeper": the ring that word picks
        pick = min if sized & {"smallest", "tightest", "innermost", "inner"} else max
        return [pick(rings, key=lambda c: c.values["radius"])]
    head = seg.head or ("Mv" if set(seg.words) & {"leg", "legs", "transit", "pass"} else None)  # "repeat the last leg"
    if head in ("Cr", "Sp") and set(seg.words) & {"ripple", "ripples", "rings", "circles", "both", "spirals"}:
        # "do the same ripple again", "repeat both circles there": the last run of rings, whole
        last = max(i for i, c in enumerate(cmds) if c.kind == head) if any(c.kind == head for c in cmds) else -1
        first = last
        while first > 0 and cmds[first - 1].kind == head:
            first -= 1
        if last >= 0 and (last > first or "both" not in seg.words):
            return cmds[first:last + 1][-2:] if "both" in seg.words else cmds[first:last + 1]
    if head is None and "pair" in seg.words and len(cmds) >= 2:
        return cmds[-2:]  # "go 100 m on 060 and then 100 m on 120; repeat that pair twice more"
    if head in ("Cr", "Sp", "Tr", "Mv", "Az"):
        of_kind = [c for c in cmds if c.kind == head]
        n = int(counts[0]) if counts and counts[0] == int(counts[0]) else 1
        if of_kind and n > 1 and len(of_kind) >= n:
            return of_kind[-n:]
        if of_kind and "first" in seg.words:
            return of_kind[:1]  # "repeat the first pass at 15 m depth"
        return of_kind[-1:] or [prev]
    if prev.kind == "Mv" and (set(seg.words) & {"there", "here"} or PLACE_NOTE in prev.doubts or (
            not seg.strong_before and set(seg.words) & REPEATED_NOUNS - {"again"} and prev.sentence == seg.sentence)):
        return [next((c for c in reversed(cmds) if c.kind != "Mv"), prev)]
    group = [c for c in cmds if c.sentence == seg.sentence] or [c for c in cmds if c.sentence == cmds[-1].sentence]
    relative = all(norm.words[v.pos + 2:v.pos + 3] in (["deeper"], ["shallower"], ["higher"], ["lower"])
                   for v in seg.values)  # "thereafter do the same again 2 m deeper": the changes the copies make
    if (relative and not seg.dirs and {"same", "again"} <= set(seg.words)
            and not {"there", "here"} & set(seg.words) and len(group) >= 2):
        # (a depth change among them is what the repeat's own change replaces: "descend to 15 m and
        # spiral out …, then the same again but 5 m deeper" is the spiral at 20 m; a side it changes says
        # it is the lawnmower: "…, run a lawnmower to the left, …, and then the same again but to the right")
        if seg.sides and any(c.kind == "Tr" for c in group):
            return [c for c in group if c.kind == "Tr"]
        return [c for c in group if c.kind != "Az"] or group
    return [prev]


def _other_way(words: list[str]) -> bool:
    """"the other way round", "in the opposite direction", "reversed": a repeat turned the other way."""
    return "opposite" in words or "reversed" in words or any(
        a == "other" and b in ("way", "direction", "side") for a, b in zip(words, words[1:]))


GROWING = ("wider", "larger", "bigger", "further")  # "repeat that 10 m wider": the radius grows by it


def _repeat(seg: Segment, cmds: list[Cmd], norm: Normalized, used: set[int]) -> list[Cmd]:
    """Copies of what a repeat says again, with what it changes: a turn direction or side ("the same
    lawnmower again but to the right"), a depth or altitude relative to the one in force ("5 m
    deeper", on the first copy), a radius ("10 m wider", "twice as wide") or any value it names."""
    originals = _repeated(seg, cmds, norm)
    step: tuple[str, float] | None = None  # a change of z each copy makes again ("each 10 m deeper than the last")
    # "then the same again 50 m further east, and once more another 50 m further east": a leg to
    # each copy's place first; "repeat that pair twice more": that many copies
    offsets = [v for v in seg.values if norm.units[v.index] == "m"
               and norm.words[v.pos + 2:v.pos + 3] in (["further"], ["farther"])]
    times = [v for v in seg.values if not norm.units[v.index] and norm.words[v.pos + 1:v.pos + 2] == ["times"]
             and norm.words[v.pos + 2:v.pos + 3] in (["more"], ["again"], ["over"])]
    grow = [v for v in seg.values if norm.units[v.index] == "m" and " ".join(norm.words[v.pos + 2:v.pos + 3]) in GROWING]
    if len(grow) >= 2 and len(originals) == 1 and "radius" in originals[0].values and not offsets:
        # "then repeat the circle 20 m wider, and once more 20 m wider again": a copy for each growth
        radius = originals[0].values["radius"]
        grown = []
        for v in grow:
            radius += norm.numbers[v.index]
            grown.append(_said_again(originals[0], seg.sentence))
            grown[-1].values["radius"] = radius
            grown[-1].said = set(grown[-1].values)
        used.update(v.index for v in seg.values)
        return grown
    if offsets and any(c.kind != "Mv" for c in originals):
        originals = [c for c in originals if c.kind != "Mv"]  # the pattern again, at the new place
    copies = [_said_again(c, seg.sentence if len(originals) > 1 else 0) for c in originals]
    z_mode, z_m = _z_in_force(cmds)
    for copy, original in zip(copies, originals):
        if seg.compass and copy.kind == "Mv" and len(copies) == 1:
            copy.compass = seg.compass[-1]  # "repeat the previous pass 8 m shallower, heading north 300 m"
            copy.values.pop("bear", None)
        if "speed" in seg.words and set(seg.words) & {"normal", "default", "standard", "usual", "nominal"}:
            copy.values.pop("speed", None)  # "the same approach leg again, at normal speed"
        if seg.dirs and copy.kind in ("Cr", "Sp"):
            copy.direction = seg.dirs[-1]
        elif copy.kind in ("Cr", "Sp") and copy.direction and _other_way(seg.words):
            copy.direction = "ccw" if copy.direction == "cw" else "cw"  # "the same spiral the other way round"
        if copy.kind == "Tr" and copy.side and not seg.sides and _other_way(seg.words):
            copy.side = "left" if copy.side == "right" else "right"
        if seg.sides and copy.kind == "Tr":
            copy.side = seg.sides[-1]
        if "doubled" in seg.words and "radius" in copy.values:
            copy.values["radius"] = original.values["radius"] * 2
    for v in seg.values:
        used.add(v.index)
        if _counts_commands(v, norm) or v in offsets or v in times:
            continue  # "the same two circles": how many, said above
        word = norm.words[v.pos + 2] if v.pos + 2 < len(norm.words) else ""
        if word in ("closer", "nearer") and set(norm.words[v.pos + 3:v.pos + 6]) & {"bottom", "seabed", "seafloor", "floor"}:
            word = "deeper"  # "repeat that spiral, 5 m closer to the bottom"
        elif word in ("closer", "nearer") and "surface" in norm.words[v.pos + 3:v.pos + 6]:
            word = "shallower"
        delta = norm.numbers[v.index]
        first = copies[0]
        if word in ("deeper", "lower", "shallower", "higher") and z_mode == "depth":
            first.values.pop("alt", None)
            step = ("depth", delta if word in ("deeper", "lower") else -delta)
            first.values["depth"] = z_m + step[1]
        elif word in ("deeper", "lower", "shallower", "higher") and z_mode == "alt":
            first.values.pop("depth", None)
            step = ("alt", -delta if word in ("deeper", "lower") else delta)
            first.values["alt"] = z_m + step[1]
        else:
            for copy, original in zip(copies, originals):
                if word in GROWING and "radius" in original.values:
                    copy.values["radius"] = original.values["radius"] + delta
                elif v.role and v.role in ROLES_OF.get(copy.kind, ()):
                    copy.values[v.role] = delta
                elif v.role in ("", "dist") and norm.units[v.index] == "m" and copy.kind in ("Cr", "Sp"):
                    copy.values["radius"] = delta  # "orbit once more at 24 m, same direction", "… five turns out to 40 m"
    z_mode, z_m = _z_in_force(cmds)
    for copy in copies:
        # a copy flown at the depth already held says none: "circle at 4 m depth, then repeat the
        # ring twice as wide" is "[Cr: …, d, 4] [Cr: …, n, n]"
        if (z_mode in copy.values and copy.values[z_mode] == z_m
                and len(copy.values.keys() & {"depth", "alt"}) == 1):
            del copy.values[z_mode]
        z_mode, z_m = _z_in_force(cmds + [copy])
        copy.said = set(copy.values)
    if not (offsets or times):
        return copies
    n = max(len(offsets), int(norm.numbers[times[0].index]) if times else 1)
    last_leg = next((c for c in reversed(cmds) if c.kind == "Mv"), None)
    out: list[Cmd] = []
    for i in range(n):
        if offsets:
            leg = Cmd(kind="Mv", values={"dist": norm.numbers[offsets[min(i, len(offsets) - 1)].index]},
                      doubts=[REPEAT_NOTE], sentence=seg.sentence)
            if seg.compass:
                leg.compass = seg.compass[min(i, len(seg.compass) - 1)]
            elif last_leg is not None and last_leg.compass is not None:
                leg.compass = last_leg.compass  # "… 100 m further": on, the way the last leg went
            elif last_leg is not None and "bear" in last_leg.values:
                leg.values["bear"] = last_leg.values["bear"]
            else:
                continue
            leg.said = set(leg.values)
            out.append(leg)
        # (the next copies at the depth the first one set; "each 10 m deeper than the last": each deeper again)
        each = step is not None and "each" in seg.words
        for copy in copies:
            if i == 0:
                out.append(copy)
                continue
            values = {k: v for k, v in copy.values.items() if k not in ("depth", "alt")}
            if each and step is not None and step[0] in copy.values:
                values[step[0]] = copy.values[step[0]] + i * step[1]
            out.append(_said_again(copy, copy.sentence, values))
    return out


def _said_again(c: Cmd, sentence: int, values: dict[str, float] | None = None) -> Cmd:
    """A copy of a command a repeat says again (with ``values`` instead of its own, where given)."""
    return Cmd(kind=c.kind, values=dict(c.values if values is None else values), compass=c.compass,
               direction=c.direction, side=c.side, doubts=[REPEAT_NOTE], sentence=sentence, said=set(c.said))


# doubts that say what the words were taken to point at, with nothing guessed
NOTES = frozenset({REPEAT_NOTE, RELATIVE_NOTE, ORDER_NOTE, SAME_HEADING_NOTE, RETRACE_NOTE, EACH_LEG_NOTE, PLACE_NOTE,
                   REMARK_NOTE})


WENT_IN = ({"went", "goes", "was", "is"}, {"in", "splashed", "deployed", "dropped", "put", "launched", "lowered"})


def _where_it_went_in(words: list[str]) -> bool:
    """"Recover where it went in", "pick it up where we splashed it": the end is the start."""
    return any(w == "where" and (set(words[k + 2:k + 4]) & WENT_IN[0] and set(words[k + 2:k + 5]) & WENT_IN[1]
                                 or set(words[k + 2:k + 3]) & {"splashed", "deployed", "dropped", "lowered"})
               for k, w in enumerate(words))


def _build(cmds: list[Cmd], positions: list[int], norm: Normalized, used: set[int]) -> Reading:
    out = []
    doubts: dict[int, str] = {}
    notes: set[int] = set()
    unitless: dict[int, str] = {}
    lat, lon = norm.coords[positions[0]]
    out.append(Start(lat_deg=lat, lon_deg=lon))
    for c in cmds:
        v = c.values
        z = _z(v)
        if "depth" in v and "alt" in v:
            raise TranslationError("one command has both a depth and an altitude")
        if c.kind == "Mv":
            if c.compass is not None and "bear" in v:
                raise TranslationError("a leg has both a compass point and a bearing")
            bearing = c.bearing()
            if bearing is None or "dist" not in v:
                raise TranslationError("a leg without its " + ("direction" if bearing is None else "distance"))
            extra = {"speed_mps": v["speed"]} if "speed" in v else {}
            cmd = Move(bearing_deg=0.0 if bearing == 360 else bearing, distance_m=v["dist"], **extra, **z)
        elif c.kind == "Tr":
            if c.side is None or "spacing" not in v or "extent" not in v:
                raise TranslationError("survey lines without their side, spacing or extent")
            cmd = Track(side=c.side, spacing_m=v["spacing"], extent_m=v["extent"], **z)
        elif c.kind == "Az":
            if not z and c.surfacing:
                z = {"z_mode": "d", "z_m": 0.0}  # "bring it up to the surface"
            if not z:
                raise TranslationError("a depth change without its depth")
            cmd = Adjust(**z)
        else:
            if "radius" not in v:
                raise TranslationError("a circle or spiral without its radius")
            if "turns" not in v:
                c.doubts.append("no number of turns said: one assumed")
            if c.direction is None:
                c.doubts.append("no turn direction said: clockwise assumed")
            cls = Circle if c.kind == "Cr" else Spiral
            cmd = cls(turns=v.get("turns", 1.0), radius_m=v["radius"], direction=c.direction or "cw", **z)
        if "depth" in c.sources and _bare_at_length(norm, c.sources["depth"]):
            c.doubts.append(BARE_AT_GUESS)
        if c.doubts:
            doubts[len(out)] = "; ".join(dict.fromkeys(c.doubts))
            if set(c.doubts) <= NOTES:
                notes.add(len(out))
        if c.unitless:
            unitless[len(out)] = "; ".join(dict.fromkeys(c.unitless))
        out.append(cmd)
    if len(positions) >= 2:
        if any(p not in (positions[0], positions[-1]) for p in positions[1:-1]) and len(positions) > 2:
            raise TranslationError("more than two positions: the language has no command to go to a position")
        lat, lon = norm.coords[positions[-1]]
    elif set(norm.words) & RETURN_WORDS or _where_it_went_in(norm.words) or any(
            a == "the" and b in ("launch", "start", "starting", "deployment", "drop", "entry") and c in (
                "point", "position", "site", "location", "spot") for a, b, c in zip(norm.words, norm.words[1:], norm.words[2:])):
        pass  # "… and return to the start": the end is the start
    else:
        raise TranslationError("no end position")
    out.append(End(lat_deg=lat, lon_deg=lon))
    if len(out) == 2 and norm.numbers:
        # "hex 150m sides d6: 000, 060, …" read as nothing but the two ends: not a reading to hand over
        raise TranslationError("the text gives values but no command was read from them")
    unused = [k for k in range(len(norm.numbers)) if k not in used]
    for k in unused:
        v = norm.numbers[k]
        kinds = [c.kind for c in cmds]
        if v == int(v) and 1 <= v <= 20 and kinds and max(kinds.count(x) for x in set(kinds)) >= v:
            continue  # a count: "three circles of 10, 20 and 30 m"
        raise TranslationError(f"the text says {v:g} but no command uses it")
    return Reading(mission=Mission(commands=tuple(out)), doubts=doubts, used=used, notes=notes, unitless=unitless)
