"""The shared draft through the HTTP API: conflicts between two operators (each on their own UI
instance), undo/redo, the history API, exports that name their approval, transcripts that reach
only the speaker's page, and a UI that follows a restarted planner."""

from __future__ import annotations

import json
from contextlib import ExitStack, contextmanager

import pytest
from fastapi.testclient import TestClient

from services.ui.app import UISettings, create_app
from services.ui.state import newer
from shared.bus import MemoryBus, MemoryHub
from shared.messages import AudioChunk, Draft, Transcript
from tests.conftest import PAPER_1
from tests.planner_util import planner_on
from tests.test_ui_api import TEXT, running_ui

AZ = "[Az: d, 10]"
ALICE = PAPER_1.replace(" [E:", f" {AZ} [E:")
BOB = PAPER_1.replace("[Mv: 180, 30, 1, n, n]", "[Mv: 180, 35, 1, n, n]")
BAD = "[S: 38.8, -75.1] [Az: d, 400] [E: 38.8, -75.1]"


@contextmanager
def two_uis(tmp_path):
    """One planner, two UI services (Alice's and Bob's control-room screens) on one bus."""
    hub = MemoryHub()
    with ExitStack() as stack:
        planner_bus = MemoryBus("v", hub)
        stack.callback(planner_bus.close)
        stack.enter_context(planner_on(planner_bus, tmp_path))
        clients = []
        for _ in range(2):
            bus = MemoryBus("v", hub)
            stack.callback(bus.close)
            clients.append(stack.enter_context(TestClient(create_app(UISettings(vessel="v"), bus=bus), base_url="http://127.0.0.1:8000")))
        yield clients


def test_a_change_on_a_stale_version_gets_409_with_who_changed_it(tmp_path):
    with two_uis(tmp_path) as (alice, bob):
        v1 = alice.post("/api/plan", json={"tokens": PAPER_1, "author": "alice", "base_version": 0}).json()
        assert v1["version"] == 1 and v1["base_version"] == 0
        seen_by_bob = bob.get("/api/draft").json()["version"]
        r = alice.post("/api/plan", json={"tokens": ALICE, "author": "alice", "base_version": 1})
        assert r.status_code == 200 and r.json()["version"] == 2
        r = bob.post("/api/plan", json={"tokens": BOB, "author": "bob", "base_version": seen_by_bob})
        assert r.status_code == 409, r.text
        body = r.json()
        assert (body["base_version"], body["current_version"], body["changed_by"], body["authors"]) == (1, 2, "alice",
                                                                                                        ["alice"])
        assert AZ in body["current"]["tokens"] and "alice" in body["detail"] and "nothing was saved" in body["detail"]
        assert bob.get("/api/draft").json()["tokens"] == ALICE  # nothing was written
        assert bob.get("/api/history").json()["current_version"] == 2
        # Bob re-applies his edit on top of Alice's
        merged = ALICE.replace("[Mv: 180, 30, 1, n, n]", "[Mv: 180, 35, 1, n, n]")
        r = bob.post("/api/plan", json={"tokens": merged, "author": "bob", "base_version": 2})
        assert r.status_code == 200 and r.json()["version"] == 3
        # a script without a base version: last writer wins, and the version says so
        r = alice.post("/api/plan", json={"tokens": PAPER_1, "author": "script"})
        assert r.status_code == 200 and r.json()["base_version"] is None


def test_a_translation_onto_a_stale_version_comes_back_unapplied(system_at):
    client = system_at
    client.post("/api/plan", json={"tokens": PAPER_1, "author": "alice"})
    client.post("/api/plan", json={"tokens": ALICE, "author": "alice"})
    r = client.post("/api/translate", json={"text": TEXT, "author": "bob", "base_version": 1})
    assert r.status_code == 409
    body = r.json()
    assert body["current_version"] == 2 and body["tokens"].startswith("[S: 38.7969") and body["text"] == TEXT
    r = client.post("/api/translate", json={"text": TEXT, "author": "bob", "base_version": 2})
    assert r.status_code == 200 and r.json()["draft"]["action"] == "translate"


@pytest.fixture
def system_at(tmp_path):
    with running_ui(UISettings(vessel="v"), state_dir=tmp_path) as (client, _, _hub):
        yield client


