"""Deterministic text normalisation before the model.

Spoken numbers become digits (text2num), coordinates in every common format become signed
decimal pairs, measured values become SI, and then every number and coordinate pair is
replaced by a placeholder (``<n0>``, ``<p0>``) that the model copies. The model therefore
never sees or writes a digit: it cannot alter one.

The words that are values too — compass points, track sides, turn directions — become slots
(``<w0>`` …) the same way. A placeholder is copied by its number, in reading order, which a
small model learns early; telling "north" from "south" by looking back at the text is what it
learned last and worst. With slots it only decides that a command takes the next word, and the
word itself comes from the text.
"""

from __future__ import annotations

import re
import unicodedata
from dataclasses import dataclass, field

from text_to_num import alpha2digit

from shared.language import round_converted

from .slips import repair

COMPASS_DEG: dict[str, float] = {
    "north": 0, "nne": 22.5, "northeast": 45, "ene": 67.5, "east": 90, "ese": 112.5,
    "southeast": 135, "sse": 157.5, "south": 180, "ssw": 202.5, "southwest": 225,
    "wsw": 247.5, "west": 270, "wnw": 292.5, "northwest": 315, "nnw": 337.5,
}
_ABBREV = {"n": "north", "s": "south", "e": "east", "w": "west", "ne": "northeast",
           "nw": "northwest", "se": "southeast", "sw": "southwest"}
_POINT_WORDS = {"north": "n", "south": "s", "east": "e", "west": "w"}
SLOT_WORDS = frozenset([*COMPASS_DEG, "left", "right", "cw", "ccw"])

# (regex of the unit as written, canonical unit word the model sees, factor to SI)
_UNITS: tuple[tuple[str, str, float], ...] = (
    # not "m s": "go 1340 m s" is a distance south
    (r"(?:meters?|metres?|m) (?:per|a) (?:second|sec|s)|m/s|m/sec|mps", "mps", 1.0),
    (r"(?:kilometers?|kilometres?|km) (?:per|an|a) hour|km/h|kmh|kph", "mps", 1 / 3.6),
    (r"knots?|kn|kts?", "mps", 0.514444),
    (r"nautical miles?|nmi|nm", "m", 1852.0),
    (r"kilometers?|kilometres?|kms?", "m", 1000.0),
    (r"feet|foot|ft", "m", 0.3048),
    (r"kiloyards?|kyds?", "m", 914.4),
    (r"yards?|yds?|yd", "m", 0.9144),
    (r"meters?|metres?|mtrs?|m", "m", 1.0),
    (r"°|degrees?|degs?|deg", "deg", 1.0),
)
_UNIT_RE = "|".join(f"(?P<u{i}>{pat})" for i, (pat, _, _) in enumerate(_UNITS))
_NUM = r"-?\d+(?:\.\d+)?"
_NUMBER_WITH_UNIT = re.compile(rf"(?<![\w.])(?P<num>{_NUM})(?:\s*(?:{_UNIT_RE})(?![a-z]))?")

_DIGIT_WORDS = {w: str(i) for i, w in enumerate(
    ["zero", "one", "two", "three", "four", "five", "six", "seven", "eight", "nine"])}
_DIGIT_WORDS["oh"] = "0"


_SMALL_NUMBER_WORDS = ("zero|one|two|three|four|five|six|seven|eight|nine|ten|eleven|twelve|thirteen|fourteen|"
                       "fifteen|sixteen|seventeen|eighteen|nineteen|twenty|thirty|forty|fifty|sixty|seventy|"
                       "eighty|ninety")


_BEARING_LIST_WORDS = frozenset(["headings", "bearings", "courses", "heading", "bearing", "course", "azimuths"])


def _join_digit_runs(t: str) -> str:
    """Read "heading zero four five" or "one eight zero" as 045 / 180, as radio operators say
    bearings. text2num splits such runs apart. Runs after "point" are decimals: left alone."""
    words = t.split(" ")
    out: list[str] = []
    i = 0
    while i < len(words):
        j = i
        while j < len(words) and words[j] in _DIGIT_WORDS:
            j += 1
        run = words[i:j]
        after = words[j] if j < len(words) else ""
        if len(run) >= 4 and (after in ("hundred", "thousand") or after in _TENS.split("|") + _TEENS.split("|")):
            # "two seven zero one fifty meters", "zero nine zero three hundred": a bearing, then a distance
            run, j = run[:-1], j - 1
            after = words[j]
        before = out[-1] if out else ""
        # "one zero three point eight" is 103.8 (a longitude read digit by digit); "two point five" stays
        joinable = (len(run) >= 3 or (len(run) == 2 and (run[0] in ("zero", "oh") or after == "point"))) and \
            before != "point" and after not in ("hundred", "thousand")
        if joinable and len(run) in (6, 9, 12) and set(out[-5:]) & _BEARING_LIST_WORDS:
            # "on courses zero six zero one eight zero and three zero zero": three bearings, not 60180
            digits = "".join(_DIGIT_WORDS[w] for w in run)
            out.extend(digits[k:k + 3] for k in range(0, len(digits), 3))
            i = j
        elif joinable:
            out.append("".join(_DIGIT_WORDS[w] for w in run))
            i = j
        elif run and before == "point":
            out.extend("zero" if w == "oh" else w for w in run)  # "point nine oh oh three"
            i = j
        else:
            out.append(words[i])
            i += 1
    return " ".join(out)


def _comp(prefix: str, hem: str) -> str:
    """One coordinate component: optional hemisphere before or after, D, D M or D M S."""
    p = prefix
    return (
        rf"(?:(?<![a-z])(?P<{p}h1>{hem})(?![a-z])\.?\s*)?"
        rf"(?P<{p}neg>-\s?)?(?P<{p}d>\d+(?:\.\d+)?)\s*(?:°|\bdeg(?:rees?|s)?\b)?"
        # minutes and seconds with their marks, or bare right before the hemisphere ("51 32 36N")
        rf"(?:\s*(?P<{p}m>\d+(?:\.\d+)?)\s*(?:'|\bmin(?:utes?|s)?\b|(?=\s*(?:{hem})(?![a-z]))"
        rf"|(?=\s*\d+(?:\.\d+)?\s*(?:{hem})(?![a-z])))"
        rf"(?:\s*(?P<{p}s>\d+(?:\.\d+)?)\s*(?:\"|''|\bsec(?:onds?|s)?\b|(?=\s*(?:{hem})(?![a-z]))))?)?"
        rf"(?:\s*(?P<{p}h2>{hem})(?![a-z]))?"
    )


_NS = r"n|s|north|south"
_EW = r"e|w|east|west"
_SEP = r"\s*(?:,|;|/|\band\b|\s)\s*"
_LAT_WORD = r"(?:\s*\blat(?:itude)?\b)?"
_LON_WORD = r"(?:\s*\b(?:lon|long|lng|longitude)\b)?"
_PAIR_HEM = re.compile(_comp("a", _NS) + _LAT_WORD + _SEP + _comp("b", _EW) + _LON_WORD)
_PAIR_KEYWORD = re.compile(
    r"\blat(?:itude)?\b\s*(?:of\s*|is\s*|:\s*)?" + _comp("a", _NS) + r"\s*(?:,|;|\band\b)?\s*"
    + r"\b(?:lon|long|lng|longitude)\b\s*(?:of\s*|is\s*|:\s*)?" + _comp("b", _EW)
)
# A bare "38.79, -75.15" is only a position after a word that introduces one, and never when a
# list of values goes on ("radii of 27.8, 55.6 and 83.4 m").
_PAIR_BARE = re.compile(
    r"(?P<cue>\b(?:at|from|to|position|point|location|is|start|end|begin|finish|near|coordinates?|reach|mark"
    r"|splash|wet|launch|deploy|drop|recover|recovery|pickup|pick up|pu|som|eom|lch|rec|longitude|lon|lng)"
    r"\s*[:,]?\s*)\(?\s*(?P<ad>-?\d+(?:\.\d+)?)\s*°?\s*(?P<comma>,?)\s*(?P<bd>-?\d+(?:\.\d+)?)\s*°?\s*\)?"
    r"(?!\.?\d)(?!\s*(?:m\b|meters?\b|metres?\b|ft\b|feet\b|km\b))"
)
_LIST_GOES_ON = re.compile(r"\s*(?:,\s*-?\d|and\s+-?\d)")


class CoordinateError(ValueError):
    """A coordinate that is written wrong (minutes of 60 or more, say)."""


