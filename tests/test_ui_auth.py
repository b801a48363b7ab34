"""Signing in to the UI: roles, expiry, forged cookies, and approvals attributed on the bus."""

import pytest
from starlette.websockets import WebSocketDisconnect

from services.ui.app import UISettings
from services.ui.auth import COOKIE, AuthError, UserStore, add_user, hash_password, verify_password
from shared.messages import ApproveRequest
from tests.conftest import PAPER_1
from tests.test_ui_api import TEXT, running_ui

PASSWORDS = {"vic": "viewer-pass-1", "ola": "operator-pass-1", "sue": "supervisor-pass-1"}


class Clock:
    def __init__(self) -> None:
        self.now = 1_000_000.0

    def __call__(self) -> float:
        return self.now


@pytest.fixture
def users(tmp_path):
    path = tmp_path / "users.txt"
    for (name, pw), role in zip(PASSWORDS.items(), ("viewer", "operator", "supervisor")):
        add_user(path, name, role, pw)
    return path


@pytest.fixture
def ui(users):
    clock = Clock()
    with running_ui(UISettings(vessel="v", users=users, session_ttl_s=600), clock=clock) as (client, _, hub):
        yield client, clock, hub


def sign_in(client, name: str) -> None:
    r = client.post("/api/login", json={"name": name, "password": PASSWORDS[name]})
    assert r.status_code == 200, r.text
    assert r.json()["name"] == name and r.json()["sign_in"] is True
    assert "httponly" in r.headers["set-cookie"].lower() and "samesite=strict" in r.headers["set-cookie"].lower()


def test_passwords_are_salted_argon2id_and_checked_in_constant_form():
    a, b = hash_password("correct horse"), hash_password("correct horse")
    assert a != b and a.startswith("$argon2id$") and "correct" not in a
    assert verify_password("correct horse", a) and not verify_password("wrong horse", a)
    assert not verify_password("x", "md5$abc") and not verify_password("x", "scrypt$broken")


def test_the_user_file_is_private_and_bad_lines_are_named(tmp_path, users):
    assert users.stat().st_mode & 0o077 == 0
    assert "operator-pass-1" not in users.read_text()
    bad = tmp_path / "bad.txt"
    bad.write_text("ana:admin:scrypt$1$1$1$a$b\n")
    with pytest.raises(AuthError, match="line 1: expected name:role"):
        UserStore.load(bad)
    with pytest.raises(AuthError, match="at least 8"):
        add_user(users, "tim", "viewer", "short")
    with pytest.raises(AuthError, match="cannot read"):
        UserStore.load(tmp_path / "absent.txt")


def test_without_a_session_every_data_request_is_401(ui):
    client, _, _ = ui
    for method, path, body in [("GET", "/api/draft", None), ("GET", "/api/translators", None),
                               ("GET", "/api/config", None), ("GET", "/api/export/csv", None), ("GET", "/api/me", None),
                               ("POST", "/api/plan", {"tokens": PAPER_1}), ("POST", "/api/translate", {"text": TEXT}),
                               ("POST", "/api/approve", {"version": 1}), ("POST", "/api/upload", {"version": 1}),
                               ("GET", "/api/vehicle", None), ("POST", "/api/vehicle/start", {"version": 1})]:
        r = client.request(method, path, json=body)
        assert r.status_code == 401, (path, r.status_code)
        assert r.json()["detail"] == "sign in first"
    health = client.get("/api/health").json()
    assert health["services"] == []  # alive, but not what runs
    with pytest.raises(WebSocketDisconnect) as closed:
        with client.websocket_connect("ws://127.0.0.1:8000/api/ws") as ws:
            ws.receive_json()
    assert closed.value.code == 4401


def test_wrong_password_and_unknown_user_get_the_same_answer(ui):
    client, _, _ = ui
    a = client.post("/api/login", json={"name": "ola", "password": "nope-nope"})
    b = client.post("/api/login", json={"name": "nobody", "password": "nope-nope"})
    assert a.status_code == b.status_code == 401 and a.json() == b.json() == {"detail": "wrong name or password"}
    assert COOKIE not in client.cookies