def test_undo_undo_redo_edit_through_the_api(system_at):
    client = system_at
    missions = [PAPER_1.replace("[Mv: 180, 30,", f"[Mv: 180, {30 + n},") for n in range(4)]
    for n, tokens in enumerate(missions):
        assert client.post("/api/plan", json={"tokens": tokens, "author": "ana", "base_version": n}).status_code == 200
    r = client.post("/api/undo", json={"author": "bo", "base_version": 4})
    assert r.status_code == 200
    v5 = r.json()
    assert (v5["version"], v5["action"], v5["restores"], v5["tokens"]) == (5, "undo", 3, missions[2])
    v6 = client.post("/api/undo", json={"author": "bo", "base_version": 5}).json()
    assert (v6["restores"], v6["tokens"], v6["undo_to"], v6["redo_to"]) == (2, missions[1], 1, 3)
    stale = client.post("/api/redo", json={"author": "cy", "base_version": 5})
    assert stale.status_code == 409 and stale.json()["changed_by"] == "bo"
    v7 = client.post("/api/redo", json={"author": "cy", "base_version": 6}).json()
    assert (v7["action"], v7["restores"], v7["tokens"]) == ("redo", 3, missions[2])
    v8 = client.post("/api/plan", json={"tokens": PAPER_1, "author": "cy", "base_version": 7}).json()
    assert v8["redo_to"] is None
    r = client.post("/api/redo", json={"author": "cy", "base_version": 8})
    assert r.status_code == 422 and "nothing to redo" in r.json()["detail"]
    assert client.get("/api/draft").json()["version"] == 8


def test_history_api_pages_newest_first(system_at):
    client = system_at
    assert client.get("/api/history").json() == {"versions": [], "current_version": None,
                                                 "store_id": client.get("/api/history").json()["store_id"],
                                                 "more": False}
    for n in range(7):
        client.post("/api/plan", json={"tokens": PAPER_1.replace("30,", f"{30 + n},"), "author": f"op{n}"})
    client.post("/api/undo", json={"author": "bo"})
    page = client.get("/api/history", params={"limit": 3}).json()
    assert [v["version"] for v in page["versions"]] == [8, 7, 6] and page["more"] and page["current_version"] == 8
    assert page["versions"][0]["action"] == "undo" and page["versions"][0]["restores"] == 6
    assert all(v["plan"] is None for v in page["versions"])
    rest = client.get("/api/history", params={"before": 6, "limit": 10}).json()
    assert [v["version"] for v in rest["versions"]] == [5, 4, 3, 2, 1] and not rest["more"]
    assert client.get("/api/history", params={"limit": 0}).status_code == 422
    assert client.get("/api/history", params={"before": 0}).status_code == 422


def test_exports_of_unapproved_versions_are_refused_or_marked(system_at):
    client = system_at
    client.post("/api/plan", json={"tokens": BAD, "author": "ana"})
    for fmt in ("geojson", "qgc", "kml", "csv"):
        r = client.get(f"/api/export/{fmt}")
        assert r.status_code == 409 and "not approved" in r.json()["detail"] and "unapproved=1" in r.json()["detail"]
    r = client.get("/api/export/qgc", params={"unapproved": 1})
    assert r.status_code == 200
    assert r.headers["content-disposition"] == 'attachment; filename="mission-v1-unapproved.plan"'
    plan = r.json()
    assert plan["w2w"] == {"approval_status": "unapproved", "draft_version": 1, "error_checks": 1}
    assert plan["mission"]["vehicleType"] == 12
    doc = client.get("/api/export/geojson", params={"unapproved": "1"}).json()
    assert {f["properties"]["approval_status"] for f in doc["features"]} == {"unapproved"}
    for fmt, suffix in (("kml", ".kml"), ("csv", ".csv")):
        r = client.get(f"/api/export/{fmt}", params={"unapproved": 1})
        assert r.headers["content-disposition"].endswith(f'-unapproved{suffix}"')
    # an approved version exports under its plain name and says who approved it
    client.post("/api/plan", json={"tokens": PAPER_1, "author": "ana"})
    assert client.post("/api/approve", json={"version": 2, "author": "sue"}).status_code == 200
    r = client.get("/api/export/qgc")
    assert r.headers["content-disposition"] == 'attachment; filename="mission-v2.plan"'
    status = r.json()["w2w"]
    assert status["approval_status"] == "approved" and status["approved_by"] == "sue" and len(status["content_hash"]) == 64
    assert client.get("/api/export/geojson", params={"version": 1}).status_code == 409


