"""The model-side target: a compact form of a mission built from placeholders.

    S <p0> Cr <n0> turns <n1> radius <n2> alt <w0> Mv <n3> dist <w1> Tr <n6> extent <n7> spacing <w2> E <p1>

Each command is its symbol, then its numbers in the order the text says them, each followed
by its role, then its word slots (compass point, side, direction), which the normaliser
filled from the text. Two literal words stand for what the operator left unsaid: ``single``
(one turn) and ``cw`` (a circle with no direction is clockwise). Putting each number first and
its role after it keeps every decision local: the model finds the next number by its
placeholder, then reads the role and the words from the text around it.

Every value is a placeholder the normaliser filled, so decoding cannot invent a digit.
``decode`` turns the model's tokens into a typed `Mission`; anything malformed is a
`CompactError`.
"""

from __future__ import annotations

import re

from shared.errors import W2WError
from shared.language import COMMANDS, FIELDS, CommandSpec, Mission, spec_of
from shared.language.commands import WORDS

from .normalize import COMPASS_DEG, Normalized

REJECT = "REJECT"
SYMBOLS = tuple(COMMANDS)
ROLES = tuple(dict.fromkeys(role for f in FIELDS.values() for role in f.compact_roles))
LITERALS = ("single", "cw")
_NUM = re.compile(r"<n(\d+)>$")
_PAIR = re.compile(r"<p(\d+)>$")
_SLOT = re.compile(r"<w(\d+)>$")
# Two values may be said as a word instead of a number: a bearing as a compass point, one turn
# as "single" (a literal, as is "cw" for a direction left unsaid).
_WORD_FOR = {"bearing_deg": frozenset(COMPASS_DEG), "turns": frozenset({"single"})}
# what a number said with a unit can be: "60 degrees" is a bearing, never an altitude; a number
# said without one may be anything
_SAID_IN = {"°": "deg", "m/s": "mps", "m": "m"}
_UNIT_ROLES = {said: {r for f in FIELDS.values() if _SAID_IN.get(f.unit) == said for r in f.compact_roles}
               for said in _SAID_IN.values()}


def _roles_of(spec: CommandSpec) -> set[str]:
    """The roles a command's numbers may take."""
    return {role for name in spec.args for role in FIELDS[name].compact_roles}


def _words_of(spec: CommandSpec) -> frozenset[str]:
    """The words a command may take: its word fields' and the words said for its numbers."""
    words: set[str] = set()
    for name, kind in spec.layout:
        words |= _WORD_FOR.get(name, frozenset())
        if kind in ("side", "direction"):
            words |= set(WORDS[kind])
    return frozenset(words)


class CompactError(W2WError):
    """The model's output is not a well-formed compact mission."""


def target_vocabulary(max_numbers: int, max_pairs: int, max_slots: int) -> list[str]:
    return ([REJECT, *SYMBOLS, *ROLES, *LITERALS] + [f"<n{i}>" for i in range(max_numbers)]
            + [f"<p{i}>" for i in range(max_pairs)] + [f"<w{i}>" for i in range(max_slots)])


def _split(tokens: list[str]) -> list[tuple[str, list[str]]]:
    commands: list[tuple[str, list[str]]] = []
    for tok in tokens:
        if tok in SYMBOLS:
            commands.append((tok, []))
        elif not commands:
            raise CompactError(f"output starts with {tok!r}, not a command")
        else:
            commands[-1][1].append(tok)
    return commands


def _number(tok: str, norm: Normalized) -> tuple[float, str]:
    """The value behind a number placeholder, and the unit it was said in."""
    k = int(_NUM.match(tok).group(1))
    if k >= len(norm.numbers):
        raise CompactError(f"{tok} refers to no number in the text")
    return norm.numbers[k], norm.units[k]


