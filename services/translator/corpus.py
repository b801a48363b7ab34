"""Seeded generator of (operator text, W2W mission) pairs, replacing the paper's GPT-4o step.

It samples a mission (lawnmower, polygon, ripple, spiral, mixed, short, and a few with values
the checks must refuse), then says it: typed or spoken style, every coordinate format, several
units, compass words or degrees, depth vs altitude, filler and politeness. The phrasings live
in `phrases.py`, one per line. Negative examples (chit-chat, garbage) carry no mission.
"""

from __future__ import annotations

import random
import re
from dataclasses import dataclass, field

from num2words import num2words

from shared.language import (COMMANDS, Adjust, Circle, End, Mission, Move, Spiral, Start, Track,
                             format_number, print_mission, round_converted)

from . import phrases as P
from .normalize import COMPASS_DEG

COMPASS_SAY: dict[str, list[str]] = {
    "north": ["north", "N", "due north", "northward"], "south": ["south", "S", "due south", "southward"],
    "east": ["east", "E", "due east", "eastward"], "west": ["west", "W", "due west", "westward"],
    "northeast": ["northeast", "north east", "north-east", "NE"], "northwest": ["northwest", "north west", "north-west", "NW"],
    "southeast": ["southeast", "south east", "south-east", "SE"], "southwest": ["southwest", "south west", "south-west", "SW"],
    "nne": ["north-northeast", "north northeast", "NNE", "north north east"], "ene": ["east-northeast", "ENE", "east north east"],
    "ese": ["east-southeast", "ESE", "east south east"], "sse": ["south-southeast", "SSE", "south south east"],
    "ssw": ["south-southwest", "SSW", "south south west"], "wsw": ["west-southwest", "WSW", "west south west"],
    "wnw": ["west-northwest", "WNW", "west north west"], "nnw": ["north-northwest", "NNW", "north north west"],
}
MAIN_POINTS = ["north", "south", "east", "west", "northeast", "northwest", "southeast", "southwest"]
# the commands a "mixed" mission is drawn from, with their weights (the order is the sampler's:
# changing it changes every corpus generated from a seed)
MIXED = (("Mv", 45), ("Az", 15), ("Cr", 15), ("Sp", 10), ("Tr", 15))

# unit: (factor to SI, typed spellings, spoken spellings)
LENGTH_UNITS = {
    "m": (1.0, ["m", "m", "meters", "metres", "meter", "m"], ["meters", "metres", "meter"]),
    "km": (1000.0, ["km", "kilometers", "kilometres"], ["kilometers", "kilometres"]),
    "ft": (0.3048, ["ft", "feet", "foot"], ["feet"]),
    "yd": (0.9144, ["yd", "yards", "yds"], ["yards"]),
    "nmi": (1852.0, ["nmi", "nautical miles", "NM"], ["nautical miles"]),
}
SPEED_UNITS = {
    "mps": (1.0, ["m/s", "meters per second", "metres per second", "mps", "m/s"], ["meters per second", "metres per second", "meter per second"]),
    "kn": (0.514444, ["knots", "kn", "kts", "knot", "kt"], ["knots", "knot"]),
}


@dataclass
class Example:
    text: str
    mission: Mission | None  # None: the text describes no mission (a reject)
    meta: list[dict] = field(default_factory=list)
    style: str = "typed"
    kind: str = "mixed"

    @property
    def tokens(self) -> str:
        return print_mission(self.mission) if self.mission is not None else ""