def test_a_transcript_reaches_only_the_page_that_spoke(tmp_path):
    with running_ui(UISettings(vessel="v"), state_dir=tmp_path) as (client, _, hub):
        asr = MemoryBus("v", hub)

        def recognise(key, chunk: AudioChunk) -> None:  # a stand-in ASR: every chunk is heard as TEXT
            asr.publish(asr.keys.transcript(chunk.stream_id),
                        Transcript(stream_id=chunk.stream_id, text=TEXT, final=chunk.final))

        asr.subscribe(asr.keys.audio(), AudioChunk, recognise)
        try:
            with client.websocket_connect("ws://127.0.0.1:8000/api/ws") as alice, client.websocket_connect("ws://127.0.0.1:8000/api/ws") as bob:
                for ws in (alice, bob):
                    assert ws.receive_json()["type"] == "services"
                alice.send_text(json.dumps({"type": "audio", "operator": "alice", "stream_id": "mic-1", "seq": 0,
                                            "sample_rate_hz": 16000, "pcm_b64": "", "final": True}))
                got = until(alice, "transcript")
                assert got["data"]["text"] == TEXT and got["data"]["final"]
                assert got["data"]["stream_id"].endswith(".mic-1")
                seen = until(bob, "speaking", collect=True)
                assert seen[-1]["data"] == {"operator": "alice", "final": True, "stream_id": got["data"]["stream_id"]}
                assert "transcript" not in {e["type"] for e in seen}
                # a page cannot speak into another's stream: its own id prefixes whatever it names
                bob.send_text(json.dumps({"type": "audio", "stream_id": got["data"]["stream_id"], "seq": 0,
                                          "sample_rate_hz": 16000, "pcm_b64": "", "final": True}))
                mine = until(bob, "transcript")
                assert mine["data"]["stream_id"] != got["data"]["stream_id"]
                assert until(alice, "speaking")["data"]["operator"] == "someone"
        finally:
            asr.close()


def until(ws, kind: str, collect: bool = False):
    """Events from a page's WebSocket up to the first of ``kind`` (all of them with collect)."""
    seen = []
    for _ in range(50):
        event = ws.receive_json()
        seen.append(event)
        if event["type"] == kind:
            return seen if collect else event
    raise AssertionError(f"no {kind} event in {seen}")


def draft(version: int, store: str = "a", approved: bool = False) -> Draft:
    return Draft(vessel="v", version=version, tokens="x", author="a", store_id=store, approved=approved)


def test_the_ui_takes_a_restarted_planners_numbering():
    assert newer(None, draft(1))
    assert newer(draft(5), draft(6)) and not newer(draft(6), draft(5))
    assert newer(draft(200), draft(1, store="b"))  # a new database: not a late message
    assert newer(draft(5), draft(5, approved=True)) and not newer(draft(5, approved=True), draft(5))
    same = draft(5)
    assert not newer(same, same.model_copy())  # the same message twice is no news


def test_the_ui_follows_a_planner_that_restarts(tmp_path):
    """Same database: the same current version and history; another (empty) one: what the UI
    held is dropped and the new numbering is taken, never ignored as 'late'."""
    hub = MemoryHub()
    ui_bus = MemoryBus("v", hub)
    with TestClient(create_app(UISettings(vessel="v"), bus=ui_bus), base_url="http://127.0.0.1:8000") as client:
        planner = MemoryBus("v", hub)
        with planner_on(planner, tmp_path / "a"):
            for n in range(3):
                client.post("/api/plan", json={"tokens": PAPER_1.replace("30,", f"{30 + n},"), "author": "ana"})
            before = client.get("/api/history").json()
        planner.close()
        assert client.get("/api/draft").status_code == 503
        with client.websocket_connect("ws://127.0.0.1:8000/api/ws") as page:
            planner = MemoryBus("v", hub)
            with planner_on(planner, tmp_path / "a"):  # restarted on the same file
                event = until(page, "draft")
                assert event["data"]["version"] == 3 and event["data"]["store_id"] == before["store_id"]
                assert client.get("/api/history").json() == before
                assert client.post("/api/approve", json={"version": 3}).status_code == 200
                assert until(page, "draft")["data"]["approved"]
            planner.close()
            planner = MemoryBus("v", hub)
            with planner_on(planner, tmp_path / "b"):  # restarted on an empty state folder
                assert until(page, "draft")["data"] is None
                r = client.post("/api/plan", json={"tokens": PAPER_1, "author": "ana"})
                assert r.json()["version"] == 1
                event = until(page, "draft")
                assert event["data"]["version"] == 1 and event["data"]["store_id"] != before["store_id"]
            planner.close()
    ui_bus.close()
