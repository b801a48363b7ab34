"""JSON on the wire, labelled with the schema name; the wrong type is refused, clearly."""

from __future__ import annotations

from typing import Any, TypeVar

from pydantic import ValidationError

from shared.errors import W2WError
from shared.language import first_problem
from shared.messages import MESSAGE_TYPES, Message

M = TypeVar("M", bound=Message)
JSON = "application/json"


class CodecError(W2WError):
    """A payload that is not the message it should be: bad JSON, wrong schema, invalid fields."""


def encoding_of(cls: type[Message]) -> str:
    return f"{JSON};{cls.SCHEMA}"


def encode(msg: Message) -> tuple[bytes, str]:
    """An unset optional field is left out, not sent as null: the JSON Schema a recording holds
    (`json_schema`) gives each field one type, as Foxglove's schema reader needs."""
    return msg.model_dump_json(exclude_none=True).encode(), encoding_of(type(msg))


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


class SchemaShapeError(TypeError):
    """A message field whose shape Foxglove's JSON Schema reader cannot take (a union of two
    types, an array of arrays, a free-form mapping): a programming error, caught by the tests."""


def json_schema(cls: type[Message]) -> dict[str, Any]:
    """The message's JSON Schema in the subset Foxglove and Lichtblick decode: every definition
    inlined (no ``$ref``), an optional field given as its one type (``encode`` leaves it out when
    unset, so the schema stays true), a fixed-length array as an array of its one item type."""
    schema = cls.model_json_schema()
    defs = schema.pop("$defs", {})
    flat = _flatten(schema, defs, cls.SCHEMA)
    flat["title"] = cls.SCHEMA
    flat["$id"] = cls.SCHEMA
    return flat


def _flatten(node: dict[str, Any], defs: dict[str, Any], where: str) -> dict[str, Any]:
    node = dict(node)
    ref = node.pop("$ref", None)
    if ref is not None:  # pydantic writes '#/$defs/Name'; keep the field's own description
        node = {**_flatten(defs[ref.rsplit("/", 1)[-1]], defs, where), **node}
    for union in ("anyOf", "oneOf"):
        options = node.pop(union, None)
        if options is None:
            continue
        if union == "oneOf" and all(isinstance(o.get("const"), (int, float)) for o in options):
            node[union] = options  # Foxglove's one union: an enumeration of numbered constants
            continue
        kept = [o for o in options if o.get("type") != "null"]
        if len(kept) != 1:
            raise SchemaShapeError(f"{where}: a field of {len(kept)} types ({union}) has no Foxglove schema")
        node = {**_flatten(kept[0], defs, where), **node}
    if isinstance(node.get("type"), list):
        types = [t for t in node["type"] if t != "null"]
        if len(types) != 1:
            raise SchemaShapeError(f"{where}: a field of types {node['type']} has no Foxglove schema")
        node["type"] = types[0]
    if "default" in node and node["default"] is None:
        del node["default"]  # unset means absent on the wire
    if "prefixItems" in node:  # a tuple: Foxglove reads arrays of one item type
        items = [_flatten(i, defs, where) for i in node.pop("prefixItems")]
        if any(i != items[0] for i in items):
            raise SchemaShapeError(f"{where}: a tuple of mixed items has no Foxglove schema")
        node["items"] = items[0]
    if node.get("type") == "array":
        node["items"] = _flatten(node.get("items") or {}, defs, where)
        if node["items"].get("type") in ("array", None):
            raise SchemaShapeError(f"{where}: an array of {node['items'].get('type') or 'anything'} "
                                   "has no Foxglove schema")
    if node.get("type") == "object":
        if node.get("additionalProperties") not in (None, False):
            raise SchemaShapeError(f"{where}: a free-form mapping has no Foxglove schema")
        node["properties"] = {k: _flatten(v, defs, f"{where}.{k}") for k, v in (node.get("properties") or {}).items()}
    return node
