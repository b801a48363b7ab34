"""Parse the canonical W2W token string and print a mission back in canonical form."""

from __future__ import annotations

import math
import re
from typing import Iterable

from pydantic import ValidationError

from .commands import COMMAND_TYPES, COMMANDS, SYMBOL_ALIASES, WORDS, ArgKind, Command, Mission
from .errors import ParseError
from .numbers import format_number

_NUMBER = re.compile(r"-?(?:\d+(?:\.\d*)?|\.\d+)(?:[eE][-+]?\d+)?")
_WORD = re.compile(r"[A-Za-z]+")
_SPACE = re.compile(r"\s*")


class _Scanner:
    def __init__(self, text: str) -> None:
        self.text = text
        self.pos = 0

    def skip_space(self) -> None:
        self.pos = _SPACE.match(self.text, self.pos).end()  # type: ignore[union-attr]  # \s* always matches

    def at_end(self) -> bool:
        return self.pos >= len(self.text)

    def found(self) -> str:
        if self.at_end():
            return "end of input"
        return repr(self.text[self.pos : self.pos + 12])

    def fail(self, expected: str) -> ParseError:
        return ParseError(f"expected {expected}, found {self.found()}", self.pos, self.text)

    def expect(self, literal: str, what: str | None = None) -> None:
        self.skip_space()
        if not self.text.startswith(literal, self.pos):
            raise self.fail(what or repr(literal))
        self.pos += len(literal)

    def match(self, pattern: re.Pattern[str]) -> str | None:
        self.skip_space()
        m = pattern.match(self.text, self.pos)
        if not m:
            return None
        self.pos = m.end()
        return m.group(0)


def _parse_number(sc: _Scanner, what: str) -> float:
    sc.skip_space()
    start = sc.pos
    text = sc.match(_NUMBER)
    if text is None or (not sc.at_end() and (sc.text[sc.pos].isalnum() or sc.text[sc.pos] == "_")):
        sc.pos = start
        raise sc.fail(f"a number for {what}")
    value = float(text)
    if not math.isfinite(value):
        raise ParseError(f"number {text} for {what} is out of range", start, sc.text)
    return value


def _parse_word(sc: _Scanner, kind: ArgKind, what: str) -> str:
    start = sc.pos
    word = sc.match(_WORD)
    allowed = WORDS[kind]
    if word not in allowed:
        sc.pos = start
        sc.skip_space()
        raise sc.fail(f"{' or '.join(repr(w) for w in allowed)} for {what}")
    return word


def _parse_command(sc: _Scanner) -> Command:
    sc.expect("[", "'[' to open a command")
    sc.skip_space()
    sym_pos = sc.pos
    word = sc.match(_WORD)
    symbol = SYMBOL_ALIASES.get(word or "", word)
    if symbol not in COMMANDS:
        sc.pos = sym_pos
        raise sc.fail(f"a command symbol ({', '.join(COMMANDS)})")
    sc.expect(":", f"':' after {symbol}")
    fields: dict[str, object] = {"kind": symbol}
    z_mode = None
    for i, (name, kind) in enumerate(COMMANDS[symbol].layout):
        if i:
            sc.expect(",", f"',' before {name} of {symbol}")
        what = f"{name} of {symbol}"
        if kind == "number":
            fields[name] = _parse_number(sc, what)
        elif kind == "z":
            if z_mode == "n":
                _parse_word_exact(sc, "n", f"{what} ('n' because z-mode is 'n')")
                fields[name] = None
            else:
                fields[name] = _parse_number(sc, what)
        else:
            fields[name] = _parse_word(sc, kind, what)
            if kind.startswith("zmode"):
                z_mode = fields[name]
    sc.expect("]", f"']' to close {symbol}")
    try:
        command: Command = COMMAND_TYPES[symbol].model_validate(fields)  # type: ignore[assignment]  # one of the union
        return command
    except ValidationError as exc:  # only reachable for values the scanner let through
        raise ParseError(f"invalid {symbol}: {exc.errors()[0]['msg']}", sym_pos, sc.text) from None


def _parse_word_exact(sc: _Scanner, word: str, what: str) -> None:
    start = sc.pos
    if sc.match(_WORD) != word:
        sc.pos = start
        sc.skip_space()
        raise sc.fail(f"{word!r} for {what}")


def parse_mission(text: str) -> Mission:
    """Parse a token string such as ``[S: 38.7969, -75.1538] [E: 38.7968, -75.1535]``.

    Raises `ParseError` (and nothing else) for anything that is not W2W.
    """
    if not isinstance(text, str):
        raise ParseError(f"expected a token string, got {type(text).__name__}", 0, "")
    sc = _Scanner(text)
    commands = []
    sc.skip_space()
    while True:
        commands.append(_parse_command(sc))
        sc.skip_space()
        if sc.at_end():
            break
        if sc.text[sc.pos] != "[":
            raise sc.fail("'[' to open the next command or end of input")
    return Mission(commands=tuple(commands))


def print_command(command: Command) -> str:
    parts = []
    for name, kind in COMMANDS[command.kind].layout:
        value = getattr(command, name)
        if kind in ("number", "z"):
            parts.append("n" if value is None else format_number(value))
        else:
            parts.append(value)
    return f"[{command.kind}: {', '.join(parts)}]"


def print_mission(mission: Mission | Iterable[Command]) -> str:
    commands = mission.commands if isinstance(mission, Mission) else mission
    return " ".join(print_command(c) for c in commands)
