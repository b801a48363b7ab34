"""The mission language's errors, under the project's one root (`shared.errors.W2WError`)."""

from __future__ import annotations

from pydantic import ValidationError

from shared.errors import W2WError

__all__ = ["W2WError", "ParseError", "NumberFormatError", "first_problem"]


class ParseError(W2WError):
    """The token string is not valid W2W; carries the 0-based column and what was expected."""

    def __init__(self, message: str, position: int, text: str) -> None:
        self.position = position
        self.text = text
        self.reason = message
        super().__init__(f"at column {position + 1}: {message}")


class NumberFormatError(W2WError):
    """A value cannot be written as a canonical W2W number (NaN, infinity)."""


def first_problem(exc: ValidationError) -> tuple[str, str]:
    """(where, what) of a pydantic ValidationError's first error, for one-line messages."""
    first = exc.errors()[0]
    return ".".join(str(p) for p in first["loc"]), first["msg"]
