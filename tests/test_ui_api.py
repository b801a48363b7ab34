"""The UI's HTTP/WebSocket API against the real planner wiring on the in-memory bus, with a
scripted translator (the real one is exercised by the integration tests)."""

import tempfile
import time
from contextlib import ExitStack, contextmanager
from pathlib import Path

import pytest
from fastapi.testclient import TestClient

from services.translator.backends import Hypothesis
from services.translator.service import handle_translate
from services.translator.translate import Translator
from services.ui.app import UISettings, create_app
from shared.bus import MemoryBus, MemoryHub
from shared.messages import TranslateRequest
from tests.conftest import PAPER_1
from tests.planner_util import planner_on

TEXT = "start at 38.7969 N, 75.1538 W move south 30 m end at 38.7968 N, 75.1535 W"


class OneAnswer:
    name, device = "scripted", "cpu"
    vocabulary: list[str] = []

    def nbest(self, words, n, max_len, banned=()):
        return [Hypothesis("S <p0> Mv <n0> dist <w0> E <p1>".split(), -0.01)]

    def token_logprobs(self, words, target):
        return [-0.01] * (len(target) + 1)


@contextmanager
def running_ui(settings: UISettings, clock=None, state_dir: Path | None = None, throttle=None):
    """The UI app on an in-memory bus with the real planner (its database in ``state_dir``, a
    fresh folder when None), a scripted translator 'alpha' and a vehicle service with no vehicle."""
    from services.vehicle.node import VehicleSettings, wire as wire_vehicle

    hub = MemoryHub()
    planner_bus, translator_bus, ui_bus = MemoryBus("v", hub), MemoryBus("v", hub), MemoryBus("v", hub)
    vehicle_bus = MemoryBus("v", hub)
    resources = ExitStack()
    if state_dir is None:
        state_dir = Path(resources.enter_context(tempfile.TemporaryDirectory()))
    resources.enter_context(planner_on(planner_bus, state_dir))
    translator = Translator(backend=OneAnswer())
    translator_bus.serve(translator_bus.keys.translate("alpha"), TranslateRequest,
                         lambda k, r: handle_translate(translator, "alpha", r))
    token = translator_bus.declare_alive(translator_bus.keys.alive("translator", "alpha"))
    vehicle, _ = wire_vehicle(vehicle_bus, VehicleSettings(vessel="v"), "surface")
    vehicle_bus.declare_alive(vehicle_bus.keys.alive("vehicle", "default"))
    app = create_app(settings, bus=ui_bus, clock=clock, throttle=throttle)
    try:
        with TestClient(app, base_url="http://127.0.0.1:8000") as client:
            yield client, token, hub
    finally:
        vehicle.close()
        for b in (planner_bus, translator_bus, vehicle_bus, ui_bus):
            b.close()
        resources.close()


@pytest.fixture
def system():
    with running_ui(UISettings(vessel="v")) as (client, token, _):
        yield client, token


def test_translate_gives_tokens_and_plan(system):
    client, _ = system
    r = client.post("/api/translate", json={"text": TEXT, "author": "ana"})
    assert r.status_code == 200, r.text
    body = r.json()
    assert body["tokens"] == "[S: 38.7969, -75.1538] [Mv: 180, 30, 1, n, n] [E: 38.7968, -75.1535]"
    assert body["plan"]["stats"]["waypoint_count"] == 3 and body["translator"] == "alpha"
    assert body["draft"]["version"] == 1 and body["draft"]["author"] == "ana" and body["draft"]["text"] == TEXT


def test_translate_errors(system):
    client, token = system
    r = client.post("/api/translate", json={"text": "hello there"})
    assert r.status_code == 422 and "no start position" in r.json()["detail"]
    r = client.post("/api/translate", json={"text": TEXT, "translator": "beta"})
    # a name never seen is the client's mistake (404); one that went down is the system's (503)
    assert r.status_code == 404 and r.json()["detail"] == "there is no translator 'beta' (running: alpha)"
    r = client.post("/api/translate", json={"text": TEXT, "translator": "../x"})
    assert r.status_code == 422
    r = client.post("/api/translate", json={"txt": TEXT})
    assert r.status_code == 422
    token.undeclare()
    r = client.post("/api/translate", json={"text": TEXT})
    assert r.status_code == 503 and r.json()["detail"] == "no translator is running"