def _component_value(m: re.Match, p: str) -> float:
    d = float(m.group(f"{p}d"))
    minutes = m.groupdict().get(f"{p}m")
    seconds = m.groupdict().get(f"{p}s")
    if minutes is not None and "." in m.group(f"{p}d"):
        raise CoordinateError(f"degrees with decimals and minutes too in {m.group(0).strip()!r}")
    if minutes is not None:
        if float(minutes) >= 60 or (seconds is not None and float(seconds) >= 60):
            raise CoordinateError(f"minutes or seconds of 60 or more in {m.group(0).strip()!r}")
        d += float(minutes) / 60 + (float(seconds) / 3600 if seconds is not None else 0)
    # with a letter on both sides ("S 44.61N"), the one before is a command letter (S for start)
    hem = m.groupdict().get(f"{p}h2") or m.groupdict().get(f"{p}h1")
    negative = bool(m.groupdict().get(f"{p}neg")) or (hem is not None and hem[0] in "sw")
    return round(-d if negative else d, 7)


def _has_hemisphere(m: re.Match, p: str) -> bool:
    return bool(m.group(f"{p}h1") or m.group(f"{p}h2"))


@dataclass
class Normalized:
    """The model's input words and the values behind their placeholders."""

    words: list[str]
    numbers: list[float] = field(default_factory=list)
    coords: list[tuple[float, float]] = field(default_factory=list)
    slots: list[str] = field(default_factory=list)  # the word behind each <wK>
    units: list[str] = field(default_factory=list)  # each number's unit as the model sees it ("" if none)
    # for the rule reader: the punctuation that stood before each word ("" where none; the model never sees it)
    breaks: list[str] = field(default_factory=list)

    @property
    def text(self) -> str:
        return " ".join(self.words)


# A step marker at the start of a line ("Step 4:", "3)", "2.", "- ", "* ", "•"): its number is
# not a value. "2. Move" is a step; "2.5 m" is not (a digit follows the point).
_STEP_MARK = re.compile(r"^\s*(?:(?:step|item|leg|phase|wp|serial|task|stage|section|part|sector|no\.?|nr\.?)\s*#?\d+\s*[:.)/\-]?"
                        r"|#\s*\d+\s*[:.)/\-]?"
                        r"|(?:ring|loop|line|lane|transect|site|station|target|box)\s*#?\d+\s*(?:[:)\-]|\.(?!\d))"
                        r"|\(?\d+\s*(?:[:.)/](?!\d)|-(?=\s))|[a-z][.)](?=\s+[a-z])|[a-dfgh][.)](?=\s+\d)|[-*•·>]+)\s*",
                        re.IGNORECASE)
# Control-room shorthand, as a watch officer writes it, to the words the readers know. Applied to
# whole words after lower-casing; "sp" and "r" depend on what follows, so they are handled apart.
_SHORTHAND = {
    "st": "start at", "strt": "start at", "stt": "start at", "beg": "begin at", "fin": "end at",
    "fnsh": "end at", "fini": "end at", "rcv": "recover at", "recov": "recover at",
    "hdg": "heading", "brg": "bearing", "crs": "course", "az": "bearing", "dpt": "depth", "dpth": "depth",
    "dep": "depth", "alt": "altitude", "spd": "speed", "ext": "extent", "rad": "radius", "dia": "diameter",
    "diam": "diameter", "lm": "lawnmower", "circ": "circle", "circs": "circles", "orbs": "orbits", "loit": "loiter", "ltr": "loiter", "orb": "orbit", "spir": "spiral",
    "trk": "track", "mv": "move", "lt": "left", "rt": "right", "stbd": "right", "port": "left",
    "starboard": "right", "ea": "each", "spc": "spacing", "btm": "bottom", "bot": "bottom", "sprl": "spiral",
    "spirl": "spiral", "hex": "hexagon", "pent": "pentagon", "oct": "octagon", "tri": "triangle", "lnch": "launch at",
    "rcvr": "recover at", "clk": "clockwise", "cclk": "counterclockwise", "anticlk": "counterclockwise",
    "aclk": "counterclockwise", "acw": "counterclockwise", "lch": "launch at", "som": "start at", "eom": "end at",
    "pu": "end at", "pickup": "end at", "rec": "recover at",
    "dp": "depth", "hd": "heading", "hdgs": "headings", "brgs": "bearings", "ls": "spacing", "xfer": "transit",
    "spl": "spiral", "mab": "m altitude", "boustro": "boustrophedon", "cir": "circle", "cirs": "circles",
    "orbt": "orbit", "desc": "descend to", "dsc": "descend to", "asc": "ascend to", "lft": "left",
    "lawnmwr": "lawnmower", "lwnmwr": "lawnmower", "mwr": "lawnmower",
    "mtr": "m", "mtrs": "m", "kt": "kn", "kts": "kn", "knt": "kn", "knts": "kn",
}
# a line that only names a part of the plan: "Sector 2", "Site 3:", "Dive 1 -"
_HEADING_LINE = re.compile(r"^\s*(?:sector|area|zone|site|part|section|block|phase|target|dive|mission|job|task|day|"
                           r"box|transect|station)\s*#?\s*\d+\s*[:.\-]?\s*$", re.IGNORECASE)
_NOTE_LINE = re.compile(r"^\s*\(?\s*(?:note|nb|n\.b\.|remark|comment|caution|warning|reminder)\b", re.IGNORECASE)
_SHORTHAND_RE = re.compile(r"\b(" + "|".join(sorted(map(re.escape, _SHORTHAND), key=len, reverse=True)) + r")\b\.?")


def _structure(text: str) -> str:
    """One command per line, numbered or bulleted: the markers go, the line ends stay as breaks."""
    # (twice: "- Ring 1: 10 m radius" has a bullet and a label); a tab is a spreadsheet's cell
    lines = [_STEP_MARK.sub("", _STEP_MARK.sub("", line)) for line in re.split(r"[\r\n|\t]+", text)]
    # a heading ("Sector 2") and a note with no number in it ("Note: keep clear of the masts") say no command
    lines = [line for line in lines if not _HEADING_LINE.match(line) and not (
        _NOTE_LINE.match(line) and not re.search(r"\d", line))]
    return " ; ".join(line.strip() for line in lines if line.strip())


def _coordinate_forms(t: str) -> str:
    """Coordinate spellings the pair patterns do not read, rewritten to degrees and minutes:
    dashes ("S33-51-04", "45-12.34N") and NMEA's ddmm.mmm ("5708.250N 00151.600W")."""
    def dashed(m: re.Match) -> str:
        sec = f" {m.group(4)}\"" if m.group(4) else ""
        return f" {m.group(1) or ''} {m.group(2)}° {m.group(3)}'{sec} {m.group(5) or ''} "

    t = re.sub(r"(?<![\w.-])([NSEWnsew])?\s?(\d{1,3})-(\d{1,2}(?:\.\d+)?)(?:-(\d{1,2}(?:\.\d+)?))?\s?([NSEWnsew])?(?![\w-])",
               lambda m: dashed(m) if (m.group(1) or m.group(5)) else m.group(0), t)
    # … and with a degree sign but no minute sign: "N68°12.000 E14°33.000"
    t = re.sub(r"(?<![\w.])([NSns])\s?(\d{1,2})°\s?(\d{1,2}\.\d+)(?!['\d])\s*,?\s*([EWew])\s?(\d{1,3})°\s?(\d{1,2}\.\d+)"
               r"(?!['\d])", r" \1 \2° \3' \4 \5° \6' ", t)
    # a hemisphere before degrees and decimal minutes, no signs: "S64 46.380 W064 03.150"
    t = re.sub(r"(?<![\w.])([NSns])\s?(\d{1,2})\s+(\d{1,2}\.\d+)\s*,?\s*([EWew])\s?(\d{1,3})\s+(\d{1,2}\.\d+)(?![\w.])",
               r" \1 \2° \3' \4 \5° \6' ", t)
    t = re.sub(r"(?<![\w.])(\d{2})(\d{2}\.\d+)\s?([NSns])\b", r"\1° \2' \3", t)
    return re.sub(r"(?<![\w.])(\d{3})(\d{2}\.\d+)\s?([EWew])\b", r"\1° \2' \3", t)