class _Say:
    """Renders values as an operator would write or say them."""

    def __init__(self, rng: random.Random, spoken: bool) -> None:
        self.rng, self.spoken = rng, spoken

    def number(self, v: float) -> str:
        text = format_number(v)
        if not self.spoken:
            return text
        neg = text.startswith("-")
        text = text.lstrip("-")
        whole, _, frac = text.partition(".")
        words = num2words(int(whole))
        if self.rng.random() < 0.5:
            words = words.replace(" and ", " ")
        words = words.replace("-", " ").replace(",", "")
        if frac:
            words += " point " + " ".join(num2words(int(ch)) for ch in frac)
        return ("minus " if neg else "") + words

    def unit(self, spellings: tuple[list[str], list[str]], value: float) -> str:
        typed, spoken = spellings
        word = self.rng.choice(spoken if self.spoken else typed)
        if value == 1 and word.endswith("s") and word not in ("m/s", "kts", "mps"):
            word = {"meters": "meter", "metres": "metre", "feet": "foot", "knots": "knot",
                    "yards": "yard", "kilometers": "kilometer", "kilometres": "kilometre",
                    "nautical miles": "nautical mile", "yds": "yd"}.get(word, word)
        joiner = "" if (not self.spoken and word in ("m", "km", "ft") and self.rng.random() < 0.25) else " "
        return f"{self.number(value)}{joiner}{word}"

    def coord(self, lat: float, lon: float) -> str:
        r = self.rng
        ns, ew = ("N" if lat >= 0 else "S"), ("E" if lon >= 0 else "W")
        if self.spoken:
            nsw = {"N": "north", "S": "south"}[ns]
            eww = {"E": "east", "W": "west"}[ew]
            form = r.random()
            if form < 0.7:
                return f"{self.number(abs(lat))} {nsw} {self.number(abs(lon))} {eww}"
            if form < 0.85:
                return f"latitude {self.number(lat)} longitude {self.number(lon)}"
            return f"{self.number(abs(lat))} degrees {nsw} {self.number(abs(lon))} degrees {eww}"
        a, b = format_number(abs(lat)), format_number(abs(lon))
        return r.choice([
            lambda: f"{a} {ns}, {b} {ew}", lambda: f"{a} {ns}, {b} {ew}", lambda: f"{a}° {ns}, {b}° {ew}",
            lambda: f"{a}{ns} {b}{ew}", lambda: f"{ns} {a}, {ew} {b}", lambda: f"{a} {ns} {b} {ew}",
            lambda: f"{a}° {ns} {b}° {ew}", lambda: f"{a}°{ns}, {b}°{ew}",
            lambda: f"latitude {format_number(lat)}, longitude {format_number(lon)}",
            lambda: f"lat {format_number(lat)} lon {format_number(lon)}",
            lambda: f"{format_number(lat)}, {format_number(lon)}", lambda: f"({format_number(lat)}, {format_number(lon)})",
            lambda: f"{a} {'north' if ns == 'N' else 'south'}, {b} {'east' if ew == 'E' else 'west'}",
        ])()


def _ddm(value: float) -> tuple[int, float]:
    d = int(abs(value))
    return d, round((abs(value) - d) * 60, 3)


