"""Rings said as a set: "three rings with radii of 10, 20 and 30 m, the first two clockwise, the
last one anticlockwise, one lap each", "the inner ring once and the outer two twice each",
"alternating direction starting with clockwise", "the first 8 m in radius and each one 8 m wider
than the last".

The rule reader reads commands one clause at a time; a set of rings is told the other way round:
the radii first, then what each ring (or some of them) does. This reader takes such a description
whole — the clause with the rings and the clauses after it that only describe them — and gives
one circle per ring. It takes a description only when it accounts for every number in it; else it
gives nothing and the clause-by-clause reading stands.

What a clause says goes to the rings it speaks of, and the more particular word wins: a ring
picked out ("the last one anticlockwise") over the rings said in the clause ("twice at 15 m
radius"), over every ring ("one lap each", "all at 3 m altitude").
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from .normalize import Normalized

# nouns that count rings ("three rings"), and those that count turns ("two laps each")
RING_NOUNS = {"rings", "circles", "ripples", "radii", "radiuses"}
TURN_NOUNS = {"times", "turns", "turn", "laps", "lap", "revolutions", "revolution", "rounds", "round", "loops",
              "loop", "orbits", "orbit", "circuits", "passes"}
DEPTH_CUES = {"depth", "deep", "below", "beneath", "under", "down", "submerged"}
ALT_CUES = {"altitude", "above", "off", "bottom", "seabed", "seafloor", "floor", "bed", "agl", "clearance", "height"}
GROWING = {"wider", "bigger", "larger", "further", "farther", "more", "greater"}
# a multiple said beside the radius it gives: "one twice as wide (30 m)", "three times bigger each time"
MULTIPLIED = {"as", "bigger", "wider", "larger", "the"}
ORDINAL = {"first": 0, "sec": 1, "second": 1, "third": 2, "fourth": 3, "fifth": 4, "sixth": 5}
FROM_START = {"inner", "innermost", "smallest", "tightest"}
FROM_END = {"outer", "outermost", "largest", "biggest", "last", "final", "widest"}
OTHERS = {"other", "others", "rest", "remaining"}
EVERY = {"all", "every", "both", "them", "everything", "whole", "throughout", "each"}
# words that open the next ring of a told sequence: "… and after that twice more, still clockwise, at 50 m"
OPENERS = {"then", "after", "afterwards", "next", "followed"}
HEAD_WORDS = {"circle", "circles", "orbit", "orbits", "loop", "loops", "ring", "rings"}
# a ring's verb: two of them ("circle twice at 40 m and also circle at 80 m …, then loiter …") are
# commands said one after the other, which the clause-by-clause reading takes as they come
RING_VERBS = {"circle", "circles", "circling", "orbit", "orbits", "orbiting", "loop", "loops", "looping", "loiter",
              "loiters", "loitering"}
NOT_A_VERB_AFTER = {"the", "a", "an", "of", "this", "that", "each", "same", "first", "last", "final", "one", "thing"}
# which rings a thing is said of: ("all",), ("group", k), ("ids", [i, …]), ("from_end", n), ("middle",), ("rest",)
Whom = tuple[Any, ...]
# what was said: (how much it counts, of whom, role, value, number index or -1)
Said = tuple[int, Whom, str, float | str, int]
# how much a thing said counts: of every ring < of the rings its clause says < of a ring picked out
EVERYONE, OWN, PICKED = 0, 1, 2
TRAILING = -1  # said after a ring's clause: of that ring where other rings have theirs, else of every ring


@dataclass
class Ring:
    values: dict[str, float] = field(default_factory=dict)
    sources: dict[str, int] = field(default_factory=dict)
    direction: str | None = None
    doubts: list[str] = field(default_factory=list)


@dataclass
class _Clause:
    start: int
    stop: int
    soft: bool = False  # cut at a link word ("and …"), not at punctuation
    picked: Whom | None = None  # ("ids", [..]) | ("from_end", n) | ("middle",) | ("rest",)
    pick_word: str = ""  # the word that picked them: "first", "inner" …
    radii: list[tuple[float, int]] = field(default_factory=list)  # (radius, number index)
    said: list[tuple[str, float | str, int]] = field(default_factory=list)  # (role, value, number index)
    everyone: bool = False
    opens: bool = False
    bare_times: bool = False  # "loop it three times" with no "each": a count of turns, or of rings


@dataclass
class _Set:
    """What the whole description says besides its clauses."""

    count: int = 0  # rings counted ("three rings", "each of the 3 loops")
    step: tuple[float, int] | None = None  # "each one 8 m wider than the last", "growing by 10 m"
    upto: tuple[float, int] | None = None  # "from a 10 m radius out to 50 m"
    z_step: tuple[float, int] | None = None  # "each ring 2 m deeper than the one before"
    unitless: list[int] = field(default_factory=list)  # radii said without their unit
    alternating: bool = False
    ordered: bool = False  # "in that order", "respectively"
    used: set[int] = field(default_factory=set)
    # "loop it three times, with radii of 6, 12 and 18 m": turns said before the rings, as many as the
    # rings — a count of them more likely than each ring's turns, and said to be a guess
    maybe_count: list[Said] = field(default_factory=list)


def _num(w: str) -> int | None:
    return int(w[2:-1]) if w.startswith("<n") and w.endswith(">") else None


def _slot(w: str, norm: Normalized) -> str | None:
    return norm.slots[int(w[2:-1])] if w.startswith("<w") and w.endswith(">") else None


def _cuts(norm: Normalized, a: int, b: int) -> list[tuple[int, int, bool]]:
    """Word ranges of the description: cut at punctuation, before "then", and at a link word before
    what starts a new clause ("… and the outer two twice each", "… and then circle …")."""
    cuts: list[tuple[int, bool]] = [(a, False)]
    for j in range(a + 1, b):
        w, prev = norm.words[j], norm.words[j - 1]
        if norm.breaks[j]:
            cuts.append((j, False))
        elif w == "then" and prev != "and":
            cuts.append((j, True))
        elif prev == "and" and (w in ("the", "a", "an", "at", "then", "each") or w in ORDINAL or w in FROM_START
                                or w in FROM_END or w in HEAD_WORDS or _num(w) is not None) and cuts[-1][0] != j - 1:
            cuts.append((j - 1, True))
    ends = [c for c, _ in cuts[1:]] + [b]
    return [(x, y, soft) for (x, soft), y in zip(cuts, ends) if y > x]


def _small_count(norm: Normalized, words: list[str], k: int) -> int | None:
    """The number right after a picking word ("the first two", "the outer 2"), if it counts rings."""
    if k + 1 >= len(words):
        return None
    n = _num(words[k + 1])
    if n is None or norm.units[n] or not 1 <= norm.numbers[n] <= 8 or norm.numbers[n] != int(norm.numbers[n]) or words[k + 2:k + 3] and words[k + 2] in TURN_NOUNS:
        return None
    return n


def _picked(norm: Normalized, c: _Clause, words: list[str], whole: _Set) -> bool:
    """Which rings the clause picks out, if any; False where it picks in a way not understood."""
    def counted(n: int | None) -> int | None:  # how many the picking word picks ("the first two"), if said
        if n is None:
            return None
        whole.used.add(n)
        return int(norm.numbers[n])

    for k, w in enumerate(words):
        before = words[k - 1] if k else "the"
        if w in ORDINAL or w in FROM_START | FROM_END | OTHERS | {"middle"}:
            c.pick_word = w
        if w in ORDINAL and before in ("the", "a", "its", "then", "and", "with", "for"):
            many = counted(_small_count(norm, words, k))
            if many is not None and w != "first":
                return False
            c.picked = ("ids", list(range(many)) if many is not None else [ORDINAL[w]])
            return True
        if w in FROM_START | FROM_END:
            # "the inner two", and "the two inner ones once, the outer one twice"
            ahead = _small_count(norm, words, k) if before in ("the", "a", "and", "then", "but") else None
            behind = _small_count(norm, words, k - 2) if k > 1 and words[k - 2] == "the" else None
            if ahead is None and behind is None and before not in ("the", "a", "and", "then", "but"):
                continue
            many = counted(behind if behind is not None else ahead) or 1
            c.picked = ("ids", list(range(many))) if w in FROM_START else ("from_end", many)
            return True
        if (w == "middle" or w in OTHERS) and before == "the":
            counted(_small_count(norm, words, k))
            c.picked = ("middle",) if w == "middle" else ("rest",)  # "… the middle one …", "the other two …"
            return True
    return True


def _values(norm: Normalized, c: _Clause, words: list[str], whole: _Set) -> bool:
    """The clause's radii and what it says of rings; False where a number is not a ring's."""
    for k, w in enumerate(words):
        slot = _slot(w, norm)
        if slot is not None:
            if slot not in ("cw", "ccw"):
                return False  # a compass point or a side: not a ring's
            c.said.append(("dir", slot, -1))
            continue
        if w in ("shallower", "deeper", "higher", "lower") and not (k > 1 and words[k - 1] == "m" and _num(words[k - 2])
                                                                    is not None):
            return False  # "shallower still": no step said
        n = _num(w)
        if n is None or n in whole.used:
            continue
        after, before = words[k + 1:k + 5], words[max(0, k - 3):k]
        value = norm.numbers[n]
        if norm.units[n] == "m":
            after = after[1:] if after[:1] == ["m"] else after
            # a cue said before a number belongs to it unless it follows a number of its own ("6 m depth 10 m radius")
            before = before if not (len(before) > 2 and before[-2] == "m" and _num(before[-3]) is not None) else []
            if after[:1] in (["radius"], ["radii"], ["out"]):
                c.radii.append((value, n))
            elif set(after[:3]) & DEPTH_CUES or before[-2:] == ["depth", "of"] or before[-1:] == ["depth"]:
                c.said.append(("depth", value, n))
            elif set(after[:3]) & ALT_CUES or before[-2:] == ["altitude", "of"] or before[-1:] == ["altitude"]:
                c.said.append(("alt", value, n))
            elif after[:1] and after[0] in ("deeper", "shallower", "higher", "lower"):
                if not ({"than", "each", "every"} & set(words)):
                    return False  # "repeat it 5 m deeper": a ring said from another, not a set
                # "each ring 2 m deeper than the one before": the depth steps (an altitude, the other way)
                whole.z_step = (value if after[0] in ("deeper", "lower") else -value, n)
            elif after[:1] == ["apart"] or (before[-1:] == ["out"] and before[-2:-1] and before[-2] in (
                    "stepping", "step", "steps", "growing", "increasing", "moving")):
                whole.step = (value, n)  # "30 m apart starting at 30 m", "stepping out 10 m each time"
            elif after[:1] and after[0] in GROWING:
                if not ({"than", "each", "every"} & set(words)):
                    return False  # "repeat it 5 m wider": a ring said from another, not a set
                whole.step = (value, n)
            elif before[-1:] == ["by"] or after[:1] == ["steps"] or before[-2:] == ["steps", "of"]:
                whole.step = (value, n)
            elif before[-1:] == ["to"] and (c.radii or before[-3:-1] == ["out", "to"] or "out" in before):
                whole.upto = (value, n)
            else:
                c.radii.append((value, n))
        elif norm.units[n] == "":
            noun = after[0] if after else ""
            if noun == "times" and after[1:2] in (["that"], ["it"], ["this"]) or after[1:3] == ["the", "first"]:
                c.said.append(("times_first", value, n))  # "the second twice that, the third three times it"
            elif noun == "times" and after[1:2] and after[1] in MULTIPLIED:
                pass  # "twice as wide (30 m)": the radius is said beside it
            elif noun == "before" and before[-1:] == ["the"]:
                pass  # "5 m deeper than the one before"
            elif noun in TURN_NOUNS and after[1:3] == ["in", "total"]:
                whole.count = int(value)
            elif noun in RING_NOUNS and after[1:2] != ["each"] or (
                    _slot(noun, norm) in ("cw", "ccw") and after[1:2] and after[1] in RING_NOUNS) or (
                    noun in ("ring", "circle") and after[1:2] in (["ripple"], ["pattern"], ["set"])):
                whole.count = int(value)  # "three rings", "a two-ring ripple"
            elif noun in ("loops", "orbits", "circles", "rings") and before[-2:] == ["of", "the"]:
                whole.count = int(value)
            elif noun in TURN_NOUNS or noun in ("ring", "circle", "rings", "circles") and after[1:2] == ["each"] or (
                    _slot(noun, norm) in ("cw", "ccw") and after[1:2] and after[1] in TURN_NOUNS):
                c.said.append(("turns", value, n))
            elif before[-1:] == ["at"] and value >= 2:
                # "… then once at twenty, then once at thirty": a radius said without its unit, and said to be so
                c.radii.append((value, n))
                whole.unitless.append(n)
            else:
                return False
        else:
            return False  # a speed or a bearing: not a ring's
        whole.used.add(n)
    roles = [r for r, _, _ in c.said if r != "dir"]
    return len(roles) == len(set(roles)) and not ({"depth", "alt"} <= set(roles))


def read_rings(norm: Normalized, a: int, b: int, before: list[tuple[str, float, int]] | None = None) -> (
        tuple[list[Ring], set[int]] | None):
    """The rings described by ``norm.words[a:b]`` and the numbers used, or None where the words are
    not a description of two rings or more that this reader accounts for completely. ``before``: a
    depth or altitude said just before the description ("… and at 10 m depth do one lap each on …")."""
    words = norm.words
    verbs = [j for j in range(a, b) if words[j] in RING_VERBS and not (
        j > a and (words[j - 1] in NOT_A_VERB_AFTER or _num(words[j - 1]) is not None or words[j - 1] == "m"))]
    if len(verbs) > 1:
        return None
    whole = _Set()
    for role, value, source in before or ():
        if role == "count":  # "it should fly two | rings around the pile, …": counted before the set's words
            whole.count = int(value)
            whole.used.add(source)
    clauses: list[_Clause] = []
    for x, y, soft in _cuts(norm, a, b):
        c = _Clause(x, y, soft)
        words = norm.words[x:y]
        if not (_picked(norm, c, words, whole) and _values(norm, c, words, whole)):
            return None
        c.everyone = bool(set(words) & EVERY) or (soft and bool(clauses) and clauses[-1].everyone)
        c.opens = bool(set(words[:3]) & OPENERS)
        if c.picked is None and not (c.radii or c.everyone or c.opens) and clauses and clauses[-1].picked:
            c.picked = clauses[-1].picked  # "the inner one at 10 m radius, 2 m off the bottom; …": still that one
        c.bare_times = "times" in words and "each" not in words
        whole.alternating |= bool({"alternating", "alternate", "alternately"} & set(words))
        whole.ordered |= ("order" in words and "that" in words) or "respectively" in words
        clauses.append(c)
    got = _resolve(clauses, whole)
    if got is None:
        return None
    rings = got
    for role, value, source in before or ():
        if role in ("depth", "alt") and not any({"depth", "alt"} & r.values.keys() for r in rings):
            rings[0].values[role] = value
            rings[0].sources[role] = source
            whole.used.add(source)
    numbers = [n for n in (_num(w) for w in norm.words[a:b]) if n is not None]
    for r in rings:
        if r.sources.get("radius") in whole.unitless:
            r.doubts.append(f"{r.values['radius']:g} has no unit; read as the radius")
    return (rings, whole.used) if all(n in whole.used for n in numbers) else None


def _resolve(clauses: list[_Clause], whole: _Set) -> list[Ring] | None:
    rings: list[Ring] = []
    groups: list[list[int]] = []  # the rings each clause with radii said, by id
    says: list[Said] = []  # (weight, whom, role, value, source)
    free_dirs: list[str] = []  # directions said of no ring in particular, in order
    held: list[tuple[str, float | str, int]] = []  # said after "then", of the ring said next
    after_list = False
    for c in clauses:
        radii = c.radii
        if c.picked is not None and radii and c.picked == ("ids", [0]) and not c.said and c.pick_word == "first":
            c.picked = None  # "first at 10 m radius, then 20 m, then 30 m": a list's first item
        if c.picked is not None and radii and c.picked == ("from_end", 1) and not whole.count and rings:
            c.picked = None  # "… and a final 60 m ring with just one turn but counter-clockwise": one more
            c.everyone = False
        if c.picked is not None:
            if radii and (len(radii) != 1 or c.picked[0] == "rest" or len(_picked_ids(c.picked)) != 1):
                return None
            for value, n in radii:
                says.append((PICKED, c.picked, "radius", value, n))
            says += [(PICKED, c.picked, role, value, src) for role, value, src in c.said]
            after_list = False
            continue
        if radii:
            ids = list(range(len(rings), len(rings) + len(radii)))
            rings += [Ring(values={"radius": value}, sources={"radius": n}) for value, n in radii]
            if after_list and not c.said and not c.opens:
                groups[-1].extend(ids)  # "radii of 10 m, 20 m and 30 m": the list goes on
            else:
                groups.append(ids)  # "twice at 15 m, and once at 30 m": rings of their own
            whom: Whom = ("group", len(groups) - 1)
            says += [(OWN, whom, role, value, src) for role, value, src in held]
            held = []
            after_list = True
            for role, value, src in c.said:
                if role == "dir":
                    free_dirs.append(str(value)) if c.everyone or len(c.radii) > 1 else says.append(
                        (OWN, whom, role, value, src))
                else:
                    says.append((EVERYONE if c.everyone else OWN, whom if not c.everyone else ("all",), role, value, src))
            continue
        after_list = False
        if c.opens and not c.everyone and c.said and groups:
            held += c.said  # "… and after that twice more, still clockwise, at 50 m"
            continue
        if held and not c.everyone:
            held += c.said
            continue
        for role, value, src in c.said:
            if role == "dir":
                free_dirs.append(str(value))
            elif groups and not c.everyone:
                says.append((TRAILING, ("group", len(groups) - 1), role, value, src))
            else:
                says.append((EVERYONE, ("all",), role, value, src))
                if role == "turns" and c.bare_times and not groups:
                    whole.maybe_count.append(says[-1])
    if held and groups:
        says += [(OWN, ("group", len(groups) - 1), role, value, src) for role, value, src in held]
    elif held:
        return None
    return _rings(rings, groups, says, free_dirs, whole)


def _picked_ids(picked: Whom) -> list[int]:
    if picked[0] in ("ids", "from_end"):
        return picked[1] if picked[0] == "ids" else [-1] * picked[1]
    return [-1] if picked[0] == "middle" else [-1, -1]


def _rings(rings: list[Ring], groups: list[list[int]], says: list[Said], free_dirs: list[str], whole: _Set) -> (
        list[Ring] | None):
    """The rings, once it is known how many there are, with what was said of them."""
    n_rings = max(len(rings), whole.count, *(max(w[1]) + 1 for _, w, _, _, _ in says if w[0] == "ids"))
    radius_said = [s for s in says if s[2] == "radius"]
    if not rings:  # "the inner one at 10 m radius …; the middle one at 20 m …; the outer one at 30 m …"
        n_rings = max(n_rings, len(radius_said))
    if whole.step is not None and len(rings) >= 3 and whole.upto is None:
        # "starting at a 10 m radius and stepping out 10 m each time, so 10, 20, 30 and 40 m": the list says it
        if rings[0].values["radius"] == rings[1].values["radius"]:
            rings.pop(0)
            says[:] = [s for s in says if s[1] != ("group", 0) or len(groups) > 1]
        groups[:] = [list(range(len(rings)))]
        n_rings = max(len(rings), whole.count)
        whole.step = None
    if whole.step is not None or whole.upto is not None:
        if whole.step is None or len(rings) + len(radius_said) != 1:
            return None
        if not rings:  # "the first 8 m in radius and each one 8 m wider than the last"
            rings.append(Ring(values={"radius": float(radius_said[0][3])}, sources={"radius": radius_said[0][4]}))
            says.remove(radius_said[0])
            groups.append([0])
        r0 = rings[0].values["radius"]
        if whole.upto is not None:
            n_up = round((whole.upto[0] - r0) / whole.step[0]) + 1
            if whole.count and whole.count != n_up:
                return None
            n_rings = n_up
        rings += [Ring(values={"radius": r0 + i * whole.step[0]}) for i in range(1, n_rings)]
        groups[0] = list(range(n_rings))
    elif len(rings) == 1 and whole.count > 1 and not radius_said and any(s[0] == PICKED for s in says):
        # "each of the three loops … at a 15 m radius": one radius for them all
        rings += [Ring(values=dict(rings[0].values), sources=dict(rings[0].sources)) for _ in range(whole.count - 1)]
        groups[0] = list(range(whole.count))
    while len(rings) < n_rings:
        rings.append(Ring())
    for said in whole.maybe_count:
        if said[3] == n_rings and not whole.count and len(groups) == 1:  # one list: "…: 6, 12 and 18 m"
            says.remove(said)
            if not any(s[2] == "turns" for s in says):  # else the turns are said: "…, one turn each"
                for r in rings:
                    r.doubts.append(f"'{n_rings:g} times' read as the number of rings, not each ring's turns")
    if n_rings < 2 or (whole.count and whole.count != n_rings):
        return None
    for k, (weight, whom, role, value, source) in enumerate(says):
        if weight == TRAILING:
            # "turns 3, radius 25 m, at 5 m depth, then …, radius 50 m, at 10 m depth": each ring its own;
            # "… then cw at 36 m, one turn each, 7 m deep": all of them
            own = any(w in (OWN, TRAILING) and r == role and h != whom for w, h, r, _, _ in says)
            says[k] = (OWN, whom, role, value, source) if own else (EVERYONE, ("all",), role, value, source)
    z_said = [s[2] for s in says if s[0] == PICKED and s[2] in ("depth", "alt")]
    listed = {i for g in groups for i in g}
    for k, (weight, whom, role, value, source) in enumerate(says):
        ids = _whom(whom, n_rings, groups, set()) if weight == PICKED and role == "radius" else None
        if z_said and ids and set(ids) <= listed:
            # "radii of 25, 50 and 75 m: the inner one at 3 m altitude, the middle one at 6 m and …":
            # each ring has its radius; the length said of one, beside the others' altitudes, is its altitude
            says[k] = (weight, whom, z_said[0], value, source)
    picked_before: set[int] = set()
    for weight, whom, role, value, source in sorted(says, key=lambda s: s[0]):
        ids = _whom(whom, n_rings, groups, picked_before)
        if ids is None:
            return None
        for i in ids:
            if role != "times_first":
                _set(rings[i], role, value, source)
        if weight == PICKED and whom[0] != "rest":
            picked_before.update(ids)
    for _weight, whom, role, value, _source in says:
        if role == "times_first":  # "the first with a 25 m radius, the second twice that"
            if "radius" not in rings[0].values:
                return None
            for i in _whom(whom, n_rings, groups, set()) or ():
                rings[i].values["radius"] = rings[0].values["radius"] * float(value)
    if whole.z_step is not None:
        z0 = _z(rings[0])
        if z0 is None:
            return None
        sign = 1 if z0[0] == "depth" else -1
        for i, r in enumerate(rings):
            r.values.pop("depth", None)
            r.values.pop("alt", None)
            r.values[z0[0]] = z0[1] + sign * i * whole.z_step[0]
    if free_dirs:
        if whole.alternating:
            other = "ccw" if free_dirs[0] == "cw" else "cw"
            for i, r in enumerate(rings):
                r.direction = r.direction or (free_dirs[0] if i % 2 == 0 else other)
        elif len(set(free_dirs)) == 1 and not whole.ordered:
            for r in rings:
                r.direction = r.direction or free_dirs[0]
        elif len(free_dirs) == n_rings:
            for r, d in zip(rings, free_dirs):
                r.direction = d
        else:
            return None
    for prev, r in zip(rings, rings[1:]):
        # "once counter-clockwise at 8 m, then at 16 m, then at 24 m": as the ring before, but for its radius
        r.direction = r.direction or prev.direction
        if "turns" not in r.values and "turns" in prev.values:
            r.values["turns"] = prev.values["turns"]
    for prev_z, r in zip([_z(r) for r in rings], rings[1:]):
        if prev_z is not None and _z(r) == prev_z:
            r.values.pop(prev_z[0])  # "all at 9 m depth": from the first ring on, the others keep it
    return rings if all("radius" in r.values for r in rings) else None


def _z(ring: Ring) -> tuple[str, float] | None:
    return next(((role, ring.values[role]) for role in ("depth", "alt") if role in ring.values), None)


def _set(ring: Ring, role: str, value: float | str, source: int) -> None:
    if role == "dir":
        ring.direction = str(value)
        return
    if role in ("depth", "alt"):
        ring.values.pop("depth", None)
        ring.values.pop("alt", None)
    ring.values[role] = float(value)
    if source >= 0:
        ring.sources[role] = source


def _whom(whom: Whom, n_rings: int, groups: list[list[int]], picked_before: set[int]) -> list[int] | None:
    if whom[0] == "all" or (whom[0] == "group" and len(groups) == 1):
        return list(range(n_rings))
    if whom[0] == "group":
        return groups[whom[1]]
    if whom[0] == "ids":
        return whom[1] if max(whom[1]) < n_rings else None
    if whom[0] == "from_end":
        return list(range(n_rings - whom[1], n_rings)) if whom[1] < n_rings else None
    if whom[0] == "middle":
        return [n_rings // 2] if n_rings % 2 else None
    rest = [i for i in range(n_rings) if i not in picked_before]
    return rest or None