def _capital_letters(t: str) -> str:
    """Before lower-casing: a capital A or D glued to a number is an altitude or a depth (A1.5, D10),
    a T after one is its turns (3T), and a four-digit Zulu time (1340Z) is no value."""
    t = _names_and_times(t)
    # a compass word inside a name, between capitalised words: "the Osaka South Port transponder"
    t = re.sub(r"\b(?!(?:Go|Head|Steer|Run|Move|Travel|Proceed|Turn|Then|And|Due|Bearing|Heading)\b)([A-Z][a-z]+) "
               r"(?:North|South|East|West)(?:ern)? (?!(?:North|South|East|West|Then|And|For|At|To)\b)([A-Z][a-z]+)\b",
               r"\1 \2", t)
    t = re.sub(r"\b(?!(?:Go|Head|Steer|Run|Move|Travel|Proceed|Turn|Then|And|Track|Mow|Lines)\b)([A-Z][a-z]+) Port\b",
               r"\1 harbour", t)  # "Osaka Port", "Port" of a name, not a side
    t = re.sub(r"(?<![\w.])O(?=\s+(?:[rx]\s*\d|\d))", "orbit", t)  # "O r12 x3 cw": an orbit
    t = re.sub(r"(?<![\w.])A(\d+(?:\.\d+)?)\b", r"altitude \1", t)
    t = re.sub(r"(?<![\w.])D(\d+(?:\.\d+)?)\b", r"depth \1", t)
    t = re.sub(r"(?<![\w.])(\d{3})\s?T\b", r"bearing \1", t)  # "185T 190m": a true bearing, three digits
    t = re.sub(r"(?<![\w.])(\d+)\s?T\b", r"\1 turns", t)
    return re.sub(r"(?<![\w.])\d{4}\s?Z\b", " ", t)


# a number that names a thing, a time or a year is no value: "cable IA-07", "target T-112", "WTG
# B04", "the J4 submarine", "at 16:10", "0300 hrs", "went down in 1791", "the 1960s plans"
_LABEL_LETTERS_KEPT = {"sp", "ext", "rad", "dia", "alt", "dpt", "dep", "dp", "hdg", "hd", "brg", "crs", "spd", "spc",
                       "ls", "km", "nm", "nmi", "ft", "kt", "kts", "kn", "mps", "lm", "trk", "orb", "cir", "circ",
                       "spir", "sprl", "mab", "yd", "yds", "st", "fin", "end", "az", "deg", "mtr", "mtrs",
                       # compass points glued to a distance: "NE100"
                       "ne", "nw", "se", "sw", "nne", "ene", "ese", "sse", "ssw", "wsw", "wnw", "nnw", "cw", "ccw"}
_UNIT_AFTER = r"(?!\s*(?:m|ft|feet|foot|meters?|metres?|yd|yards?|km|nm|nmi|kn|kts?|knots?|mps|m/s|°|deg|degrees)\b)"


def _names_and_times(t: str) -> str:
    t = re.sub(r"(?<![\w.:])(?:[01]?\d|2[0-3])[:h][0-5]\d(?::[0-5]\d)?(?:\s*(?:hrs|h|utc|z|local|lt)\b)?(?!\w|:\d|\.\d)",
               " time ", t)
    t = re.sub(r"(?<![\w.])(?:[01]\d|2[0-3])[0-5]\d\s*(?:hrs|h|utc|local|lt)\b", " time ", t)
    t = re.sub(r"(?<![\w.])([A-Za-z]{2,5})-?(\d{1,4})([A-Za-z]?)(?![\w.])",
               lambda m: m.group(0) if m.group(1).lower() in _LABEL_LETTERS_KEPT or m.group(3).lower() in (
                   "m", "t", "x") or not m.group(1).isupper() else " tag ", t)
    t = re.sub(r"(?<![\w.])[A-Z]-(\d{1,4})(?![\w.])", " tag ", t)
    t = re.sub(r"(?<![\w.])[BCFGHJKPQUVYZ]\d{1,3}(?![\w.])|(?<![\w.])[AD]0\d{1,2}(?![\w.])", " tag ", t)
    t = re.sub(rf"\b(in|since|from|until|of|year|circa|by|around|the|c\.)\s+(?:1[5-9]\d\d|20\d\d)\b{_UNIT_AFTER}", r"\1 ", t,
               flags=re.IGNORECASE)
    t = re.sub(r"\b(grade|year|class|form|group|the)\s+\d{1,2}'?s\b", r"\1 ", t, flags=re.IGNORECASE)  # "the Grade 11s"
    return re.sub(r"(?<![\w.])(?:1[5-9]\d0|20\d0)'?s\b", " ", t)


# a label glued after its number: "15sp 90ext", "8mab", "20dp"
_LABEL_AFTER = {"sp": "spacing", "spc": "spacing", "ls": "spacing", "ext": "extent", "dp": "depth", "dpt": "depth",
                "alt": "altitude", "rad": "radius"}


def _cells_and_symbols(t: str) -> str:
    """A phone note's or a config line's notation: "start=-41.29,174.83; move=hdg:330,dist:250m",
    "↓ 6m", "spiral ccw ×4", "≈3m over bottom", "Ø40m", "0,5nm" (a decimal comma, glued to its unit)."""
    t = re.sub(r"\s*×\s*", " x ", t)
    t = re.sub(r"↓\s*", " descend to ", t)
    t = re.sub(r"↑\s*", " climb to ", t)
    t = re.sub(r"≈\s*", " about ", t)
    t = re.sub(r"[øØ⌀]\s*(?=\d)", " diameter ", t)
    # one or two digits after the comma: "1,200 m" (three) is a thousands separator
    # (and one digit after one or two: "hdg 270,50m" is a heading, then a distance)
    t = re.sub(r"(?<![\d,.])(\d{1,2}),(\d)(?=\s?(?:nmi|nm|kn|kts?|mps|m/s|m|km|ft|yd)\b)", r"\1.\2", t)
    # a cell's key and its value: "n=2" is a count, "d=40m" a distance, "s:1.5kts" a speed ("S=400m" a leg south)
    # (a colon only glued on both sides: "Triangle at 1.5 m/s: bearing 030 …" is a list's title)
    t = re.sub(r"\bn(?:\s*=\s*|:)(?=\d{1,2}\b(?![.\d])(?!\s*(?:m|ft|yd|km|nm|nmi|mps)\b))", " x", t)
    t = re.sub(r"\bd(?:\s*=\s*|:)(?=\d)", " distance ", t)
    t = re.sub(r"\bs(?:\s*=\s*|:)(?=\d+(?:\.\d+)?\s*(?:kn|kts?|knots?|mps|m/s)\b)", " speed ", t)
    t = re.sub(r"\b([a-z]{2,})(?:\s*=\s*|:)(?=[-+\w(\[])", r"\1 ", t)
    t = re.sub(r"\b([nsew])\s*=\s*(?=\d)", r"\1 ", t)
    # "legs [045:300m, 165:300m]": a bearing and its distance
    t = re.sub(r"(?<![\w.:])([0-3]\d\d):(\d+(?:\.\d+)?)\s*m\b", lambda m: f"bearing {m.group(1)} , {m.group(2)} m"
               if int(m.group(1)) < 360 else m.group(0), t)
    return re.sub(r"[\[\]{}]", " ", t)