class _Generator:
    def __init__(self, rng: random.Random) -> None:
        self.rng = rng

    # ---- values -------------------------------------------------------------------------
    def nice(self, lo: float, hi: float, decimals_p: float = 0.15) -> float:
        r = self.rng
        if r.random() < decimals_p:
            return round(r.uniform(lo, hi), r.choice([1, 1, 2]))
        v = r.uniform(lo, hi)
        step = r.choice([1, 5, 10, 10, 5, 1, 25, 50])
        return float(max(step, round(v / step) * step)) if hi >= step * 2 else float(round(v))

    def coordinate(self) -> tuple[float, float]:
        r = self.rng
        dec = r.choice([1, 2, 3, 4, 4, 4, 4, 5])
        return round(r.uniform(-72, 72), dec), round(r.uniform(-179.9, 179.9), dec)

    def near(self, lat: float, lon: float) -> tuple[float, float]:
        r = self.rng
        return (round(max(-89.0, min(89.0, lat + r.uniform(-0.01, 0.01))), 4),
                round(max(-179.99, min(179.99, lon + r.uniform(-0.01, 0.01))), 4))

    def length(self, say: _Say, lo_m: float, hi_m: float) -> tuple[float, str]:
        r = self.rng
        unit = r.choices(list(LENGTH_UNITS), weights=[80, 6, 8, 3, 3])[0]
        factor, *spell = LENGTH_UNITS[unit]
        if unit == "m":
            v = self.nice(lo_m, hi_m)
        elif unit == "km":
            v = round(r.uniform(max(0.1, lo_m / 1000), max(0.2, hi_m / 1000)), r.choice([1, 1, 2]))
        elif unit == "nmi":
            v = round(r.uniform(0.1, max(0.2, hi_m / 1852)), 1)
        else:
            v = self.nice(lo_m / factor, hi_m / factor)
        return round_converted(v * factor), say.unit(tuple(spell), v)

    def z_value(self, say: _Say, mode: str) -> tuple[float, str]:
        if self.rng.random() < 0.1:
            v = self.nice(3, 100 if mode == "d" else 30) if mode == "d" else float(self.rng.randint(4, 60))
            return round_converted(v * 0.3048), say.unit((["ft", "feet"], ["feet"]), v)
        v = self.nice(1, 120, 0.25) if mode == "d" else self.nice(1, 20, 0.3)
        return v, say.unit(LENGTH_UNITS["m"][1:], v)

    def speed(self, say: _Say) -> tuple[float, str]:
        r = self.rng
        if r.random() < 0.35:
            v = r.choice([1, 1.5, 2, 2.5, 3, 3.5, 4, 4.5, 5])
            return round_converted(v * 0.514444), say.unit(SPEED_UNITS["kn"][1:], v)
        v = r.choice([0.5, 0.8, 1, 1.2, 1.5, 2, 2.5, 0.7, 1.8, 3])
        return float(v), say.unit(SPEED_UNITS["mps"][1:], v)

    def turns(self, say: _Say, n: float) -> str:
        r = self.rng
        if n == 1 and r.random() < 0.5:
            forms = ["once", "one time", "one turn", "for one turn", "one full turn"]
            return r.choice(forms if say.spoken else forms + ["1 time", "for 1 turn"])
        if n == 2 and r.random() < 0.3:
            return "twice"
        num = say.number(n)
        forms = [f"{num} times", f"for {num} turns", f"{num} turns", f"{num} loops", f"for {num} loops", f"{num} full turns"]
        if not say.spoken:
            forms.append(f"x{format_number(n)}")
        text = r.choice(forms)
        for plural, single in (("one turns", "one turn"), ("1 turns", "1 turn"), ("one times", "one time"),
                               ("1 times", "1 time"), ("one loops", "one loop"), ("1 loops", "1 loop"),
                               ("one full turns", "one full turn"), ("1 full turns", "1 full turn")):
            text = text.replace(plural, single)
        return text

    # ---- commands -----------------------------------------------------------------------
    def compose(self, say: _Say, verb: str, attrs: list[str]) -> str:
        """A verb and its attribute phrases, usually shuffled: word order carries no meaning here."""
        r = self.rng
        attrs = [a for a in attrs if a]
        if r.random() < 0.7:
            r.shuffle(attrs)
        joins = P.ATTR_JOIN_SPOKEN if say.spoken else P.ATTR_JOIN_TYPED
        text = verb
        for i, a in enumerate(attrs):
            text += (" " if i == 0 else r.choice(joins)) + a
        return text.strip()

    def z_clause(self, say: _Say) -> tuple[dict, str]:
        mode = "d" if self.rng.random() < 0.6 else "a"
        value, spoken = self.z_value(say, mode)
        tpl = self.rng.choice(P.DEPTH_CLAUSE if mode == "d" else P.ALTITUDE_CLAUSE)
        return {"z_mode": mode, "z_m": value}, tpl.format(zv=spoken)

    def maybe_z(self, say: _Say, p_z: float) -> tuple[dict, str]:
        """A depth or altitude clause with probability ``p_z``, else none ("")."""
        return self.z_clause(say) if self.rng.random() < p_z else ({}, "")

    def _with_z(self, say: _Say, text: str, p_z: float) -> tuple[dict, str]:
        z, clause = self.maybe_z(say, p_z)
        # After the command, never before it: in speech without punctuation a clause in front
        # could belong to the command before just as well.
        return z, f"{text} {clause}" if clause else text

    def move(self, say: _Say, bearing_word: str | None = None, p_z: float = 0.2) -> tuple[Move, dict, str]:
        r = self.rng
        dist, d = self.length(say, 5, 2000)
        meta: dict = {}
        if bearing_word or r.random() < 0.7:
            word = bearing_word or r.choice(MAIN_POINTS * 3 + list(COMPASS_DEG))
            b_val = float(COMPASS_DEG[word])
            spelled = self.compass_words(say, word)
            plain = spelled.startswith("due ") or spelled.endswith("ward") or len(spelled) <= 3
            heading = "{b}" if plain else r.choice(P.MOVE_COMPASS_ATTR)
            templates = P.MOVE_COMPASS
            meta["bearing_word"] = word
        else:
            b_val = float(r.choice([r.randint(0, 359), r.randrange(0, 360, 5), r.randrange(0, 360, 15)]))
            spelled = self.bearing_words(say, b_val)
            heading, templates = r.choice(P.MOVE_BEARING_ATTR), P.MOVE_DEGREES
        extra: dict = {}
        speed_text = ""
        if r.random() < 0.25:
            speed, s = self.speed(say)
            extra["speed_mps"] = speed
            meta["speed_given"] = True
            speed_text = r.choice(P.SPEED_CLAUSE).format(s=s)
        z, z_text = self.maybe_z(say, p_z)
        if r.random() < 0.5:
            text = " ".join(x for x in (r.choice(templates).format(b=spelled, d=d).replace("due due", "due"),
                                        speed_text, z_text) if x)
        else:
            text = self.compose(say, r.choice(P.MOVE_VERB), [heading.format(b=spelled),
                                r.choice(P.MOVE_DISTANCE_ATTR).format(d=d), speed_text, z_text])
        return Move(bearing_deg=b_val, distance_m=dist, **extra, **z), meta, text

    def compass_words(self, say: _Say, word: str) -> str:
        spelled = self.rng.choice(COMPASS_SAY[word])
        if say.spoken:
            spelled = spelled.lower() if len(spelled) > 3 else {"n": "north", "s": "south", "e": "east", "w": "west"}.get(
                spelled.lower(), self.rng.choice([x for x in COMPASS_SAY[word] if len(x) > 3]).lower())
        return spelled

    def polygon_listed(self, say: _Say, words: list[str]) -> list[tuple]:
        """One verb for a list of legs ("move north 120 m, east 120 m and west 120 m"), perhaps with
        one depth for them all ("..., all at 3 m altitude"): it applies from the first leg on."""
        r = self.rng
        same = self.length(say, 10, 500) if r.random() < 0.4 else None
        legs = [(w, *(same or self.length(say, 10, 500))) for w in words]
        said = [r.choice(P.LEG_IN_LIST).format(b=self.compass_words(say, w), d=d) for w, _, d in legs]
        joins = P.LEG_JOIN_SPOKEN if say.spoken else P.LEG_JOIN_TYPED
        text = r.choice(P.LEG_LIST_VERB) + " " + said[0]
        for i, leg in enumerate(said[1:], 1):
            text += (r.choice(P.LEG_JOIN_LAST) if i == len(said) - 1 else r.choice(joins)) + leg
        z: dict = {}
        if r.random() < 0.5:
            z, clause = self.z_clause(say)
            text += r.choice(P.SHARED_Z).format(z=clause)
        return [(Move(bearing_deg=COMPASS_DEG[w], distance_m=dist, **(z if i == 0 else {})), {"bearing_word": w},
                 text if i == 0 else None) for i, (w, dist, _) in enumerate(legs)]

    def bearing_words(self, say: _Say, b: float) -> str:
        r = self.rng
        n = say.number(b)
        if say.spoken:  # always with "degrees": "heading sixty one point seven km" is ambiguous even to people
            if r.random() < 0.25:
                return " ".join(num2words(int(ch)) for ch in f"{int(b):03d}") + " degrees"
            return f"{n} degrees"
        three = f"{int(b):03d}"
        return r.choice([f"{n} degrees", f"{n}°", three, f"{three} degrees", f"{n} deg", n, f"{three}°"])

    def track(self, say: _Say) -> tuple[Track, dict, str]:
        r = self.rng
        spacing, sp = self.length(say, 5, 120)
        k = r.randint(1, 12)
        extent = round_converted(spacing * k) if r.random() < 0.5 else max(spacing, self.nice(spacing, spacing * 12))
        if extent != round_converted(spacing * k):
            _, ext = spacing, say.unit(LENGTH_UNITS["m"][1:], extent)
        else:
            ext = say.unit(LENGTH_UNITS["m"][1:], extent)
        side = r.choice(["left", "right"])
        if r.random() < 0.5:
            text = r.choice(P.TRACK).format(side=side, sp=sp, ext=ext)
            z, text = self._with_z(say, text, 0.15)
        else:
            z, z_text = self.maybe_z(say, 0.15)
            text = self.compose(say, r.choice(P.TRACK_VERB), [
                r.choice(P.TRACK_SIDE_ATTR).format(side=side), r.choice(P.TRACK_SPACING_ATTR).format(sp=sp),
                r.choice(P.TRACK_EXTENT_ATTR).format(ext=ext), z_text])
        return Track(side=side, spacing_m=spacing, extent_m=extent, **z), {}, text

    def adjust(self, say: _Say) -> tuple[Adjust, dict, str]:
        mode = "d" if self.rng.random() < 0.6 else "a"
        value, zv = self.z_value(say, mode)
        text = self.rng.choice(P.DEPTH_ADJUST if mode == "d" else P.ALTITUDE_ADJUST).format(zv=zv)
        return Adjust(z_mode=mode, z_m=value), {}, text

    def direction(self, say: _Say, d: str) -> str:
        if d == "cw":
            return self.rng.choice(["clockwise", "clockwise", "cw"] if not say.spoken else ["clockwise"])
        opts = ["counterclockwise", "counter-clockwise", "anticlockwise", "ccw", "counter clockwise"]
        return self.rng.choice(opts if not say.spoken else ["counterclockwise", "counter clockwise", "anticlockwise", "anti clockwise"])

    def circle_like(self, say: _Say, spiral: bool, radius: float | None = None,
                    direction: str | None = None, bad_turns: bool = False) -> tuple:
        r = self.rng
        direction = direction or r.choice(["cw", "ccw"])
        if radius is None:
            radius = self.nice(5, 200) if spiral else self.nice(5, 150)
        rtext = say.unit(LENGTH_UNITS["m"][1:], radius)
        turns = 0.0 if bad_turns else float(r.choices([1, 2, 3, 4, 5, 6], weights=[40, 25, 15, 10, 6, 4])[0])
        meta: dict = {}
        if r.random() < 0.5:
            return self.circle_composed(say, spiral, radius, rtext, direction, turns)
        if not spiral and direction == "cw" and r.random() < 0.12:  # unsaid direction: clockwise
            text = r.choice(P.CIRCLE_NO_DIRECTION).format(t=self.turns(say, turns), r=rtext)
            meta["direction_implicit"] = True
        elif spiral:
            text = r.choice(P.SPIRAL).format(dir=self.direction(say, direction), t=self.turns(say, turns), r=rtext)
        elif turns == 1 and r.random() < 0.2:
            text = r.choice(P.CIRCLE_NO_TURNS).format(dir=self.direction(say, direction), r=rtext)
            meta["turns_implicit"] = True
        else:
            text = r.choice(P.CIRCLE).format(dir=self.direction(say, direction), t=self.turns(say, turns), r=rtext)
        if turns == 1 and re.search(r"\b(one|1|a) (full )?(turn|time|loop)\b|\bonce\b", text) is None and "turns_implicit" not in meta:
            meta["turns_implicit"] = "once" not in text and not re.search(r"\b1\b", text)
        cls = Spiral if spiral else Circle
        z, text = self._with_z(say, text, 0.3)
        return cls(turns=turns, radius_m=radius, direction=direction, **z), meta, text

    def circle_composed(self, say: _Say, spiral: bool, radius: float, rtext: str, direction: str,
                        turns: float) -> tuple:
        r = self.rng
        meta: dict = {}
        dir_text = r.choice(P.DIRECTION_ATTR).format(dir=self.direction(say, direction))
        if direction == "cw" and r.random() < 0.15:  # unsaid direction: clockwise
            dir_text = ""
            meta["direction_implicit"] = True
        verb = r.choice(P.SPIRAL_VERB if spiral else P.CIRCLE_VERB)
        if turns == 1:
            turns_text = r.choice(P.ONE_TURN_ATTR) if r.random() < 0.6 else ""
            if not re.search(r"\b(one|once)\b", turns_text):
                meta["turns_implicit"] = True
        elif not spiral and r.random() < 0.2:
            verb, turns_text = r.choice(P.CIRCLE_COUNTED).format(k=say.number(turns)), ""
        else:
            turns_text = r.choice(P.TURNS_ATTR).format(n=say.number(turns))
        z, z_text = self.maybe_z(say, 0.3)
        radius_text = r.choice(P.SPIRAL_RADIUS_ATTR if spiral else P.CIRCLE_RADIUS_ATTR).format(r=rtext)
        text = self.compose(say, verb, [dir_text, turns_text, radius_text, z_text])
        cls = Spiral if spiral else Circle
        return cls(turns=turns, radius_m=radius, direction=direction, **z), meta, text

    def say_command(self, say: _Say, kind: str) -> tuple:
        """One command of the registry's, said the generator's way (a new command adds its own)."""
        sayers = {"Mv": self.move, "Az": self.adjust, "Tr": self.track,
                  "Cr": lambda s: self.circle_like(s, False), "Sp": lambda s: self.circle_like(s, True)}
        return sayers[kind](say)

    # ---- missions -----------------------------------------------------------------------
    def middle(self, say: _Say, kind: str) -> list[tuple]:
        r = self.rng
        out: list[tuple] = []
        if kind == "lawnmower":
            if r.random() < 0.4:
                out.append(self.adjust(say))
            for _ in range(r.choice([1, 1, 1, 2])):
                out.append(self.move(say))
                if r.random() < 0.2:
                    out.append(self.adjust(say))
                out.append(self.track(say))
        elif kind == "polygon":
            if r.random() < 0.3:
                out.append(self.adjust(say))
            k = r.randint(3, 8)
            if k == 4 and r.random() < 0.25:
                return out + self.polygon_distributive(say)
            start = r.choice(MAIN_POINTS)
            names = list(COMPASS_DEG)
            step = r.choice([2, 4, 4, -4, 8, -8])
            if r.random() < 0.2:
                return out + self.polygon_listed(say, [names[(names.index(start) + i * step) % 16] for i in range(k)])
            for i in range(k):
                word = names[(names.index(start) + i * step) % 16] if r.random() < 0.8 else None
                out.append(self.move(say, bearing_word=word, p_z=0.1))
        elif kind == "ripple":
            if r.random() < 0.4:
                out.append(self.move(say))
            k = r.randint(2, 5)
            base = self.nice(5, 40)
            radii = [round(base * (i + 1), 2) for i in range(k)]
            d = r.choice(["cw", "ccw"])
            if r.random() < 0.3:
                return out + self.ripple_distributive(say, radii, d)
            for rad in radii:
                out.append(self.circle_like(say, False, rad, d if r.random() < 0.8 else None))
        elif kind == "spiral":
            if r.random() < 0.4:
                out.append(self.adjust(say))
            if r.random() < 0.5:
                out.append(self.move(say))
            out.append(self.circle_like(say, True))
            if r.random() < 0.3:
                out.append(self.adjust(say))
        elif kind == "short":
            out.append(self.move(say, p_z=0.4))
        elif kind == "bad":
            out.append(self.move(say))
            choice = r.random()
            if choice < 0.5:
                out.append(self.circle_like(say, r.random() < 0.5, bad_turns=True))
            else:
                dist, d = self.length(say, 5, 500)
                word = r.choice(MAIN_POINTS)
                text = r.choice(P.MOVE_COMPASS).format(b=word, d=f"-{d}" if not say.spoken else f"minus {d}")
                out.append((Move(bearing_deg=COMPASS_DEG[word], distance_m=-dist), {"bearing_word": word}, text))
        else:  # mixed
            n = r.randint(1, 12)
            has_leg = False
            for _ in range(n):
                # a command that repeats a leg is picked only once there is one
                weights = [0 if COMMANDS[kind].needs_leg and not has_leg else w for kind, w in MIXED]
                pick = r.choices([kind for kind, _ in MIXED], weights=weights)[0]
                out.append(self.say_command(say, pick))
                has_leg = has_leg or COMMANDS[pick].sets_leg
        return out

    def ripple_distributive(self, say: _Say, radii: list[float], d: str) -> list[tuple]:
        r = self.rng
        unit = r.choice(LENGTH_UNITS["m"][2] if say.spoken else ["m", "meters", "m"])
        each = r.random() < 0.3  # "10 m, 20 m and 30 m"
        nums = [say.number(x) + (f" {unit}" if each else "") for x in radii]
        rs = r.choice(P.RADII_LIST_JOIN).join(nums[:-1]) + r.choice(P.RADII_LIST_LAST) + nums[-1]
        rs += "" if each else f" {unit}"
        if r.random() < 0.25:  # "circle clockwise at 10 m radius, then at 20 m, then at 30 m, once each"
            first = say.unit(LENGTH_UNITS["m"][1:], radii[0])
            rest = "".join(r.choice(P.RIPPLE_AGAIN).format(r=say.unit(LENGTH_UNITS["m"][1:], x)) for x in radii[1:])
            text = r.choice(P.RIPPLE_FIRST).format(dir=self.direction(say, d), r=first) + rest + r.choice(P.RIPPLE_EACH)
            return [(Circle(turns=1.0, radius_m=x, direction=d), {"turns_implicit": True}, text if i == 0 else None)
                    for i, x in enumerate(radii)]
        tpl = r.choice(P.RIPPLE_DISTRIBUTIVE + P.RIPPLE_DISTRIBUTIVE_MORE)
        t_text = self.turns(say, 1.0) if "{t}" in tpl else ""
        text = tpl.format(dir=self.direction(say, d), t=t_text, rs=rs, k=say.number(len(radii)))
        implicit = "{t}" not in tpl
        items = []
        for i, rad in enumerate(radii):
            items.append((Circle(turns=1.0, radius_m=rad, direction=d), {"turns_implicit": implicit},
                          text if i == 0 else None))
        return items

    def polygon_distributive(self, say: _Say) -> list[tuple]:
        r = self.rng
        start = r.randrange(4)
        words = [["north", "east", "south", "west"][(start + i * r.choice([1, -1]) ) % 4] for i in range(4)]
        words = list(dict.fromkeys(words)) if len(set(words)) == 4 else ["north", "east", "south", "west"]
        dist, d = self.length(say, 10, 500)
        bs = ", ".join(words[:-1]) + f" and {words[-1]}"
        text = r.choice(P.POLYGON_DISTRIBUTIVE).format(bs=bs, d=d)
        return [(Move(bearing_deg=COMPASS_DEG[w], distance_m=dist), {"bearing_word": w}, text if i == 0 else None)
                for i, w in enumerate(words)]

    def mission(self, spoken: bool) -> Example:
        r = self.rng
        say = _Say(r, spoken)
        kind = r.choices(["lawnmower", "polygon", "ripple", "spiral", "mixed", "short", "bad"],
                         weights=[18, 16, 14, 12, 30, 8, 2])[0]
        lat, lon = self.coordinate()
        if kind == "bad" and r.random() < 0.4:
            lat = float(r.randint(91, 99)) * (1 if r.random() < 0.5 else -1)
        if not spoken and r.random() < 0.12:
            ddm = [_ddm(lat), _ddm(lon)]
            lat = round((ddm[0][0] + ddm[0][1] / 60) * (1 if lat >= 0 else -1), 7)
            lon = round((ddm[1][0] + ddm[1][1] / 60) * (1 if lon >= 0 else -1), 7)
            fmt = lambda v, h: f"{h} {_ddm(v)[0]}° {_ddm(v)[1]:06.3f}'"
            start_c = f"{fmt(lat, 'N' if lat >= 0 else 'S')}, {fmt(lon, 'E' if lon >= 0 else 'W')}"
        else:
            start_c = say.coord(lat, lon)
        items = [(Start(lat_deg=lat, lon_deg=lon), {}, r.choice(P.START).format(c=start_c))]
        items += self.middle(say, kind)
        if kind in ("ripple", "polygon") and r.random() < 0.5 or r.random() < 0.1:
            if r.random() < 0.3:
                items.append((End(lat_deg=lat, lon_deg=lon), {}, r.choice(P.END_AT_START)))
            else:
                items.append((End(lat_deg=lat, lon_deg=lon), {}, r.choice(P.END).format(c=say.coord(lat, lon))))
        else:
            elat, elon = self.near(lat, lon)
            items.append((End(lat_deg=elat, lon_deg=elon), {}, r.choice(P.END).format(c=say.coord(elat, elon))))
        parts = [t for _, _, t in items if t is not None]
        parts[1:-1] = [(r.choice(P.COMMAND_LEAD) if r.random() < 0.08 else "") + t for t in parts[1:-1]]
        joins = P.CONNECT_SPOKEN if spoken else P.CONNECT_TYPED
        text = parts[0]
        for p in parts[1:]:
            text += r.choice(joins) + p
        text = r.choice(P.PREFIX) + text + r.choice(P.SUFFIX)
        text = self.surface(text, spoken)
        return Example(text=text, mission=Mission(commands=tuple(c for c, _, _ in items)),
                       meta=[m for _, m, _ in items], style="spoken" if spoken else "typed", kind=kind)

    def surface(self, text: str, spoken: bool) -> str:
        r = self.rng
        if spoken:
            text = re.sub(r"[^\w\s'-]", " ", text.lower()).replace("-", " ")
            return re.sub(r"\s+", " ", text).strip()
        if r.random() < 0.7:
            text = re.sub(r"(^|[.!?]\s+)([a-z])", lambda m: m.group(1) + m.group(2).upper(), text)
        if r.random() < 0.6 and not text.endswith("."):
            text += "."
        if r.random() < 0.03:
            text = text.upper()
        return text

    def reject(self, spoken: bool) -> Example:
        r = self.rng
        say = _Say(r, spoken)
        pick = r.random()
        if pick < 0.45:
            text = r.choice(P.CHITCHAT)
        elif pick < 0.65:
            text = f"{r.choice(['how deep is it at', 'is there traffic near', 'show me', 'what is at', 'mark', 'the buoy is at', 'weather at'])} {say.coord(*self.coordinate())}"
        elif pick < 0.85:
            pool = " ".join(P.MOVE_COMPASS + P.CIRCLE + P.CHITCHAT).replace("{", " ").replace("}", " ").split()
            text = " ".join(r.choice(pool) for _ in range(r.randint(2, 12)))
        else:
            text = "".join(r.choice("@#[]{}:;!?*&^%$ 0123456789abcxyz") for _ in range(r.randint(3, 40)))
        text = (r.choice(P.PREFIX) + text + r.choice(P.SUFFIX)).strip()
        return Example(text=self.surface(text, spoken) or "?", mission=None, style="spoken" if spoken else "typed",
                       kind="reject")


def to_case(ex: Example, case_id: str) -> dict:
    """An example in the evaluation-file format; a mission the language refuses expects an error."""
    from shared.language import validate_mission

    valid = ex.mission is not None and not any(i.level == "error" for i in validate_mission(ex.mission))
    return {"id": case_id, "kind": ex.kind if valid else "reject", "style": ex.style, "text": ex.text,
            "expect": [ex.tokens] if valid else []}


def generate(n: int, seed: int = 0, reject_rate: float = 0.06, spoken_rate: float = 0.45):
    """Yield ``n`` examples, the same ones for the same seed."""
    rng = random.Random(seed)
    gen = _Generator(rng)
    for _ in range(n):
        spoken = rng.random() < spoken_rate
        yield gen.reject(spoken) if rng.random() < reject_rate else gen.mission(spoken)