def _command(sym: str, body: list[str], norm: Normalized):
    spec = COMMANDS[sym]
    if spec.position:
        if len(body) != 1 or not _PAIR.match(body[0]):
            raise CompactError(f"{sym} takes one position, got {' '.join(body) or 'nothing'}")
        k = int(_PAIR.match(body[0]).group(1))
        if k >= len(norm.coords):
            raise CompactError(f"{body[0]} refers to no position in the text")
        lat, lon = norm.coords[k]
        return spec.model(lat_deg=lat, lon_deg=lon)
    roles: dict[str, float] = {}
    words: list[str] = []
    i = 0
    while i < len(body):
        tok = body[i]
        if _NUM.match(tok):
            if i + 1 >= len(body) or body[i + 1] not in ROLES:
                raise CompactError(f"{tok} in {sym} has no role after it")
            role = body[i + 1]
            if role not in _roles_of(spec):
                raise CompactError(f"{sym} has no {role}")
            if role in roles:
                raise CompactError(f"{sym} has two values for {role}")
            value, unit = _number(tok, norm)
            if unit in _UNIT_ROLES and role not in _UNIT_ROLES[unit]:
                raise CompactError(f"{tok} is said in {unit}, so it cannot be the {role} of {sym}")
            roles[role] = value
            i += 2
        elif _SLOT.match(tok):
            k = int(_SLOT.match(tok).group(1))
            if k >= len(norm.slots):
                raise CompactError(f"{tok} refers to no word in the text")
            words.append(norm.slots[k])
            i += 1
        elif tok in LITERALS:
            words.append(tok)
            i += 1
        else:  # a direction said only by the model, not the text
            raise CompactError(f"{sym} does not take {tok}")
    if "depth" in roles and "alt" in roles:
        raise CompactError(f"{sym} has both a depth and an altitude")
    z = ({"z_mode": "d", "z_m": roles["depth"]} if "depth" in roles else
         {"z_mode": "a", "z_m": roles["alt"]} if "alt" in roles else {})

    def word(allowed, what: str, default=None):
        found = [w for w in words if w in allowed]
        if len(found) > 1:
            raise CompactError(f"{sym} has more than one {what}: {' '.join(found)}")
        if not found and default is None:
            raise CompactError(f"{sym} lacks its {what}")
        return found[0] if found else default

    def need(role: str) -> float:
        if role not in roles:
            raise CompactError(f"{sym} lacks its {role}")
        return roles[role]

    stray = [w for w in words if w not in _words_of(spec)]
    if stray:
        raise CompactError(f"{sym} does not take {' '.join(stray)}")
    fields: dict[str, object] = {}
    for name, kind in spec.layout:
        if name in ("z_mode", "z_m"):
            continue
        if kind != "number":  # a word field (side, direction): always said, if only as a literal
            fields[name] = word(WORDS[kind], FIELDS[name].label)
            continue
        (role,) = FIELDS[name].compact_roles
        if name == "bearing_deg":
            compass = word(COMPASS_DEG, "compass point", default="")
            if compass and role in roles:
                raise CompactError(f"{sym} has both a compass point and a bearing")
            bearing = float(COMPASS_DEG[compass]) if compass else need(role)
            fields[name] = 0.0 if bearing == 360 else bearing
        elif name == "turns":
            single = "single" in words
            if single and role in roles:
                raise CompactError(f"{sym} has both a single turn and a number of turns")
            fields[name] = 1.0 if single else need(role)
        elif role in roles or spec.model.model_fields[name].is_required():
            fields[name] = need(role)
    if spec.z and not z and spec.arg_kind("z_mode") == "zmode_da":
        raise CompactError(f"{sym} lacks its depth or altitude")
    return spec.model(**fields, **z)


def decode(tokens: list[str], norm: Normalized) -> Mission:
    """Compact tokens (placeholders resolved against ``norm``) to a typed mission."""
    if not tokens:
        raise CompactError("empty output")
    if REJECT in tokens:
        raise CompactError("the text describes no mission")
    return Mission(commands=tuple(_command(sym, body, norm) for sym, body in _split(tokens)))


def _placeholder(value, pool: list, used: set[int], fits=lambda i: True) -> int | None:
    """The first unused placeholder holding ``value`` (one that ``fits`` if any does: "165 m
    bearing 165 deg" has two 165s); else the first used one; else None."""
    matches = [i for i, v in enumerate(pool) if _same(v, value)]
    matches = [i for i in matches if fits(i)] or matches
    for i in matches:
        if i not in used:
            used.add(i)
            return i
    return matches[0] if matches else None


def _same(a, b) -> bool:
    if isinstance(a, str):
        return a == b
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
    used_w: set[int] = set()
    out: list[str] = []

    def slot(word: str) -> str:
        k = _placeholder(word, norm.slots, used_w)
        if k is None:
            raise CompactError(f"the word {word!r} is not among the text's {norm.slots}")
        return f"<w{k}>"

    for c, m in zip(mission.commands, meta):
        spec = spec_of(c)
        out.append(c.kind)
        if spec.position:
            k = _placeholder((c.lat_deg, c.lon_deg), norm.coords, used_p)
            if k is None:
                raise CompactError(f"coordinate {c.lat_deg}, {c.lon_deg} not among {norm.coords}")
            out.append(f"<p{k}>")
            continue
        fields: list[tuple[str, float]] = []
        words: list[str] = []
        for name, kind in spec.layout:
            if name in ("z_mode", "z_m"):
                continue
            value = getattr(c, name)
            if kind != "number":  # a word field; a direction left unsaid is the literal "cw"
                words.append("cw" if m.get(f"{name}_implicit") else slot(value))
                continue
            (role,) = FIELDS[name].compact_roles
            if name == "bearing_deg" and m.get("bearing_word"):
                words.append(slot(m["bearing_word"]))
            elif name == "turns" and m.get("turns_implicit"):
                words.append("single")
            elif spec.model.model_fields[name].is_required() or m.get(f"{role}_given"):
                fields.append((role, value))
        if spec.z and c.z_mode != "n":
            fields.append(("depth" if c.z_mode == "d" else "alt", c.z_m))
        placed = []
        for role, value in fields:
            k = _placeholder(value, norm.numbers, used_n,
                             lambda i, role=role: role in _UNIT_ROLES.get(norm.units[i], {role}))
            if k is None:
                raise CompactError(f"{role} {value} is not among the text's numbers {norm.numbers}")
            placed.append((k, role))
        for k, role in sorted(placed):
            out += [f"<n{k}>", role]
        out += words
    return out