def _shorthand(t: str) -> str:
    t = _cells_and_symbols(t)
    t = re.sub(r"(?:(?<=[\s@=:])|^)\.(?=\d)", "0.", t)  # "spd .8", "@.8kts": a decimal without its zero
    t = re.sub(r"\banti[\s-]?clk\b", "counterclockwise", t)
    t = re.sub(r"(?<=\d)\s*ms\b", " mps", t)  # "@1.5ms": metres a second
    t = re.sub(r"\bv\s*=\s*(?=\d)", "speed ", t)  # "v=1.2m/s"
    t = re.sub(r"(?<![\w.])b(?=\d{2,3}\b)", "bearing ", t)  # "b160 230m"
    # a label after its number and a space: "mow R 15m spc 60m ext"; "w80m" after a spacing: a width
    # (never a number that has its label before it: "sp 10m ext 80m")
    for _ in range(2):
        t = re.sub(r"(?<![\w.])(?<!sp )(?<!spc )(?<!ext )(?<!ls )(\d+(?:\.\d+)?)\s*m\s+(spc|sp|ext|ls)\b",
                   lambda m: f"{_LABEL_AFTER[m.group(2)]} {m.group(1)} m", t)
    t = re.sub(r"(\b(?:sp|spc|spacing)\s*\d+(?:\.\d+)?\s*m?\s+)w(?=\d)", r"\1extent ", t)
    t = re.sub(r"(?<![\w.])(\d+(?:\.\d+)?)(" + "|".join(_LABEL_AFTER) + r")\b",
               lambda m: f"{_LABEL_AFTER[m.group(2)]} {m.group(1)}", t)
    t = re.sub(r"(?<![\w.])(\d+)t\b", r"\1 turns", t)  # "circ 1t r20": turns
    t = re.sub(r"(?<![\w.])(?:[12]\d|3[01])(?:st|nd|rd|th)\b", " ", t)  # "on the 21st": a date, not "21 st(art)"
    t = re.sub(r"(?<![\w.])(1|2|3|4|5|6|7|8|9)(?:st|nd|rd|th)\b",
               lambda m: ("first", "second", "third", "fourth", "fifth", "sixth", "seventh", "eighth", "ninth")[
                   int(m.group(1)) - 1], t)  # "dpt20 on 1st": an ordinal, not a start
    t = re.sub(r"(?<=\d)(?=[a-z°])", " ", t)  # units glued to numbers: 900ft, 2.5kts, 20m
    t = re.sub(r"\b(ext|rad|dpt|dpth|dep|dp|alt|hdg|hd|brg|crs|spd|spc|ls|dia|diam|depth|radius|heading|bearing|course"
               r"|x)\s*=?\s*(?=-?\d)",
               r"\1 ", t)  # and labels glued to them: ext120, hdg300
    t = re.sub(r"(?<![\w.])d(?=\d)", "depth ", t)  # "SW 500m d20"
    t = re.sub(r"(?<![\w.])a(?=\d+(?:\.\d+)?\b(?!\s*(?:x\b|times\b)))", "altitude ", t)  # "spir cw 6T r70 a4", "@a4"
    t = re.sub(r"(?<![\w.])(ne|nw|se|sw|nne|ene|ese|sse|ssw|wsw|wnw|nnw)(?=\d)", r"\1 ", t)  # "NE100", "SW50m"
    # … and one letter glued to a distance with its unit: "N300m E300m" (not "S33.85" of a position)
    t = re.sub(r"(?<![\w.])([nsew])(?=\d+(?:\.\d+)?\s*(?:m|km|ft|yd|nm|nmi)\b)", r"\1 ", t)
    t = re.sub(r"\bsp\s+(?=x\s*\d|\d+\s*(?:x|t|turns)\b|cw\b|ccw\b)", "spiral ", t)  # "SP x8 r80 cw": a spiral, not a spacing
    t = re.sub(r"\b(sp|r)\s*=?\s*(?=-?\d)", lambda m: "spacing " if m.group(1) == "sp" else "radius ", t)  # "r-15", "r=15"
    t = re.sub(r"\b(?:lawnmower|lm|track|trk|mow|lawn|mower|bous|boustro|boustrophedon|survey|lines|sweep|side)[\s,]+(l|r)\b",
               lambda m: m.group(0)[:-1] + ("left" if m.group(1) == "l" else "right"), t)
    # … and its side said last in its cell: "LM sp50 ext250 R;"
    t = re.sub(r"(\b(?:lawnmower|lm|mow|lawn|mower|trk|track|boustro\w*|sweep)\b[^/;|\n]*?\d\s*(?:m\b)?)\s+(l|r)\b"
               r"(?=\s*(?:[/;|,\n]|->|$))", lambda m: m.group(1) + (" left" if m.group(2) == "l" else " right"), t)
    t = _SHORTHAND_RE.sub(lambda m: _SHORTHAND[m.group(1)], t)
    t = re.sub(r"\b(?:wet|splash)\b(?=\s*[:@]?\s*[-+]?\d)", " start at ", t)  # "wet 44.61N …", not "once it's wet"
    # "@1.5": a bare number after "@" is a speed, in the language's unit
    t = re.sub(r"@\s*(\d+(?:\.\d+)?)(?![\d.])(?!\s*(?:[°'\"]|(?:m|ms|mps|ft|feet|foot|kn|kns|kt|kts|knots?|km|kph|kmh|nmi|nm"
               r"|yd|yds|yards?|meters?|metres?|cm|mph|[nsew])\b))", r" at \1 m/s ", t)
    t = t.replace("@", " at ")
    # "030/200": a bearing and its distance, three digits then one number
    t = re.sub(r"(?<![\w./])([0-3]\d\d)/(\d+(?:\.\d+)?)(?:\s*m\b)?(?![\d./])(?!\s*(?:ft|yd|km|nm|kn|kt))",
               lambda m: f"bearing {m.group(1)} , {m.group(2)} m" if int(m.group(1)) < 360 else m.group(0), t)
    t = re.sub(r"(?<=\d)/(?=\d)", " , ", t)  # r10/20/30: a list, not two commands ("alt4 / 135 250m" is)
    t = re.sub(r"\b(\d+)\s*x\b(?!\s*\d)", r" \1 times ", t)  # 3x (but not "100 x 200 m")
    # S and E as command letters right before a position that carries its own hemispheres, or a
    # pair of signed decimals ("S -33.8568,151.2153")
    t = re.sub(r"(?<![\w.])([se])\s*[:=]?\s*(?=-?\d+(?:\.\d+)?\s*°?\s*[ns]\b|-?\d{1,2}\.\d{2,}\s*,\s*-?\d{1,3}\.\d{2,}(?![\d.]))",
               lambda m: " start at " if m.group(1) == "s" else " end at ", t)
    return t


_ORDINAL_WORDS = {1: "first", 2: "sec", 3: "third", 4: "fourth", 5: "fifth", 6: "sixth"}  # "second" is "sec" already
_TENS = "twenty|thirty|forty|fifty|sixty|seventy|eighty|ninety"
_UNITS_WORDS = "one|two|three|four|five|six|seven|eight|nine"
_TEENS = "ten|eleven|twelve|thirteen|fourteen|fifteen|sixteen|seventeen|eighteen|nineteen"
_TENS_LOOKBEHIND = ")(?<!".join(f"{w} " for w in _TENS.split("|"))
_WORD_VALUE = {w: i for i, w in enumerate(["zero", *_UNITS_WORDS.split("|")])}
_WORD_VALUE.update({w: 10 + i for i, w in enumerate(_TEENS.split("|"))})
_WORD_VALUE.update({w: 20 + 10 * i for i, w in enumerate(_TENS.split("|"))})


def _spoken_hundreds(t: str) -> str:
    """ "one twenty" is 120, "three fifty" 350, "one thirty four" 134, as people say headings,
    distances and longitudes; text2num reads them as two numbers. "a hundred" is 100."""
    def repl(m: re.Match) -> str:
        value = 100 * _WORD_VALUE[m.group(1)] + _WORD_VALUE[m.group(2)] + (_WORD_VALUE[m.group(3)] if m.group(3) else 0)
        return str(value)

    # not after a tens word: "thirty two sixty four" is a list, 32 and 64
    t = re.sub(rf"(?<!point )(?<!{_TENS_LOOKBEHIND})\b({_UNITS_WORDS}) ({_TENS}|{_TEENS})(?: ({_UNITS_WORDS}))?\b(?! (?:hundred|thousand))",
               lambda m: repl(m) if not (m.group(3) and m.group(2) in _TEENS.split("|")) else m.group(0), t)
    return re.sub(r"\ba (hundred|thousand)\b", r"one \1", t)


def _diameters(t: str) -> str:
    """A diameter is twice the radius the language takes: "a 40 m diameter circle" is radius 20."""
    def half(v: str) -> str:
        x = float(v) / 2
        return f"{x:g}" if x == round(x, 6) else f"{x:.6f}".rstrip("0")

    # "diameters 20 m, 40 m and 60 m": every number of the list
    _units = r"(?:m|ft|feet|foot|yd|yds|yards?|meters?|metres?|km)\b"
    t = re.sub(r"\bdiameters\b\s*(?:of\s*)?((?:\d+(?:\.\d+)?(?:\s*" + _units + r")?(?!\s*(?:[a-z]+\s+)?(?:deep|depth|down|"
               r"above|off|below|altitude|high)\b)\s*(?:,|and|or)?\s*)+)",
               lambda m: "radii " + re.sub(r"(?<![\w.])(\d+(?:\.\d+)?)", lambda x: half(x.group(1)), m.group(1)), t)
    # "circles of 40, 80 and 120 m diameter": the list before, said with one unit and "diameter" after
    t = re.sub(r"(?<![\w.])((?:\d+(?:\.\d+)?\s*(?:,|and|or)\s*)+)(?=\d+(?:\.\d+)?\s*(?:m|meters?|metres?|ft|feet|yd|yards?)?\s*"
               r"diameters?\b)", lambda m: re.sub(r"(?<![\w.])(\d+(?:\.\d+)?)", lambda x: half(x.group(1)), m.group(1)), t)
    t = re.sub(r"(?<![\w.])(\d+(?:\.\d+)?)(\s*(?:m|meters?|metres?|ft|feet|foot|yd|yards?|km)?\s*)(?:-\s*|in\s+|across\s+(?:the\s+)?)?diameter\b",
               lambda m: f"{half(m.group(1))}{m.group(2)} radius", t)
    return re.sub(r"\bdiameter\b\s*(?:of|is|:|=)?\s*(?:about |approximately |roughly )?(\d+(?:\.\d+)?)",
                  lambda m: f"radius {half(m.group(1))}", t)


