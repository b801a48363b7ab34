"""The codec, keys, and the in-memory transport's key matching (the bus's behaviour on both
transports is `test_bus_contract.py`)."""

import pytest

from shared.bus import MemoryBus, MemoryHub, NoReplier, key_matches
from shared.codec import CodecError, decode, decode_any, encode, json_schema
from shared.keys import BadKeyName, Keys
from shared.messages import MESSAGE_TYPES, Draft, ServiceStatus, TranslateRequest, TranslateResult


# The fields Foxglove's own schemas require (@foxglove/schemas 2.1.0, jsonschema), for the two
# messages that take Foxglove's well-known shapes so that its Map panel draws them.
FOXGLOVE_REQUIRED = {
    "foxglove.LocationFix": {"timestamp", "frame_id", "latitude", "longitude", "altitude", "position_covariance",
                             "position_covariance_type"},
    "foxglove.GeoJSON": {"geojson"},
}


def test_every_message_has_a_versioned_schema_and_json_schema():
    for name, cls in MESSAGE_TYPES.items():
        assert json_schema(cls)["title"] == name
        if name in FOXGLOVE_REQUIRED:
            assert set(cls.model_fields) >= FOXGLOVE_REQUIRED[name]
            continue
        parts = name.split("/")
        assert parts[0] == "w2w" and parts[2].startswith("v") and parts[3] == cls.__name__


def test_unset_optional_fields_are_left_out_on_the_wire():
    data, _ = encode(TranslateResult(translator="a", model="m", tokens="[S: 1, 2] [E: 1, 2]"))
    assert b"error" not in data and b"null" not in data
    assert decode_any(data, "application/json;w2w/translate/v1/TranslateResult").error is None


def test_round_trip_and_wrong_type():
    msg = TranslateRequest(text="start at 1 N 2 E", request_id="r1")
    data, enc = encode(msg)
    assert enc == "application/json;w2w/translate/v1/TranslateRequest"
    assert decode(data, enc, TranslateRequest) == msg
    assert decode_any(data, enc) == msg
    with pytest.raises(CodecError, match="expected w2w/translate/v1/TranslateResult, got w2w/translate/v1/TranslateRequest"):
        decode(data, enc, TranslateResult)


@pytest.mark.parametrize("data, enc, fragment", [
    (b"{not json", "application/json;w2w/translate/v1/TranslateRequest", "Invalid JSON"),
    (b'{"txt": 1}', "application/json;w2w/translate/v1/TranslateRequest", "text"),
    (b"{}", "text/plain", "unknown message type 'text/plain'"),
    (b"{}", "application/json;w2w/nope/v9/Nope", "unknown message type"),
])
def test_malformed_payloads(data, enc, fragment):
    with pytest.raises(CodecError, match=fragment):
        decode_any(data, enc)


def test_keys_are_namespaced_and_checked():
    k = Keys("vessel-1")
    assert k.translate("alpha") == "w2w/vessel-1/translate/alpha"
    assert k.trace(k.plan, "reply") == "w2w/vessel-1/trace/planner/plan/reply"
    assert Keys.parse_alive(k.alive("translator", "alpha")) == ("vessel-1", "translator", "alpha")
    for bad in ("", "a/b", "*", "x" * 65, "sp ace"):
        with pytest.raises(BadKeyName):
            Keys(bad)


@pytest.mark.parametrize("pattern, key, ok", [
    ("w2w/**", "w2w/a/b/c", True), ("w2w/*/status/*/*", "w2w/v/status/x/y", True),
    ("w2w/*/status/*/*", "w2w/v/status/x", False), ("w2w/v/translate/*", "w2w/v/translate/a", True),
    ("w2w/v/**/reply", "w2w/v/trace/planner/plan/reply", True), ("w2w/v1/**", "w2w/v2/x", False),
])
def test_memory_key_matching(pattern, key, ok):
    assert key_matches(pattern, key) is ok


def test_memory_bus_pub_sub_query_liveliness_and_malformed_drop():
    hub = MemoryHub()
    a, b = MemoryBus("v", hub), MemoryBus("v", hub)
    seen, alive = [], []
    b.subscribe(b.keys.status(), ServiceStatus, lambda k, m: seen.append(m.name))
    a.publish(a.keys.status("x", "one"), ServiceStatus(service="x", name="one", state="ready"))
    a.publish_raw(a.keys.status("x", "two"), b"{bad", "application/json;w2w/service/v1/ServiceStatus")
    assert seen == ["one"] and b.dropped == 1

    traced = []
    a.subscribe_raw("w2w/**", lambda s: traced.append(s.key))
    b.serve(b.keys.translate("t1"), TranslateRequest,
            lambda key, req: TranslateResult(translator="t1", model="m", tokens=req.text))
    replies = a.request(a.keys.translate(), TranslateRequest(text="x"), TranslateResult)
    assert [(k, r.tokens) for k, r in replies] == [("w2w/v/translate/t1", "x")]
    assert "w2w/v/trace/translate/t1/request" in traced and "w2w/v/trace/translate/t1/reply" in traced
    with pytest.raises(NoReplier, match="no service answered"):
        a.request(a.keys.translate("t2"), TranslateRequest(text="x"), TranslateResult)

    a.watch_alive(a.keys.alive(), lambda k, up: alive.append((k.rsplit("/", 1)[1], up)))
    token = b.declare_alive(b.keys.alive("translator", "t1"))
    assert a.alive(a.keys.alive("translator")) == ["w2w/v/alive/translator/t1"]
    token.undeclare()
    assert alive == [("t1", True), ("t1", False)]
    b.close()
    with pytest.raises(NoReplier):
        a.request(a.keys.translate(), TranslateRequest(text="x"), TranslateResult)


def test_draft_message_carries_a_plan():
    from services.planner.pipeline import plan_and_check
    from tests.conftest import PAPER_1

    plan = plan_and_check(PAPER_1)
    d = Draft(vessel="v", version=1, tokens=plan.tokens, author="ana", plan=plan)
    data, enc = encode(d)
    assert decode(data, enc, Draft).plan.stats.waypoint_count == plan.stats.waypoint_count