def test_plan_draft_approve_and_websocket(system):
    client, _ = system
    with client.websocket_connect("ws://127.0.0.1:8000/api/ws") as ws:
        first = ws.receive_json()
        assert first["type"] == "services"
        assert {(s["service"], s["name"]) for s in first["data"]} >= {("planner", "default"), ("translator", "alpha")}
        r = client.post("/api/plan", json={"tokens": PAPER_1, "author": "bo"})
        assert r.status_code == 200 and r.json()["version"] == 1
        event = ws.receive_json()
        while event["type"] != "draft":
            event = ws.receive_json()
        assert event["data"]["tokens"] == PAPER_1 and event["data"]["author"] == "bo"
    assert client.get("/api/draft").json()["version"] == 1
    bad = client.post("/api/plan", json={"tokens": "[S: 38.8, -75.1] [Az: d, 400] [E: 38.8, -75.1]"})
    assert bad.status_code == 200 and bad.json()["version"] == 2
    r = client.post("/api/approve", json={"version": 2, "author": "cy"})
    assert r.status_code == 409 and r.json()["blocking"][0]["code"] == "VEHICLE_MAX_DEPTH"
    r = client.post("/api/approve", json={"version": 1})
    assert r.status_code == 409 and "not the current draft" in r.json()["error"]
    client.post("/api/plan", json={"tokens": PAPER_1, "author": "bo"})  # undo: back to the good mission
    r = client.post("/api/approve", json={"version": 3, "author": "cy"})
    assert r.status_code == 200 and r.json()["approved"] is True
    d = client.get("/api/draft").json()
    assert d["approved"] is True and d["approved_by"] == "cy"
    assert client.get("/api/draft", params={"version": 2}).json()["tokens"].startswith("[S: 38.8")
    assert client.get("/api/draft", params={"version": 9}).status_code == 404


def test_exports_from_the_registry(system):
    from services.planner.exports import FORMATS

    client, _ = system
    client.post("/api/plan", json={"tokens": PAPER_1, "author": "bo"})
    assert client.post("/api/approve", json={"version": 1, "author": "sue"}).status_code == 200
    for name, f in FORMATS.items():
        r = client.get(f"/api/export/{name}", params={"version": 1})
        assert r.status_code == 200 and r.headers["content-type"].startswith(f.media_type)
        assert r.headers["content-disposition"] == f'attachment; filename="mission-v1{f.suffix}"'
    assert client.get("/api/export/shp").status_code == 404
    # the page's buttons: every format of the planner's registry, in its order, with its label
    listed = client.get("/api/exports").json()
    assert [(f["name"], f["label"], f["suffix"], f["media_type"]) for f in listed] == \
        [(f.name, f.label, f.suffix, f.media_type) for f in FORMATS.values()]


def test_bad_tokens_and_bodies(system):
    client, _ = system
    r = client.post("/api/plan", json={"tokens": "[S: 1"})
    assert r.status_code == 422 and "do not parse" in r.json()["detail"]
    assert client.post("/api/plan", content=b"not json", headers={"content-type": "application/json"}).status_code == 422
    assert client.post("/api/approve", json={"version": 0}).status_code == 422
    assert client.post("/api/translate", json={"text": "x" * 5000}).status_code == 422


def test_health_and_openapi(system):
    client, _ = system
    h = client.get("/api/health").json()
    assert h["status"] == "ok" and h["vessel"] == "v"
    assert {"planner", "translator", "ui"} <= {s["service"] for s in h["services"]}
    paths = client.get("/openapi.json").json()["paths"]
    assert {"/api/translate", "/api/plan", "/api/draft", "/api/approve", "/api/health"} <= set(paths)


def test_translate_says_which_commands_are_uncertain(system):
    """The scripted model reads one leg of two (and so no reading at all: a compass point is left
    over); the rule reader reads both, and each command that only it read is marked for the operator."""
    client, _ = system
    text = "start at 38.7969 N, 75.1538 W move south 30 m then north 30 m end at 38.7968 N, 75.1535 W"
    r = client.post("/api/translate", json={"text": text, "author": "ana"})
    assert r.status_code == 200, r.text
    body = r.json()
    assert body["tokens"] == ("[S: 38.7969, -75.1538] [Mv: 180, 30, 1, n, n] [Mv: 0, 30, 1, n, n] "
                              "[E: 38.7968, -75.1535]")
    assert [d["index"] for d in body["uncertain"]] == [1, 2]
    assert all("model found no reading" in d["reason"] for d in body["uncertain"])


def test_the_vehicle_as_last_heard_and_commands_refused_with_the_reason(system):
    client, _ = system
    view = client.get("/api/vehicle").json()
    assert view["service_running"] is True and view["progress"] is None
    deadline = time.monotonic() + 5
    while client.get("/api/vehicle").json()["state"] is None:  # the service says so 4 times a second
        assert time.monotonic() < deadline
        time.sleep(0.05)  # HTTP has nothing to wait on; the WebSocket is tested elsewhere
    assert client.get("/api/vehicle").json()["state"]["link"] == "none"
    r = client.post("/api/vehicle/start", json={"version": 1})
    assert r.status_code == 409 and r.json()["message"] == \
        "start refused: no vehicle is configured (set W2W_VEHICLE_URL)"
    assert client.post("/api/vehicle/fly", json={"version": 1}).status_code == 422
    assert client.post("/api/vehicle/pause", json={"version": 0}).status_code == 422
    draft = client.post("/api/plan", json={"tokens": PAPER_1}).json()
    client.post("/api/approve", json={"version": draft["version"]})
    r = client.post("/api/upload", json={"version": draft["version"]})
    assert r.status_code == 202  # the planner hands it on; the vehicle service says why it cannot load it
    deadline = time.monotonic() + 5
    while (client.get("/api/vehicle").json()["upload"] or {}).get("state") != "failed":
        assert time.monotonic() < deadline
        time.sleep(0.05)
    assert "set W2W_VEHICLE_URL" in client.get("/api/vehicle").json()["upload"]["message"]