_SHAPE_WORDS = r"\b(?:hex|hexagon|pent|pentagon|oct|octagon|tri|triangle|box|square|sq|diamond|rectangle|rect)\b"
# "hex 80m legs: 000, 060, 120, …", "pent 250m: 000 / 072 / 144": bearings listed after a shape's colon
_SHAPE_LIST = re.compile(r":\s*(?=(?:\d{1,3}°?\s*[,/]\s*){2,}\d{1,3}°?(?![\d.])(?!\s*(?:m|ft|yd|km)\b))")


def _shape_bearings(t: str) -> str:
    """The numbers listed after a shape's colon are its legs' bearings: the word is said for them."""
    def repl(m: re.Match) -> str:
        said = re.split(r"[;|\n]|\s/\s", t[:m.start()])[-1]
        return ": bearings " if re.search(_SHAPE_WORDS, said) else m.group(0)
    return _SHAPE_LIST.sub(repl, t)


def _prepare(text: str) -> str:
    t = unicodedata.normalize("NFKC", text)
    t = t.translate(str.maketrans({"’": "'", "‘": "'", "′": "'", "″": '"', "“": '"', "”": '"',
                                   "º": "°", "˚": "°", "–": "-", "—": "-", "−": "-"}))
    t = _structure(t)
    t = _coordinate_forms(t)
    t = _capital_letters(t)
    t = t.lower()
    t = _shape_bearings(t)
    # "brg 090 -> 162 -> 234": a list of bearings (but "dep 20 → 045 1km": a leg after a depth)
    t = re.sub(r"(?<=\d)\s*(?:->|=>|→)\s*(?=\d+(?:\.\d+)?°?\s*(?:->|=>|→|;|,|$))", " , ", t)
    t = re.sub(r"->|=>|→|\||(?<![:/])//", " ; ", t)
    t = re.sub(r"(?<=[\w.)])\s+-+\s+(?=[a-z(])", " , ", t)  # "… west 150 m - long sides at …": a dash between clauses
    t = re.sub(r"\bm\s*/\s*s(?:ec)?\b", " mps ", t)
    # "bring the vehicle up to 2 m and terminate …": a depth to climb to
    t = re.sub(r"\b(?:bring|brings|bringing|take|takes|taking)\s+(?:(?:it|her|the\s+(?:vehicle|auv))\s+)?up\s+to\b"
               r"(?=\s*\d)", " ascend to ", t)
    t = re.sub(r"\bkm\s*/\s*h(?:r)?\b", " kph ", t)
    t = _shorthand(t)
    t = re.sub(r"(?<=[a-z])'(?=[a-z])", "", t)  # "let's" -> "lets": a lone "s" would read as south
    t = re.sub(r"\b(north|south)-(east|west)\b", r"\1\2", t)  # "north-east" is one point, even in a list
    t = re.sub(r"(?<=[a-z])-(?=[a-z])", " ", t)
    t = re.sub(r"(?<=\d)-(?=[a-z])", " ", t)
    t = re.sub(r"(?<![\d,])\b([1-9]\d{0,2}(?:,\d{3})+)(?![\d.,])", lambda m: m.group(1).replace(",", ""), t)
    # a comma is a word of its own from here on ("heading two oh five, then …"), except inside a number
    t = re.sub(r"(?<=[a-z]),|,(?=[a-z])", " , ", t)
    t = re.sub(r"\bcounter ?clockwise\b|\banti ?clockwise\b|\bccw\b", " ccw ", t)
    t = re.sub(r"\bclockwise\b|\bcw\b", " cw ", t)
    # "right next to the boat", "right over the wreck": an intensifier, not a side
    t = re.sub(r"(?<!\bthe )(?<!\bto )(?<!\bits )(?<!\bher )\bright (?=(?:next to|there|here|over the|above the|where|beside|behind|below the|under the|near|alongside"
               r"|opposite)\b)", "", t)
    # references and time words that carry no number: "does that spiral once more", "one after the
    # other", "to finish, at 20 m depth, a spiral" (a last step, not the end position)
    t = re.sub(r"\bonce (?:more|again)\b(?= *(?:[.,;:!?]|$|and\b|then\b|before\b|after\b|end\b|at (?:a |an )?\d))",
               " again ", t)  # "… then do it again at 30 m radius and once more at 45 m"
    t = re.sub(r"\bone (?:after (?:the other|another)|by one|at a time)\b", " ", t)
    t = re.sub(r"\bto (?:finish|end|close|wrap up|come home|finish off|round off)(?: the (?:mission|dive|day|run))? ,",
               " finally , ", t)
    # "surface and recover at …", "surface for pick-up at …", "surface at <end>": the end itself
    # ("… surface and wait for us at <p>": there too)
    t = re.sub(r"\b(?:surface|come up) and (?:wait|hold|loiter|stay)(?: there)?(?: for (?:us|the boat|pick ?up|recovery))?"
               r" (?=at\b)", " end ", t)
    # one position for both: "starting and ending at <p>", "launch and recover at <p>": where it started
    t = re.sub(r"\b(start(?:ing|s)?|launch(?:ing|es)?|begin(?:ning|s)?) and (?:end(?:ing|s)?|finish(?:ing|es)?|recover(?:ing)?)"
               r" (at|from)\b", r"back home , \1 \2", t)
    # "when it has finished spiralling", "once done circling": the command said before, no new one
    t = re.sub(r"\b(finish(?:ed|es)?|done|completed?) (?:spiral+ing|circling|orbiting|looping|mowing|loitering)\b", r"\1", t)
    t = re.sub(r"(?<!\bthe )\bsurface (?:and |to )?(?=(?:recover|be recovered|for (?:pick ?up|recovery|collection)|at)\b)",
               " ", t)
    # surfacing is a depth change to 0 m: "bring it up to the surface", "surface it"; "on the
    # surface" is a depth of 0 m for what is said with it
    t = re.sub(r"\b(?:(?:comes?|coming|brings?|bringing|gets?|take|takes|goes|go|rises?|rising|returns?|heads?|climbs?"
               r"|ascends?)(?: it| her| the vehicle| the auv)?(?: back)? )?up to the surface\b", " surface ", t)
    t = re.sub(r"\b(?:on|at) the surface\b", " at 0 m depth ", t)
    # "with 4 m between the vehicle and the seabed" is an altitude; "lines every 35 m" their spacing
    t = re.sub(r"\bbetween (?:the )?(?:vehicle|auv|it|sub|robot) and the (?:seabed|bottom|seafloor|floor|sea floor)\b",
               " above the bottom ", t)
    t = re.sub(r"\bevery (?=\d+(?:\.\d+)?\s*(?:m|ft|feet|foot|meters?|metres?|yd|yards?)\b)", " spaced ", t)
    t = re.sub(r"\b(?:for|just this) once\b", " ", t)  # "the sea is calm for once": no count
    t = re.sub(r"\bdown the\b", " along the ", t)  # "400 m down the proposed corridor": a way, no depth
    t = re.sub(r"\bafter that\b", " then ", t)  # "and after that spiral out 3 turns": no spiral pointed at
    # "…, closing the square, all four sides at 0.8 m/s": the shape the legs make, no new one
    t = re.sub(r"\b(clos(?:e|es|ing)|complet(?:e|es|ing)|finish(?:es|ing)?) (?:the|this|our|that) (?:square|box|rectangle|"
               r"triangle|pentagon|hexagon|octagon|diamond|polygon|shape|loop|circuit)\b", r"\1 it", t)
    t = re.sub(r"(\d)\s*(m|ft|feet|metres?|meters?) over (?:the )?(bottom|seabed|seafloor|sea floor|reef)\b", r"\1 \2 above the \3",
               t)  # "≈3m over bottom": an altitude, not an extent
    t = re.sub(r"\b(?:one|1) (each|apiece)\b", r"1 times \1", t)  # "radii of 12, 24 and 36 m, one each"
    t = re.sub(r"\ba (?:full|good|whole|single) (nautical mile|kilomet(?:er|re)|cable)\b", r"1 \1", t)  # "a full nautical mile"
    t = re.sub(r"(?<!half )(?<!of )(?<!and )\ba (nautical mile|kilomet(?:er|re)|cable)\b(?! and a half)"
               r"(?= (?:on|at|heading|bearing|course|due|north|south|east|west)\b)", r"1 \1", t)  # "then a nautical mile on 090°"
    # "the altitude opened up to 3 m": the verb before the cue, so the cue still reaches its number
    t = re.sub(r"\b(opened|raised|increased|eased|lowered|reduced) (?:up|down) to\b", r"\1 to", t)
    # "fly single counter-clockwise laps with radii of 20, 40 and 60 m": laps flown are circles
    t = re.sub(r"\b(fly|flies|do|does|make|makes)((?:\s+single)?(?:\s+(?:clockwise|ccw|cw))?)\s+"
               r"(?:laps|loops)\b(?=\s+(?:with|of|at)\b)", r"\1\2 circles", t)
    # "repeat the smallest one 10 m deeper": a pronoun, no number
    t = re.sub(r"\bthe (smallest|largest|biggest|widest|tightest|innermost|outermost|inner|outer|middle|final) one\b",
               r"the \1 thing", t)
    t = re.sub(r"\b(across|along|cross)[- ]track\b", r"\1", t)  # "300 m across-track": a width, no lawnmower
    # "the reported sinking position", "the dive site": a place, no depth change
    t = re.sub(r"\b(sinking|dive|diving|descent|drop|splash) (position|site|point|location|spot|zone)\b", r"\2", t)
    # "once" is a turn count, except as a conjunction: "once it is there", "once over the site",
    # "once at the buoy" — but "once at 20 m" is a count again
    t = re.sub(rf"\bonce\b(?! (?:it|the|there|that|this|we|you|they|done|complete|completed|finished|over|in|its|"
               rf"she|shes|he|hes|were|youre|theyre|thats|theres|everythings|weve|youve|theyve|itll|wed|"
               rf"all|everything|at(?! (?:a |an )?(?:\d|(?:{_SMALL_NUMBER_WORDS})\b|radius\b|diameter\b))|back|clear|past|"
               rf"on(?! (?:a |an )?(?:\d|(?:{_SMALL_NUMBER_WORDS})\b|radius\b))|"
               rf"down|up|deployed|"
               rf"submerged|launched)\b)", " 1 times ", t)
    # "rings one inside the other", "one after the other", "one by one": no number
    t = re.sub(r"\bone (inside|within|outside|around|after|behind|beside) (the other|another)\b", r"thing \1 \2", t)
    t = re.sub(r"\bone (?:by one|another)\b", "singly", t)
    # "one" as a pronoun ("it's a long one", "the next one") is no number
    t = re.sub(r"\b((?:a|an|the|this|that|each|every)(?: [a-z]+)?) one\b(?= *(?:[.,;:!?)]|$|and\b|but\b|so\b|then\b|"
               r"which\b|is\b|was\b|of\b|for\b|to\b|we\b|start\b|launch\b|"
               r"at\b(?![^.;,]{0,25}\b(?:m|ft|feet|yards?|yd|km|meters?|metres?)\b)))", r"\1 thing", t)
    # a value for every leg: "at 1.2 m/s the whole way"
    t = re.sub(r"\b(?:the (?:whole|entire) (?:way|time|mission|run|survey|route|thing|lot|job|dive|plan)"
               r"|all the way(?! (?:back|home|to)\b)"
               r"|for the (?:whole|entire) (?:mission|run|survey|route))\b", " throughout ", t)
    # "repeat the ring twice as wide": a radius doubled, not two turns
    t = re.sub(r"\btwice (?:as (?:wide|large|big|broad)|the (?:radius|size|diameter|width))\b", " doubled ", t)
    # "twice as far as the morning leg, so 500 m", "one three times as wide (45 m)": a comparison, its value said
    t = re.sub(r"\b(?:twice|(?:three|four|five|\d+) times) as (?:far|long|fast|deep|high|much|many|wide|large|big)\b",
               " scaled ", t)
    t = re.sub(r"\bone (?=(?:scaled|doubled)\b)", "thing ", t)  # "then one twice as wide": a pronoun
    t = re.sub(r"\bones\b", " things ", t)  # "the short ones": a pronoun, never a number
    t = re.sub(r"\b(last|next|previous|other|same|first|second|third|final|inner|outer|middle) one\b"
               r"(?! (?:turn|lap|loop|time|orbit|hundred|thousand|point)s?\b)",
               r"\1 thing", t)  # "okay, last one before coffee"
    t = re.sub(r"\b(?:a |the )?(?:ring|circle|loop)s? of (?:imagery|images|photos|pictures|stills|data|coverage|sonar)\b",
               " coverage ", t)  # "so we get a ring of imagery": what it gives, not a command
    t = re.sub(r"\bin turn\b", " in order ", t)  # "on bearings 0, 72 and 144 in turn": no count of turns
    # "legs of 150 m on 090, 210 and 330, in that order", "200 m legs on 045, 135, …": a list of bearings after a length
    t = re.sub(r"(\d\s*(?:m|metres|meters|km|yd|yards|ft|feet)\b(?: (?:legs?|sides?))?,?\s+on)\s+(?=\d{1,3}°?\s*,\s*\d{1,3}°?\s*"
               r"(?:,\s*\d{1,3}°?\s*)*,?\s*and\s+\d{1,3}°?(?![\d.]))", r"\1 bearings ", t)
    t = re.sub(r"\bthe (two|three|four|both)(?= *(?:[.,;:!?)]|$))", " them ", t)  # "… compare the two."
    # "a wreck in about 14 m of water", "the maintained depth is advertised as 16 m": the place, not the plan
    t = re.sub(r"\b\d+(?:\.\d+)?\s*(?:m|ft|feet|metres?|meters?)\s+of water\b", " water ", t)
    t = re.sub(r"\b(maintained|advertised|charted|least)( depth)?((?: is)?(?: advertised)?(?: as| at| of)?) "
               r"\d+(?:\.\d+)?\s*(?:m|ft|feet|metres?|meters?)\b", r"\1\2\3 ", t)
    t = re.sub(r"\bone more time\b", " again ", t)
    t = re.sub(r"\bone of (?=(?:our|the|its|these|those|them|us|my|his|her|their|your)\b)", " thing of ", t)
    # "the circle from step two", "as in trial three": a label
    t = re.sub(r"\b(step|trial|test|phase|stage|serial) (?:one|two|three|four|five|six|seven|eight|nine|ten|\d{1,2})\b"
               r"(?! *(?:m|ft|feet|meters?|metres?|times|turns?|point|hundred|thousand|and)\b)", r"\1 tag", t)
    # a value said by pointing at one said before: "at that speed", "at half that speed"
    t = re.sub(r"\b(half|twice|double) (?:of )?(?:that|the|this|its|the same) (speed|pace)\b",
               lambda m: f"the same {m.group(2)} {'halved' if m.group(1) == 'half' else 'doubled'}", t)
    t = re.sub(r"\b(?:that|this|that same|this same) (speed|pace|depth|altitude|radius)\b", r"the same \1", t)
    # "the north side on that heading", "along this course": the leg's line, pointed at, no bearing said
    t = re.sub(r"\b(on|along|for|with) (that|this) (heading|bearing|course)\b", r"\1 \2 line", t)
    t = re.sub(r"\b(every|each) one\b(?! (?:turn|lap|loop|time|orbit|revolution)s?\b)", r"\1 thing", t)
    t = re.sub(r"\btwice\b", " 2 times ", t)
    t = _repeats_that_grow(t)
    t = re.sub(r"\ba single (lap|turn|loop|orbit|revolution|pass|circuit)\b", r"1 \1", t)
    t = re.sub(r"\ba (lap|turn|loop|orbit|revolution|circuit) (each|apiece)\b", r"1 \1 \2", t)
    t = re.sub(r"\b(?:a|one) single\s+((?:(?:cw|ccw)\s+)?(?:circle|orbit|ring|loiter))\b", r"\1 1 times", t)
    t = re.sub(r"\bthrice\b", " 3 times ", t)
    t = re.sub(r"\bx ?(\d+)\b", r" \1 times ", t)
    # text2num reads "second" as the ordinal 2nd; as a unit it is always a second of time or arc.
    t = re.sub(r"\bseconds?\b", "sec", t)
    t = re.sub(r"\s+", " ", t).strip()
    # "six three decimal three nine zero south": a spoken decimal point
    t = re.sub(rf"\b({_SMALL_NUMBER_WORDS}|oh) decimal (?=(?:{_SMALL_NUMBER_WORDS}|oh)\b)", r"\1 point ", t)
    t = _join_digit_runs(t)
    t = _spoken_hundreds(t)
    # "twenty forty and one hundred" is a list, but text2num would read "forty and one hundred" as 4100.
    t = re.sub(rf"\b({_SMALL_NUMBER_WORDS}) and (?=(?:a|one|two|three|four|five|six|seven|eight|nine) (?:hundred|thousand)\b)",
               r"\1 , and ", t)
    # "quick one", "this one": a pronoun, not a number
    t = re.sub(r"\b(quick|this|that|which) one\b(?! (?:point|hundred|thousand|and|meters?|metres?|m|km|feet|ft|"
               r"knots?|turns?|times|laps?|loops?|circles?|spirals?|more))", r"\1 it", t)
    t = alpha2digit(t, "en", threshold=0)
    # "at point five meters per second": a decimal with its zero left out
    t = re.sub(r"\b(at|of|to|is|by|and|for|about|only) point (\d+)\b(?![.\d])", r"\1 0.\2", t)
    # … after any word, before its unit: "nice and slow point eight meters per second"
    t = re.sub(r"\b([a-z]+) point (\d+)\b(?![.\d])(?=\s*(?:m/s|mps|meters?|metres?|m|knots?|kts?|kn|feet|ft)\b)",
               r"\1 0.\2", t)
    t = re.sub(r"\b(?:minus|negative)\s+(?=\d)", "-", t)
    # ordinals ("first", "2nd leg") are not values, but words that pick commands out of a list
    t = re.sub(r"\b(\d+)(?:st|nd|rd|th)\b", lambda m: f" {_ORDINAL_WORDS.get(int(m.group(1)), '')} ", t)
    t = re.sub(r"\b(\d+) and a half\b", r"\1.5", t)
    # "a knot and a half", "a quarter of a nautical mile", "three quarters of a mile"
    t = re.sub(r"\ba (knot|meter|metre|kilometer|kilometre|nautical mile|foot|yard) and a half\b", r"1.5 \1s", t)
    t = re.sub(r"\b(?:a|one) quarter(?: of)?(?: an?)? (?=[a-z])", "0.25 ", t)
    t = re.sub(r"\b3 quarters(?: of)?(?: an?)? (?=[a-z])", "0.75 ", t)
    t = re.sub(r"\b(?:a |one )?half an? (?=[a-z])", "0.5 ", t)
    # "134 point 5", "38 point 7 9 6 9": the integer part came from a spoken hundreds form
    # (text2num may have joined "zero zero three" into 003: a group led by a zero is still digits)
    digits = r"((?:(?:\d|0\d+) )*(?:\d|0\d+))\b(?![.\d])"
    t = re.sub(rf"\b(\d+) point {digits}", lambda m: m.group(1) + "." + m.group(2).replace(" ", ""), t)

    return _diameters(_ranges(_alternating_legs(t)))


