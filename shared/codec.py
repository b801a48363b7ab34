"""JSON on the wire, labelled with the schema name; the wrong type is refused, clearly."""

from __future__ import annotations

import json
from typing import TypeVar

from pydantic import ValidationError

from shared.language import W2WError, first_problem
from shared.messages import MESSAGE_TYPES, Message

M = TypeVar("M", bound=Message)
JSON = "application/json"


class CodecError(W2WError):
    """A payload that is not the message it should be: bad JSON, wrong schema, invalid fields."""


def encoding_of(cls: type[Message]) -> str:
    return f"{JSON};{cls.SCHEMA}"


def encode(msg: Message) -> tuple[bytes, str]:
    return msg.model_dump_json().encode(), encoding_of(type(msg))


def schema_of(encoding: str) -> str | None:
    head, _, schema = (encoding or "").partition(";")
    return schema or None if head == JSON else None


def decode(data: bytes, encoding: str, expected: type[M]) -> M:
    """The message in ``data``; CodecError naming what is wrong otherwise."""
    schema = schema_of(encoding)
    if schema is None:
        raise CodecError(f"expected {expected.SCHEMA} as {JSON}, got encoding {encoding!r}")
    if schema != expected.SCHEMA:
        raise CodecError(f"expected {expected.SCHEMA}, got {schema}")
    try:
        return expected.model_validate_json(data)
    except ValidationError as exc:
        where, what = first_problem(exc)
        raise CodecError(f"invalid {expected.SCHEMA}: {where or 'message'}: {what}") from None


def decode_any(data: bytes, encoding: str) -> Message:
    """Any known message, by its label (the recorder and replayer's view)."""
    schema = schema_of(encoding)
    cls = MESSAGE_TYPES.get(schema or "")
    if cls is None:
        raise CodecError(f"unknown message type {schema or encoding!r}")
    return decode(data, encoding, cls)


def json_schema(cls: type[Message]) -> dict:
    schema = cls.model_json_schema()
    schema["title"] = cls.SCHEMA
    schema["$id"] = cls.SCHEMA
    return schema


def loads_strict(data: bytes) -> object:
    try:
        return json.loads(data)
    except (json.JSONDecodeError, UnicodeDecodeError) as exc:
        raise CodecError(f"not JSON: {exc}") from None
