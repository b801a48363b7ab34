"""The page is driven only from its own origin; sign-in is throttled; old password hashes are
re-hashed with argon2id at their next sign-in."""

from __future__ import annotations

import pytest
from starlette.websockets import WebSocketDisconnect

from services.ui.app import UISettings, request_refusal
from services.ui.auth import SignInThrottle, UserStore, add_user, scrypt_hash
from tests.conftest import PAPER_1
from tests.test_ui_api import running_ui

OWN = "http://127.0.0.1:8000"


class Clock:
    def __init__(self) -> None:
        self.now = 1000.0

    def __call__(self) -> float:
        return self.now


@pytest.fixture
def open_ui():
    with running_ui(UISettings(vessel="v", allowed_origins="https://ops.example.org")) as (client, _t, _h):
        yield client


def test_a_post_from_a_foreign_origin_is_refused(open_ui):
    r = open_ui.post("/api/plan", json={"tokens": PAPER_1}, headers={"origin": "https://evil.example"})
    assert r.status_code == 403 and "origin 'https://evil.example'" in r.json()["detail"]
    assert open_ui.get("/api/draft").status_code == 404  # nothing was written


def test_the_pages_own_origin_a_configured_one_and_scripts_are_accepted(open_ui):
    for headers in ({"origin": OWN}, {"origin": "https://ops.example.org"}, {}):
        assert open_ui.post("/api/plan", json={"tokens": PAPER_1}, headers=headers).status_code == 200, headers


def test_a_cross_site_fetch_without_origin_is_refused(open_ui):
    r = open_ui.post("/api/plan", json={"tokens": PAPER_1}, headers={"sec-fetch-site": "cross-site"})
    assert r.status_code == 403


def test_an_unexpected_host_is_refused_on_loopback(open_ui):
    # DNS rebinding: evil.example now resolves to 127.0.0.1, and the browser sends its name
    for method in ("GET", "POST"):
        r = open_ui.request(method, "/api/draft" if method == "GET" else "/api/plan",
                            json={"tokens": PAPER_1} if method == "POST" else None,
                            headers={"host": "evil.example:8000"})
        assert r.status_code == 403 and "unexpected Host 'evil.example:8000'" in r.json()["detail"]
    assert open_ui.get("/api/health", headers={"host": "localhost:8000"}).status_code == 200


def test_the_websocket_refuses_a_foreign_origin(open_ui):
    with pytest.raises(WebSocketDisconnect) as exc:
        with open_ui.websocket_connect("ws://127.0.0.1:8000/api/ws", headers={"origin": "https://evil.example"}) as ws:
            ws.receive_json()
    assert exc.value.code == 4403
    with open_ui.websocket_connect("ws://127.0.0.1:8000/api/ws", headers={"origin": OWN}) as ws:
        assert ws.receive_json()["type"] == "services"


def test_a_listener_on_all_addresses_does_not_check_host_but_still_checks_origin():
    s = UISettings(host="0.0.0.0")
    assert request_refusal(s, "GET", {"host": "vessel.example:8000"}) is None
    assert request_refusal(s, "POST", {"host": "vessel.example:8000", "origin": "http://vessel.example:8000"}) is None
    assert "may not change" in request_refusal(s, "POST", {"host": "vessel.example:8000", "origin": "http://x.example"})
    with pytest.raises(ValueError, match="not an origin"):
        UISettings(allowed_origins="https://ops.example.org/path")


def test_throttle_backs_off_exponentially_per_user_and_per_address():
    clock = Clock()
    t = SignInThrottle(free_failures=3, base_s=1.0, max_wait_s=60.0, clock=clock)
    for _ in range(3):
        assert t.retry_after_s("ana", "10.0.0.1") == 0
        t.failed("ana", "10.0.0.1")
    waits = []
    for _ in range(8):
        waits.append(t.retry_after_s("ana", "10.0.0.1"))
        clock.now += waits[-1]
        t.failed("ana", "10.0.0.1")
    assert waits[:6] == [1.0, 2.0, 4.0, 8.0, 16.0, 32.0] and waits[6:] == [60.0, 60.0]
    assert t.retry_after_s("ana", "10.9.9.9") > 0  # the name is throttled from any address
    assert t.retry_after_s("bob", "10.0.0.1") > 0  # and the address for any name
    assert t.retry_after_s("bob", "10.9.9.9") == 0
    t.succeeded("ana", "10.0.0.1")
    assert t.retry_after_s("ana", "10.0.0.1") == 0


def test_throttle_memory_is_bounded():
    t = SignInThrottle(max_entries=100, clock=Clock())
    for i in range(1000):
        t.failed(f"u{i}", f"a{i}")
    assert len(t._failures) <= 100


def test_sign_in_is_rate_limited_with_retry_after_even_for_the_right_password(tmp_path):
    users = tmp_path / "users.txt"
    add_user(users, "ana", "supervisor", "right-password")
    clock = Clock()
    throttle = SignInThrottle(free_failures=3, base_s=2.0, clock=clock)
    with running_ui(UISettings(vessel="v", users=users), throttle=throttle) as (client, _t, _h):
        for _ in range(3):
            assert client.post("/api/login", json={"name": "ana", "password": "wrong-one"}).status_code == 401
        r = client.post("/api/login", json={"name": "ana", "password": "right-password"})
        assert r.status_code == 429 and r.headers["retry-after"] == "2" and "try again in 2 s" in r.json()["detail"]
        clock.now += 2.0
        assert client.post("/api/login", json={"name": "ana", "password": "right-password"}).status_code == 200


def test_an_old_scrypt_hash_signs_in_and_is_rehashed_with_argon2id(tmp_path):
    users = tmp_path / "users.txt"
    users.write_text(f"ana:operator:{scrypt_hash('old-password')}\n")
    store = UserStore.load(users)
    assert store.check("ana", "wrong-password") is None and "scrypt$" in users.read_text()
    assert store.check("ana", "old-password").role == "operator"
    text = users.read_text()
    assert text.startswith("ana:operator:$argon2id$") and "scrypt" not in text
    assert users.stat().st_mode & 0o077 == 0
    assert UserStore.load(users).check("ana", "old-password") is not None