_HOW_MANY_MORE = {"once": 1, "one": 1, "twice": 2, "two": 2, "three": 3, "four": 4, "five": 5}


def _repeats_that_grow(t: str) -> str:
    """"circle once at 20 m, then do that twice more, each time 10 m wider": the repeats said one by
    one ("repeat that 10 m wider, then repeat that 10 m wider"), each from the one before."""
    def spelled(m: re.Match) -> str:
        n = int(m.group(1)) if m.group(1).isdigit() else _HOW_MANY_MORE[m.group(1)]
        return " , then ".join([f"repeat that {m.group(2)} {m.group(3)}"] * min(n, 5))
    return re.sub(r"\b(?:do|repeat|fly|run)\s+(?:that|it|this|the same)(?:\s+(?:circle|ring|orbit|loop|spiral|one|thing))?"
                  r"(?:\s+again)?\s+(once|twice|one|two|three|four|five|[1-5])(?:\s+times?)?\s+more\s*,?\s*each\s+time\s+"
                  r"((?:\S+\s+){0,3}?(?:m|meters?|metres?))\s+(wider|bigger|larger|further out|deeper|shallower)\b", spelled, t)


_COUNTS = {"two": 2, "three": 3, "four": 4, "five": 5, "six": 6, "seven": 7, "eight": 8, "nine": 9, "ten": 10}
_WAY = (r"(?:\d{1,3}(?:\.\d+)?°?|north-?east|north-?west|south-?east|south-?west|north|south|east|west|"
        r"[ns][ew]|[nsew])")
