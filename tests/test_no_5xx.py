"""No 5xx for bad input: the issue's cases, and every route of the OpenAPI document fuzzed with
malformed values; each answer is a documented status whose body has the documented shape."""

from __future__ import annotations

import itertools
import threading
import time

import pytest

from services.ui.app import UISettings
from shared.bus import MemoryBus
from shared.messages import TranslateRequest
from tests.conftest import PAPER_1
from tests.planner_util import machine_scale
from tests.test_ui_api import TEXT, running_ui

S, E = "[S: 38.7969, -75.1538]", "[E: 38.7968, -75.1535]"


@pytest.fixture
def client():
    with running_ui(UISettings(vessel="v", plan_timeout_s=2, translate_timeout_s=2)) as (c, _token, hub):
        c.hub = hub
        yield c


def raw(client, path: str, text: str):
    return client.post(path, content=text.encode("utf-8", "surrogatepass"), headers={"content-type": "application/json"})


def error_detail(r) -> str:
    body = r.json()
    assert set(body) == {"detail"} and isinstance(body["detail"], str) and body["detail"], body
    return body["detail"]


def test_a_lone_surrogate_is_a_422_with_a_message(client):
    r = raw(client, "/api/translate", '{"text": "\\ud800"}')
    assert r.status_code == 422 and "unicode" in error_detail(r).lower()
    r = raw(client, "/api/plan", '{"tokens": "' + S + ' ' + E + '", "author": "\\udfff"}')
    assert r.status_code == 422 and error_detail(r).startswith("author: ")


@pytest.mark.parametrize("value", ["NaN", "Infinity", "-Infinity", "1e400", "1.5", "null", "99999999999999999999"])
def test_a_version_that_is_no_integer_is_a_422_with_a_message(client, value):
    r = raw(client, "/api/approve", '{"version": %s}' % value)
    assert r.status_code == 422
    assert error_detail(r).startswith("version: ")


def test_an_unknown_translator_is_the_clients_mistake(client):
    r = client.post("/api/translate", json={"text": TEXT, "translator": "nobody"})
    assert r.status_code == 404 and "no translator 'nobody'" in error_detail(r)


def test_a_service_that_holds_its_token_but_does_not_answer_is_a_504(client):
    ghost = MemoryBus("v", client.hub)
    # a stuck translator as the UI sees it: alive on the bus, serving, and no answer in time
    release = threading.Event()

    def stuck(_key, _req):
        release.wait(10)
        raise AssertionError("not reached in time")

    ghost.serve(ghost.keys.translate("ghost"), TranslateRequest, stuck)
    ghost.declare_alive(ghost.keys.alive("translator", "ghost"))
    t = time.monotonic()
    try:
        r = client.post("/api/translate", json={"text": TEXT, "translator": "ghost"})
    finally:
        release.set()
    assert r.status_code == 504 and "did not answer within 2 s" in error_detail(r)
    assert time.monotonic() - t < 5
    ghost.close()


def test_a_service_gone_before_its_token_is_a_503_at_once(client):
    """Killed a moment ago: its token still shows, but nobody serves its key."""
    ghost = MemoryBus("v", client.hub)
    ghost.declare_alive(ghost.keys.alive("translator", "ghost"))
    t = time.monotonic()
    r = client.post("/api/translate", json={"text": TEXT, "translator": "ghost"})
    assert r.status_code == 503 and "stopped answering" in error_detail(r)
    assert time.monotonic() - t < 1
    ghost.close()


def test_a_stopped_service_is_a_503_at_once():
    with running_ui(UISettings(vessel="v", plan_timeout_s=10)) as (c, token, _hub):
        token.undeclare()  # the translator is gone
        t = time.monotonic()
        r = c.post("/api/translate", json={"text": TEXT, "translator": "alpha"})
        assert r.status_code == 503 and "'alpha' is not running" in error_detail(r)
        assert time.monotonic() - t < 1.0  # not after the 10 s timeout


def test_the_issues_frozen_plan_is_answered_with_its_check_at_once(client):
    t = time.monotonic()
    r = client.post("/api/plan", json={"tokens": f"{S} [Mv: 180, 30, 1, n, n] [Tr: left, 1e-300, 100, n, n] {E}"})
    assert time.monotonic() - t < 1.0
    assert r.status_code == 200
    assert "LIMIT_WAYPOINTS" in [c["code"] for c in r.json()["plan"]["checks"]]
    # and the planner is not left busy: the next plan is as quick
    t = time.monotonic()
    assert client.post("/api/plan", json={"tokens": PAPER_1}).status_code == 200
    assert time.monotonic() - t < 1.0


def test_1200_circles_through_the_api_within_budget(client):
    tokens = S + "[Cr:1,9,cw,n,n]" * 1200 + E  # the issue's 19 KB request
    assert len(tokens) < 20_000
    t = time.monotonic()
    r = client.post("/api/plan", json={"tokens": tokens})
    took = (time.monotonic() - t) / machine_scale()  # in idle-machine seconds
    assert r.status_code == 200 and took < 2.0, took  # in-process: planner, database and HTTP together
    assert len(r.content) < 5_000_000


# ------------------------------------------------------------------ every route, fuzzed
BAD_VALUES = ["NaN", "Infinity", "-1", "0", "1e400", "99999999999999999999", "\"\\ud800\"", "\"\"", "null", "[]", "{}",
              "true", "\"" + "x" * 5000 + "\""]
BAD_QUERY = ["-1", "0", "NaN", "1e400", "99999999999999999999", "%ED%A0%80", "x", ""]


def _body_cases(schema: dict, components: dict) -> list[str]:
    ref = schema.get("$ref")
    if ref:
        schema = components[ref.rsplit("/", 1)[-1]]
    fields = list(schema.get("properties", {}))
    cases = ["", "not json", "[]", "null", "{", '{"unknown": 1}', "{}"]
    for field, value in itertools.product(fields, BAD_VALUES):
        cases.append('{"%s": %s}' % (field, value))
    return cases


def _documented(op: dict, status: int) -> dict | None:
    return op.get("responses", {}).get(str(status))


def test_every_route_answers_bad_input_with_a_documented_4xx(client):
    spec = client.get("/openapi.json").json()
    components = spec.get("components", {}).get("schemas", {})
    seen = 0
    for path, ops in spec["paths"].items():
        for method, op in ops.items():
            url = path.replace("{fmt}", "qgc")
            requests = []
            body = op.get("requestBody", {}).get("content", {}).get("application/json", {}).get("schema")
            if body is not None:
                requests += [("body", text) for text in _body_cases(body, components)]
            for param in op.get("parameters", []):
                if param["in"] == "query":
                    requests += [("query", f"{param['name']}={v}") for v in BAD_QUERY]
            if not requests:
                requests = [("none", "")]
            for kind, payload in requests:
                if kind == "body":
                    r = client.request(method.upper(), url, content=payload.encode("utf-8", "surrogatepass"),
                                       headers={"content-type": "application/json"})
                else:
                    r = client.request(method.upper(), f"{url}?{payload}" if payload else url)
                seen += 1
                where = f"{method.upper()} {url} {kind} {payload[:80]!r}"
                assert r.status_code < 500 or r.status_code in (503, 504), f"{r.status_code} for {where}: {r.text[:200]}"
                if r.status_code >= 400:
                    doc = _documented(op, r.status_code)
                    assert doc is not None, f"{r.status_code} is not documented for {where}"
                    schema = doc.get("content", {}).get("application/json", {}).get("schema", {})
                    if schema.get("$ref", "").endswith("/ErrorBody"):
                        error_detail(r)
    assert seen > 300
