"""The model-side target: a compact form of a mission built from placeholders.

    S <p0> Cr 1 <n1> cw a <n2> Mv south <n3> Tr left <n7> <n6> E <p1>

Every value is a placeholder the normaliser filled (or a compass word, or the literal 1 for
an unspoken single turn), so decoding cannot invent a digit. ``decode`` turns the model's
tokens back into a typed `Mission`; anything malformed is a `CompactError`.
"""

from __future__ import annotations

import re

from shared.language import Adjust, Circle, End, Mission, Move, Spiral, Start, Track, W2WError

from .normalize import COMPASS_DEG, Normalized

REJECT = "REJECT"
SYMBOLS = ("S", "E", "Mv", "Tr", "Az", "Cr", "Sp")
WORD_TOKENS = ("left", "right", "cw", "ccw", "d", "a", "1")
_NUM = re.compile(r"<n(\d+)>$")
_PAIR = re.compile(r"<p(\d+)>$")


class CompactError(W2WError):
    """The model's output is not a well-formed compact mission."""


def target_vocabulary(max_numbers: int, max_pairs: int) -> list[str]:
    return ([REJECT, *SYMBOLS, *WORD_TOKENS, *COMPASS_DEG]
            + [f"<n{i}>" for i in range(max_numbers)] + [f"<p{i}>" for i in range(max_pairs)])


class _Reader:
    def __init__(self, tokens: list[str], norm: Normalized) -> None:
        self.tokens, self.norm, self.i = tokens, norm, 0

    def peek(self) -> str | None:
        return self.tokens[self.i] if self.i < len(self.tokens) else None

    def next(self, what: str) -> str:
        tok = self.peek()
        if tok is None:
            raise CompactError(f"output ends where {what} was expected")
        self.i += 1
        return tok

    def number(self, what: str) -> float:
        tok = self.next(what)
        m = _NUM.match(tok)
        if not m:
            raise CompactError(f"expected a number for {what}, got {tok!r}")
        k = int(m.group(1))
        if k >= len(self.norm.numbers):
            raise CompactError(f"{tok} for {what} refers to no number in the text")
        return self.norm.numbers[k]

    def pair(self, what: str) -> tuple[float, float]:
        tok = self.next(what)
        m = _PAIR.match(tok)
        if not m or int(m.group(1)) >= len(self.norm.coords):
            raise CompactError(f"expected a coordinate from the text for {what}, got {tok!r}")
        return self.norm.coords[int(m.group(1))]

    def word(self, allowed: tuple[str, ...], what: str) -> str:
        tok = self.next(what)
        if tok not in allowed:
            raise CompactError(f"expected {' or '.join(allowed)} for {what}, got {tok!r}")
        return tok

    def bearing(self) -> float:
        tok = self.peek()
        if tok in COMPASS_DEG:
            self.i += 1
            return float(COMPASS_DEG[tok])
        value = self.number("bearing")
        return 0.0 if value == 360 else value

    def turns(self) -> float:
        if self.peek() == "1":
            self.i += 1
            return 1.0
        return self.number("turns")

    def z(self) -> dict:
        if self.peek() in ("d", "a"):
            mode = self.next("z-mode")
            return {"z_mode": mode, "z_m": self.number("depth/altitude")}
        return {}

    def optional_number(self) -> float | None:
        tok = self.peek()
        return self.number("speed") if tok is not None and _NUM.match(tok) else None


def decode(tokens: list[str], norm: Normalized) -> Mission:
    """Compact tokens (placeholders resolved against ``norm``) to a typed mission."""
    if not tokens:
        raise CompactError("empty output")
    if tokens == [REJECT]:
        raise CompactError("the text describes no mission")
    r = _Reader(tokens, norm)
    commands = []
    while r.peek() is not None:
        sym = r.word(SYMBOLS, "a command")
        if sym in ("S", "E"):
            lat, lon = r.pair(sym)
            commands.append((Start if sym == "S" else End)(lat_deg=lat, lon_deg=lon))
        elif sym == "Mv":
            bearing = r.bearing()
            dist = r.number("distance")
            speed = r.optional_number()
            extra = {"speed_mps": speed} if speed is not None else {}
            commands.append(Move(bearing_deg=bearing, distance_m=dist, **extra, **r.z()))
        elif sym == "Tr":
            side = r.word(("left", "right"), "track side")
            commands.append(Track(side=side, spacing_m=r.number("spacing"), extent_m=r.number("extent"), **r.z()))
        elif sym == "Az":
            mode = r.word(("d", "a"), "z-mode")
            commands.append(Adjust(z_mode=mode, z_m=r.number("depth/altitude")))
        else:
            turns = r.turns()
            radius = r.number("radius")
            direction = r.word(("cw", "ccw"), "direction")
            cls = Circle if sym == "Cr" else Spiral
            commands.append(cls(turns=turns, radius_m=radius, direction=direction, **r.z()))
    return Mission(commands=tuple(commands))


def _placeholder(value: float, pool: list[float], used: set[int], prefix: str) -> str | None:
    """The first unused placeholder holding ``value``; else the first used one; else None."""
    matches = [i for i, v in enumerate(pool) if _same(v, value)]
    for i in matches:
        if i not in used:
            used.add(i)
            return f"<{prefix}{i}>"
    return f"<{prefix}{matches[0]}>" if matches else None


def _same(a, b) -> bool:
    if isinstance(a, tuple):
        return all(abs(x - y) <= 1e-7 for x, y in zip(a, b))
    return abs(a - b) <= 1e-9 * max(1.0, abs(b))


def encode(mission: Mission, meta: list[dict], norm: Normalized) -> list[str]:
    """Compact target for a generated mission, its values aligned to the text's placeholders.

    ``meta[i]`` says how command i was spoken: ``bearing_word`` (a compass word, or None when
    spoken as a number), ``turns_implicit``, ``speed_given``. Raises CompactError when a value
    cannot be found in the normalised text (a generator bug worth knowing about).
    """
    used_n: set[int] = set()
    used_p: set[int] = set()
    out: list[str] = []

    def num(value: float, what: str) -> str:
        ph = _placeholder(value, norm.numbers, used_n, "n")
        if ph is None:
            raise CompactError(f"{what} {value} is not among the text's numbers {norm.numbers}")
        return ph

    for c, m in zip(mission.commands, meta):
        out.append(c.kind)
        if c.kind in ("S", "E"):
            ph = _placeholder((c.lat_deg, c.lon_deg), norm.coords, used_p, "p")
            if ph is None:
                raise CompactError(f"coordinate {c.lat_deg}, {c.lon_deg} not among {norm.coords}")
            out.append(ph)
            continue
        if c.kind == "Mv":
            out.append(m["bearing_word"] if m.get("bearing_word") else num(c.bearing_deg, "bearing"))
            out.append(num(c.distance_m, "distance"))
            if m.get("speed_given"):
                out.append(num(c.speed_mps, "speed"))
        elif c.kind == "Tr":
            out += [c.side, num(c.spacing_m, "spacing"), num(c.extent_m, "extent")]
        elif c.kind == "Az":
            out += [c.z_mode, num(c.z_m, "z")]
            continue
        elif c.kind in ("Cr", "Sp"):
            out.append("1" if m.get("turns_implicit") else num(c.turns, "turns"))
            out += [num(c.radius_m, "radius"), c.direction]
        if c.z_mode != "n":
            out += [c.z_mode, num(c.z_m, "z")]
    return out