# "four legs of 200 m each, alternating between bearing 030 and bearing 150, starting with 030"
_ALTERNATING = re.compile(
    rf"\b(?P<n>{'|'.join(_COUNTS)}|\d)\s+(?:legs|runs|lines|transects|passes|sides)\s+(?:of\s+)?"
    r"(?P<d>\d+(?:\.\d+)?\s*(?:m|km|yd|ft|metres|meters|nm|nmi)\b)(?:\s+(?:each|long|apiece))?\s*,?\s*"
    r"(?:alternating|alternately|alternate)\s+(?:between\s+|on\s+)?(?:(?:bearings?|headings?|courses?)\s+)?"
    rf"(?P<a>{_WAY})\s+(?:and|with)\s+(?:(?:bearing|heading|course)\s+)?(?P<b>{_WAY})"
    rf"(?:\s*,?\s*(?:and\s+)?starting\s+(?:with\s+|on\s+)?(?:(?:bearing|heading|course)\s+)?(?P<s>{_WAY}))?"
    r"(?P<v>\s*,?\s*at\s+\d+(?:\.\d+)?\s*(?:m/s|mps|(?:meters?|metres?) per second|knots?|kn|kts?)(?![\w/]))?")


def _alternating_legs(t: str) -> str:
    """Legs said as a count and two directions taken in turn, as the legs themselves: "four legs of
    200 m each, alternating between 030 and 150" is 200 m on 030, 200 m on 150, 200 m on 030, …"""
    def repl(m: re.Match) -> str:
        n = _COUNTS.get(m["n"]) or int(m["n"])
        a, b = m["a"], m["b"]
        if m["s"] and m["s"].replace("-", "") == b.replace("-", ""):
            a, b = b, a  # "… starting with 150"
        ways = [a if i % 2 == 0 else b for i in range(n)]
        speed = f" {m['v'].strip(' ,')}" if m["v"] else ""  # "… starting with 030, at 1.5 m/s": every leg's
        return " , ".join(f"{m['d']} on {w}{speed}" if w[0].isdigit() else f"{m['d']} {w}{speed}" for w in ways) + " , "
    # (spoken, "alternating north east and south east starting north east": the points are intercardinal)
    t = re.sub(r"\b(alternating|alternately|alternate|starting(?: with| on)?)\s+(north|south)\s+(east|west)\b",
               r"\1 \2\3", t)
    t = re.sub(r"\b(alternating|alternately|alternate)(\s+\w+)\s+and\s+(north|south)\s+(east|west)\b", r"\1\2 and \3\4", t)
    return _ALTERNATING.sub(repl, t)


def _ranges(t: str) -> str:
    """"radii from 10 m up to 50 m in 10 m steps": the list it stands for (at most 12 values)."""
    def listed(m: re.Match) -> str:
        a, b, step = float(m.group(1)), float(m.group(2)), float(m.group(3))
        n = (b - a) / step if step > 0 else -1
        if not (0 < n <= 11 and abs(n - round(n)) < 1e-9):
            return m.group(0)
        values = [f"{a + k * step:g} m" for k in range(round(n) + 1)]
        return " , ".join(values[:-1]) + " and " + values[-1]
    return re.sub(r"\b(?:from )?(\d+(?:\.\d+)?) ?m (?:up )?to (\d+(?:\.\d+)?) ?m ?,? (?:in|at) (?:steps of |increments of )?"
                  r"(\d+(?:\.\d+)?) ?m(?: steps| increments)?\b", listed, t)


