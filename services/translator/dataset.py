"""Corpus examples to model pairs: (normalised input words, compact target tokens)."""

from __future__ import annotations

from typing import Iterable, Iterator

from .compact import REJECT, CompactError, decode, encode
from .corpus import Example
from .normalize import CoordinateError, normalize


def to_pair(ex: Example) -> tuple[list[str], list[str]]:
    """Raises CompactError when the generator said a value the normaliser cannot find."""
    norm = normalize(ex.text)
    if ex.mission is None:
        return norm.words, [REJECT]
    target = encode(ex.mission, ex.meta, norm)
    back = decode(target, norm)
    if back != ex.mission:
        raise CompactError(f"round trip changed the mission: {back} != {ex.mission}")
    return norm.words, target


def pairs(examples: Iterable[Example], errors: list | None = None) -> Iterator[tuple[list[str], list[str]]]:
    for ex in examples:
        try:
            yield to_pair(ex)
        except (CompactError, CoordinateError) as exc:
            if errors is not None:
                errors.append((ex, str(exc)))
