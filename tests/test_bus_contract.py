"""One contract, two transports: every test here runs on a real Zenoh router with two client
sessions and on the in-memory hub, and both must behave the same (what node wiring tests on
`MemoryBus` rely on)."""

from __future__ import annotations

import threading
import time
from collections.abc import Iterator

import pytest

from shared.bus import Bus, BusError, MemoryBus, MemoryHub, NoReplier, ZenohBus, zenoh_config
from shared.errors import W2WError
from shared.messages import ServiceStatus, TranslateRequest, TranslateResult
from tests.stack import free_port

WAIT_S = 10.0


@pytest.fixture(params=["memory", "zenoh"])
def pair(request: pytest.FixtureRequest) -> Iterator[tuple[Bus, Bus]]:
    """Two buses that see each other: ``server`` serves and publishes, ``client`` asks and listens."""
    if request.param == "memory":
        hub = MemoryHub()
        with MemoryBus("v", hub) as server, MemoryBus("v", hub) as client:
            yield server, client
        return
    import zenoh

    ep = f"tcp/127.0.0.1:{free_port()}"
    router = zenoh.open(zenoh_config("router", listen=[ep]))
    try:
        with ZenohBus.open("v", [ep]) as server, ZenohBus.open("v", [ep]) as client:
            yield server, client
    finally:
        router.close()


def ready(server: Bus, client: Bus, name: str = "t1") -> None:
    """Declared before the token, the server's entities have reached the router once the client
    sees the token (declarations travel in order): the test can go on without sleeping."""
    seen = threading.Event()
    key = client.keys.alive("contract", name)
    client.watch_alive(key, lambda _k, up: up and seen.set())
    server.declare_alive(key)
    assert seen.wait(WAIT_S), "the server's token never reached the client"


def echo(key: str, req: TranslateRequest) -> TranslateResult:
    return TranslateResult(translator=key.rsplit("/", 1)[1], model="m", tokens=req.text)


def test_a_published_message_arrives_typed_and_a_malformed_one_is_dropped(pair):
    server, client = pair
    got: list[str] = []
    arrived = threading.Event()

    def on_status(_key: str, status: ServiceStatus) -> None:
        got.append(status.name)
        if status.name == "last":
            arrived.set()

    client.subscribe(client.keys.status(), ServiceStatus, on_status)
    ready(client, server)  # here the client's subscription must reach the publisher
    server.publish_raw(server.keys.status("x", "bad"), b"{bad", "application/json;w2w/service/v1/ServiceStatus")
    server.publish(server.keys.status("x", "one"), ServiceStatus(service="x", name="one", state="ready"))
    server.publish(server.keys.status("x", "last"), ServiceStatus(service="x", name="last", state="ready"))
    assert arrived.wait(WAIT_S)
    assert got == ["one", "last"] and client.dropped == 1


def test_a_failing_subscriber_does_not_stop_the_next_delivery(pair):
    server, client = pair
    calls: list[str] = []
    second = threading.Event()

    def flaky(_key: str, status: ServiceStatus) -> None:
        calls.append(status.name)
        if status.name == "first":
            raise RuntimeError("a subscriber's bug")
        second.set()

    client.subscribe(client.keys.status(), ServiceStatus, flaky)
    ready(client, server)
    for name in ("first", "second"):
        server.publish(server.keys.status("x", name), ServiceStatus(service="x", name=name, state="ready"))
    assert second.wait(WAIT_S) and calls == ["first", "second"]


def test_a_reply_names_the_queryable_and_the_exchange_is_traced(pair):
    server, client = pair
    traced: list[str] = []
    both = threading.Event()

    def on_trace(sample) -> None:
        traced.append(sample.key)
        if len(traced) == 2:
            both.set()

    client.subscribe_raw(client.keys.trace(client.keys.translate("t1"), "*"), on_trace)
    server.serve(server.keys.translate("t1"), TranslateRequest, echo)
    ready(server, client)
    ready(client, server, "tracer")
    replies = client.request(client.keys.translate(), TranslateRequest(text="x"), TranslateResult, timeout_s=WAIT_S)
    assert [(k, r.translator, r.tokens) for k, r in replies] == [("w2w/v/translate/t1", "t1", "x")]
    assert both.wait(WAIT_S)
    assert sorted(traced) == ["w2w/v/trace/translate/t1/reply", "w2w/v/trace/translate/t1/request"]