def test_viewer_watches_but_cannot_edit(ui):
    client, _, _ = ui
    sign_in(client, "vic")
    assert client.get("/api/me").json()["role"] == "viewer"
    assert client.get("/api/translators").json() == ["alpha"]
    r = client.post("/api/plan", json={"tokens": PAPER_1})
    assert r.status_code == 403 and "vic is a viewer" in r.json()["detail"]
    with client.websocket_connect("ws://127.0.0.1:8000/api/ws") as ws:
        assert ws.receive_json()["type"] == "services"
        ws.send_text('{"type": "audio", "stream_id": "m", "seq": 0, "sample_rate_hz": 16000, "pcm_b64": ""}')
        event = ws.receive_json()
        while event["type"] != "error":
            event = ws.receive_json()
        assert "only an operator may speak" in event["detail"]


def test_operator_edits_and_is_the_author_but_cannot_approve(ui):
    client, _, _ = ui
    sign_in(client, "ola")
    r = client.post("/api/plan", json={"tokens": PAPER_1, "author": "someone-else"})
    assert r.status_code == 200 and r.json()["author"] == "ola"  # the session names the author, not the body
    r = client.post("/api/translate", json={"text": TEXT})
    assert r.status_code == 200 and r.json()["draft"]["author"] == "ola"
    r = client.post("/api/approve", json={"version": 2})
    assert r.status_code == 403 and "needs a supervisor" in r.json()["detail"]
    for action in ("start", "pause", "abort"):
        r = client.post(f"/api/vehicle/{action}", json={"version": 2})
        assert r.status_code == 403 and "needs a supervisor" in r.json()["detail"]
    assert client.get("/api/vehicle").status_code == 200  # but sees the vehicle


def test_a_supervisors_vehicle_command_is_attributed_to_the_session(ui):
    client, _, hub = ui
    from shared.bus import MemoryBus
    from shared.messages import VehicleCommandReply

    seen = []
    spy = MemoryBus("v", hub)
    spy.subscribe(spy.keys.vehicle_event, VehicleCommandReply, lambda k, m: seen.append(m))
    sign_in(client, "sue")
    r = client.post("/api/vehicle/abort", json={"version": 4, "author": "not-sue"})
    assert r.status_code == 409 and r.json()["author"] == "sue"  # no vehicle here: refused, and said by whom
    assert "no vehicle is configured" in r.json()["message"]
    assert [(m.author, m.action, m.accepted) for m in seen] == [("sue", "abort", False)]
    spy.close()


def test_supervisor_approval_is_attributed_on_the_bus(ui):
    client, _, hub = ui
    from shared.bus import MemoryBus

    seen = []
    spy = MemoryBus("v", hub)
    spy.subscribe(spy.keys.trace(spy.keys.approve, "request"), ApproveRequest, lambda k, m: seen.append(m))
    sign_in(client, "sue")
    v = client.post("/api/plan", json={"tokens": PAPER_1}).json()["version"]
    r = client.post("/api/approve", json={"version": v, "author": "not-sue"})
    assert r.status_code == 200 and r.json()["approved"] is True
    assert client.get("/api/draft").json()["approved_by"] == "sue"
    assert [m.author for m in seen] == ["sue"]  # what the recorder keeps
    spy.close()


def test_sessions_expire(ui):
    client, clock, _ = ui
    sign_in(client, "ola")
    assert client.get("/api/draft").status_code in (200, 404)
    clock.now += 601
    r = client.get("/api/draft")
    assert r.status_code == 401 and "expired" in r.json()["detail"]


def test_forged_and_stale_cookies_are_refused(ui):
    client, _, _ = ui
    client.cookies.set(COOKIE, "forged-token-value")
    r = client.get("/api/draft")
    assert r.status_code == 401 and "not a valid session" in r.json()["detail"]
    client.cookies.clear()
    sign_in(client, "sue")
    token = client.cookies.get(COOKIE)
    client.cookies.clear()
    client.cookies.set(COOKIE, token[:-2] + ("AA" if not token.endswith("AA") else "BB"))
    assert client.get("/api/draft").status_code == 401
    client.cookies.clear()
    client.cookies.set(COOKIE, token)
    assert client.get("/api/draft").status_code in (200, 404)
    assert client.post("/api/logout").status_code == 204
    client.cookies.clear()
    client.cookies.set(COOKIE, token)  # a signed-out session does not come back
    assert client.get("/api/draft").status_code == 401


def test_sign_in_is_off_without_a_user_file():
    with running_ui(UISettings(vessel="v")) as (client, _, _):
        assert client.get("/api/me").json() == {"name": "", "role": "supervisor", "expires_at_s": None, "sign_in": False}
        assert client.post("/api/login", json={"name": "a", "password": "b"}).status_code == 404