def _take_coordinates(t: str, coords: list[tuple[float, float]]) -> str:
    """Replace each position by a placeholder numbered in reading order (the passes below find
    them format by format, so they are renumbered at the end)."""
    found: list[tuple[float, float]] = []

    def pair(a: float, b: float) -> str:
        found.append((a, b))
        return f" \x00{len(found) - 1}\x00 "

    def keyed(m: re.Match) -> str:
        return pair(_component_value(m, "a"), _component_value(m, "b"))

    def hemispheric(m: re.Match) -> str:
        if not (_has_hemisphere(m, "a") and _has_hemisphere(m, "b")):
            return m.group(0)
        if ";" in m.group(0) and not re.search(r"[.°']", m.group(0)):
            return m.group(0)  # "N 100 | E 100": two legs on two lines, not a position
        if m.group("ah1") and not re.search(r"[.°']", m.group(0)) and float(m.group("ad")) > 90:
            return m.group(0)  # "then north 100 east 100 south 100": legs (no latitude is 100)
        return keyed(m)

    def bare(m: re.Match) -> str:
        a, b = m.group("ad"), m.group("bd")
        if "." not in a + b and "-" not in a + b:
            return m.group(0)  # "at 10, 20" is more likely two values than a position
        if not m.group("comma") and not all(len(x.partition(".")[2]) >= 2 for x in (a, b)) and not (
                a.startswith("-") and b.startswith("-")):  # (two signs said: "minus 71.01 minus 10.4" is a position)
            return m.group(0)  # without a comma only precise decimals ("38.7969 -75.1538") make a position
        if _LIST_GOES_ON.match(m.string, m.end()) and not all(len(x.partition(".")[2]) >= 3 for x in (a, b)):
            return m.group(0)  # "radii of 27.8, 55.6 and 83.4 m"; but "from -0.7794, -89.5213, 4 m off …" is one
        return m.group("cue") + pair(round(float(a), 7), round(float(b), 7))

    t = _PAIR_KEYWORD.sub(keyed, t)
    # "minus seventy seven point eight five latitude one sixty six point six eight longitude"
    t = re.sub(r"(?<![\w.])(-?\d+(?:\.\d+)?)\s*(?:latitude|lat)\b\s*,?\s*(-?\d+(?:\.\d+)?)\s*(?:longitude|lon|long|lng)\b",
               lambda m: pair(float(m.group(1)), float(m.group(2))), t)
    t = _PAIR_HEM.sub(hemispheric, t)
    t = _PAIR_BARE.sub(bare, t)

    def renumber(m: re.Match) -> str:
        coords.append(found[int(m.group(1))])
        return f"<p{len(coords) - 1}>"

    return re.sub(r"\x00(\d+)\x00", renumber, t)


_LIST_UNIT = re.compile(
    rf"(?P<lead>\b[a-z]+\s+)?(?P<items>(?:{_NUM}(?:\s*,\s*(?:and\s+|or\s+)?|\s+(?:and|or)\s+))+){_NUM}\s*(?P<unit>{_UNIT_RE})(?![a-z])")
_LIST_LEADS = {"radii", "radiuses", "spacings", "depths", "altitudes", "distances", "of", "at", "legs", "lengths",
               "both", "are", "be", "between"}


def _list_units(t: str) -> str:
    """ "radii of 10, 20 and 30 ft": the unit said once belongs to every number of the list, which is
    a list when it has three numbers or more, or follows a word that announces one ("radii of 10 and
    20 m", not "heading 045 and 100 m")."""
    def repl(m: re.Match) -> str:
        nums = re.findall(_NUM, m.group("items"))
        lead = (m.group("lead") or "").strip() in _LIST_LEADS
        if any(len(x) == 3 and x.startswith("0") for x in nums) or (
                (m.group("lead") or "").strip() == "at" and re.search(rf"{_NUM}\s*(?:{_UNIT_RE})\s*$", t[:m.start()])):
            return m.group(0)  # "150 m at 072, 150 m at 144 …": bearings, each after its leg's length
        last_joint = re.split(_NUM, m.group("items"))[-1]
        # "steer 030, 090 and 150, 50 m on each": a list ends with "and" before its last number
        if not lead and (len(nums) < 2 or not re.search(r"\b(?:and|or)\b", last_joint)):
            return m.group(0)
        unit = m.group("unit")
        items = re.sub(rf"(?<![\w.])({_NUM})(?![\w.])", lambda x: f"{x.group(1)} {unit}", m.group("items"))
        return (m.group("lead") or "") + items + m.group(0)[m.start("items") - m.start() + len(m.group("items")):]

    return _LIST_UNIT.sub(repl, t)


def _take_numbers(t: str, numbers: list[float], units: list[str]) -> str:
    def repl(m: re.Match) -> str:
        value = float(m.group("num"))
        unit = ""
        for i, (_, word, factor) in enumerate(_UNITS):
            if m.group(f"u{i}") is not None:
                unit = word
                if factor != 1.0:
                    value = round_converted(value * factor)
                break
        numbers.append(value)
        units.append(unit)
        return f" <n{len(numbers) - 1}> {unit} "

    return _NUMBER_WITH_UNIT.sub(repl, t)


def _canonical_words(t: str) -> tuple[list[str], list[str]]:
    # "north east" is northeast, but "north east south and west" is a list of four
    t = re.sub(r"\b(north|south)\s*(east|west)(?:erly|ward|wards)?\b(?!\s*,?\s*(?:and )?(?:north|south|east|west)\b)",
               r"\1\2", t)
    # "that westbound leg is the template for …", "the end of the westbound leg": a leg said already, by its
    # direction — a name, not a new leg
    t = re.sub(r"\b(?:(that|this|its)\s+(?:north|south|east|west|northeast|northwest|southeast|southwest)"
               r"(?:erly|ward|wards|bound)?|(the)\s+(?:north|south|east|west)(?:bound|ward))\s+(leg|transit)\b",
               lambda m: f"{m[1] or m[2]} {m[3]}", t)
    t = re.sub(r"\b(north|south|east|west)(?:erly|ward|wards|bound)\b", r"\1", t)
    # punctuation is kept this far only as a barrier: "100 m west, northwest 50 m" is two legs
    words = re.findall(r"<[np]\d+>|[a-z]+|\d+|[,;.:/()!?]", t)
    out: list[str] = []
    breaks: list[str] = []
    pending = ""
    i = 0
    while i < len(words):
        w = words[i]
        if w in ",;.:/()!?":
            # the strongest mark between two words is what the rule reader sees
            pending = max(pending, ";" if w in ";./!?" else ",", key=(",", ";").index) if pending else (
                ";" if w in ";./!?" else ",")
            i += 1
            continue
        breaks.append(pending)
        pending = ""
        # north north east -> nne, east south east -> ese
        if (w in _POINT_WORDS and i + 1 < len(words)
                and words[i + 1] in ("northeast", "northwest", "southeast", "southwest")):
            short = _POINT_WORDS[w] + "".join(_POINT_WORDS[x] for x in re.findall("north|south|east|west", words[i + 1]))
            if short in COMPASS_DEG:
                out.append(short)
                i += 2
                continue
        out.append(_ABBREV.get(w, w))
        i += 1
    return out, breaks


# after "right" these say it means "just" or "exactly" ("right back at", "right where it ends") ...
_RIGHT_ADVERB_NEXT = frozenset(["back", "where", "there", "here", "next", "away", "after", "before", "beside",
                                "alongside", "now", "into", "above", "below", "beneath", "behind"])
# ... and these do when a place follows them ("right over the wreck", "right on top of it")
_RIGHT_PLACE_NEXT = frozenset(["over", "around", "round", "on", "through", "along", "up", "down", "to"])


def _adverb_right(words: list[str], i: int) -> bool:
    nxt = words[i + 1:i + 3]
    if i > 0 and words[i - 1] in ("the", "to", "its", "her"):
        return False  # "survey lines to the right there": the side
    if i > 0 and words[i - 1] == "all":
        return True  # "all right"
    if nxt[:1] and nxt[0] in _RIGHT_ADVERB_NEXT:
        return True
    return len(nxt) == 2 and nxt[0] in _RIGHT_PLACE_NEXT and (nxt[1] in ("the", "top", "it", "its") or nxt[1].startswith("<p"))


def normalize(text: str) -> Normalized:
    """Normalise operator text for the model. Raises CoordinateError for malformed coordinates."""
    coords: list[tuple[float, float]] = []
    numbers: list[float] = []
    units: list[str] = []
    t = _prepare(repair(text))  # a speech recogniser's slips first ("and at <position>" is "end at")
    t = _take_coordinates(t, coords)
    t = _take_numbers(_list_units(t), numbers, units)
    slots: list[str] = []
    words = []
    canonical, breaks = _canonical_words(t)
    for i, w in enumerate(canonical):
        if w == "right" and _adverb_right(canonical, i):
            words.append("just")  # "end right back at the start", "right over the wreck": not a side
            continue
        if w in SLOT_WORDS:
            slots.append(w)
            w = f"<w{len(slots) - 1}>"
        words.append(w)
    return Normalized(words=words, numbers=numbers, coords=coords, slots=slots, units=units, breaks=breaks)