def test_nobody_serving_is_no_replier(pair):
    _server, client = pair
    with pytest.raises(NoReplier, match="no service answered on w2w/v/translate/t2"):
        client.request(client.keys.translate("t2"), TranslateRequest(text="x"), TranslateResult, timeout_s=1.0)


def test_a_request_of_the_wrong_type_is_an_error_reply_from_the_codec(pair):
    server, client = pair
    server.serve(server.keys.plan, TranslateRequest, echo)
    ready(server, client)
    with pytest.raises(BusError, match="expected w2w/translate/v1/TranslateRequest"):
        client.request(client.keys.plan, ServiceStatus(service="s", name="n", state="ready"), TranslateResult,
                       timeout_s=WAIT_S)


def test_a_handler_failure_is_an_error_reply_and_the_service_lives_on(pair):
    server, client = pair
    calls: list[str] = []

    def handler(key: str, req: TranslateRequest) -> TranslateResult:
        calls.append(req.text)
        if req.text == "refuse":
            raise W2WError("that mission cannot be translated")
        if req.text == "bug":
            raise ZeroDivisionError("division by zero")
        return echo(key, req)

    server.serve(server.keys.translate("t1"), TranslateRequest, handler)
    ready(server, client)
    ask = client.keys.translate("t1")
    with pytest.raises(BusError, match="^that mission cannot be translated$"):
        client.request(ask, TranslateRequest(text="refuse"), TranslateResult, timeout_s=WAIT_S)
    # a bug's message and traceback stay in the service's log; the caller learns its kind
    with pytest.raises(BusError, match="^internal error in the service: ZeroDivisionError$"):
        client.request(ask, TranslateRequest(text="bug"), TranslateResult, timeout_s=WAIT_S)
    assert client.request_one(ask, TranslateRequest(text="after"), TranslateResult, timeout_s=WAIT_S).tokens == "after"
    assert calls == ["refuse", "bug", "after"]


def test_a_reply_of_the_wrong_type_is_a_bus_error(pair):
    server, client = pair
    server.serve(server.keys.translate("t1"), TranslateRequest, lambda _k, _r: ServiceStatus(
        service="s", name="n", state="ready"))
    ready(server, client)
    with pytest.raises(BusError, match="expected w2w/translate/v1/TranslateResult"):
        client.request(client.keys.translate("t1"), TranslateRequest(text="x"), TranslateResult, timeout_s=WAIT_S)


def test_liveliness_is_seen_coming_and_going(pair):
    server, client = pair
    events: list[tuple[str, bool]] = []
    gone = threading.Event()

    def on_alive(key: str, up: bool) -> None:
        events.append((key.rsplit("/", 1)[1], up))
        if not up:
            gone.set()

    client.watch_alive(client.keys.alive("translator"), on_alive)
    token = server.declare_alive(server.keys.alive("translator", "t1"))
    ready(server, client)
    # Zenoh's liveliness query can come back empty, at once, for a few milliseconds after the
    # tokens reached the client's subscriber (a few tries in one run of ten here): ask again until
    # it lists, within the bound; each try is a round trip to the router
    deadline = time.monotonic() + WAIT_S
    while not (listed := client.alive(client.keys.alive("translator"))) and time.monotonic() < deadline:
        pass
    assert listed == ["w2w/v/alive/translator/t1"]
    token.undeclare()
    assert gone.wait(WAIT_S)
    # over Zenoh a token declared as the watch begins may be reported twice (by the watch's first
    # look and by the subscription): watchers must take "up" as a state, not as a count
    assert [e for i, e in enumerate(events) if i == 0 or e != events[i - 1]] == [("t1", True), ("t1", False)]


def test_closing_a_bus_withdraws_what_it_declared(pair):
    server, client = pair
    server.serve(server.keys.translate("t1"), TranslateRequest, echo)
    gone = threading.Event()
    client.watch_alive(client.keys.alive("contract"), lambda _k, up: up or gone.set())
    ready(server, client)
    server.close()  # the fixture's `with` closes it again: closing twice is harmless
    assert gone.wait(WAIT_S), "the closed bus's token is still alive"
    with pytest.raises(NoReplier):
        client.request(client.keys.translate("t1"), TranslateRequest(text="x"), TranslateResult, timeout_s=1.0)
