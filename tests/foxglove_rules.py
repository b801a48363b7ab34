"""Foxglove's rules for a JSON-encoded channel, ported to Python for the tests.

Foxglove and Lichtblick turn a channel's JSON Schema into message definitions with
``parseJsonSchema`` (``packages/mcap-support/src/parseJsonSchema.ts``; npm publishes no package
of it): a schema it cannot read leaves the channel undecodable in the app, so none of its
messages appear. This port follows that function case by case, raising where it throws, and
returns the definitions it would build; ``decode`` does what the app does to each message (JSON,
then base64 fields to bytes). The Map panel draws channels by schema name: ``foxglove.GeoJSON``
(a ``geojson`` string) and ``foxglove.LocationFix``.
"""

from __future__ import annotations

import base64
import binascii
import json


class FoxgloveSchemaError(ValueError):
    """What parseJsonSchema throws (or what JavaScript throws inside it)."""


def _is_number(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool)  # typeof v === "number"


def parse_json_schema(schema: dict, root_name: str) -> dict[str, list[dict]]:
    """{type name: field definitions} as Foxglove builds them, or FoxgloveSchemaError."""
    datatypes: dict[str, list[dict]] = {}

    def add(node: dict, type_name: str, key_path: list[str]) -> None:
        if not isinstance(node, dict) or node.get("type") != "object":
            got = node.get("type") if isinstance(node, dict) else None
            raise FoxgloveSchemaError(f'Expected "type": "object" for schema {type_name}, got {json.dumps(got)}')
        props = node.get("properties")
        if not isinstance(props, dict):  # Object.entries(undefined) throws a TypeError
            raise FoxgloveSchemaError(f"{type_name}: no properties (TypeError in Object.entries)")
        fields: list[dict] = []
        for name, field in props.items():
            path = ".".join(key_path + [name])
            if isinstance(field.get("oneOf"), list):
                if all(isinstance(alt, dict) and _is_number(alt.get("const")) for alt in field["oneOf"]):
                    fields += [{"name": alt.get("title"), "type": "uint32", "isConstant": True, "value": alt["const"]}
                               for alt in field["oneOf"]]
                    fields.append({"name": name, "type": "uint32"})
                    continue
                raise FoxgloveSchemaError(f"Unsupported type for {path}: oneOf alternatives must have number values")
            kind = field.get("type")
            if kind == "boolean":
                fields.append({"name": name, "type": "bool"})
            elif kind == "string":
                encoding = field.get("contentEncoding")
                if encoding is None:
                    fields.append({"name": name, "type": "string"})
                elif encoding == "base64":
                    fields.append({"name": name, "type": "uint8", "isArray": True, "base64": True})
                else:
                    raise FoxgloveSchemaError(f"Unsupported contentEncoding {json.dumps(encoding)} in {path}")
            elif kind in ("number", "integer"):
                fields.append({"name": name, "type": "float64"})
            elif kind == "object":
                add(field, f"{type_name}.{name}", key_path + [name])
                fields.append({"name": name, "type": f"{type_name}.{name}", "isComplex": True})
            elif kind == "array":
                items = field.get("items")
                if not isinstance(items, dict):  # itemSchema.type of undefined (or of a tuple's list) throws
                    raise FoxgloveSchemaError(f"{path}: an array needs one item schema, got {json.dumps(items)}")
                item_kind = items.get("type")
                if item_kind == "boolean":
                    fields.append({"name": name, "type": "bool", "isArray": True})
                elif item_kind == "string":
                    if items.get("contentEncoding") is not None:
                        raise FoxgloveSchemaError(f"Unsupported contentEncoding {json.dumps(items['contentEncoding'])} "
                                                  f"for array item {path}")
                    fields.append({"name": name, "type": "string", "isArray": True})
                elif item_kind in ("number", "integer"):
                    fields.append({"name": name, "type": "float64", "isArray": True})
                elif item_kind == "object":
                    add(items, f"{type_name}.{name}", key_path + [name])
                    fields.append({"name": name, "type": f"{type_name}.{name}", "isComplex": True, "isArray": True})
                else:
                    shown = json.dumps(item_kind) if "type" in items else "undefined"
                    raise FoxgloveSchemaError(f"Unsupported type {shown} for array item {path}")
            else:  # JSON.stringify(undefined) is undefined
                raise FoxgloveSchemaError(f"Unsupported type {json.dumps(kind) if 'type' in field else 'undefined'} "
                                          f"for {path}")
        datatypes[type_name] = fields

    add(schema, root_name, [])
    return datatypes


def decode(datatypes: dict[str, list[dict]], root_name: str, data: bytes) -> dict:
    """A message as the app holds it: JSON, with every base64 field turned into bytes (the one
    step of Foxglove's deserializer that can fail on a message whose schema parsed)."""
    value = json.loads(data)

    def post(obj, type_name: str):
        if not isinstance(obj, dict):
            return obj
        for f in datatypes[type_name]:
            v = obj.get(f["name"])
            if f.get("base64") and isinstance(v, str):
                try:
                    obj[f["name"]] = base64.b64decode(v, validate=True)
                except binascii.Error:
                    raise FoxgloveSchemaError(f"Failed to decode base64 data for {f['name']}") from None
            elif f.get("isComplex") and v is not None:
                obj[f["name"]] = [post(x, f["type"]) for x in v] if f.get("isArray") else post(v, f["type"])
        return obj

    return post(value, root_name)
