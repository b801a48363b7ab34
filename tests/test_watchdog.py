"""The worker's watchdog: a query stuck past its budget makes the service ``degraded`` in its
status (published as it happens, and in answers to status queries), in the UI's health and in
``w2w alive``; and ``ready`` again once the query returns."""

from __future__ import annotations

import threading

from services.cli import alive_verdict
from services.ui.app import health_status
from shared.bus import MemoryBus, MemoryHub
from shared.messages import ServiceInfo, ServiceStatus, StatusQuery, TranslateRequest, TranslateResult
from shared.service import run_service
from shared.settings import ServiceSettings
from shared.watchdog import Watchdog, degraded, stuck_queries

READY = ServiceStatus(service="planner", name="default", state="ready", detail="fine")


class FakeClock:
    def __init__(self) -> None:
        self.now_s = 100.0

    def __call__(self) -> float:
        return self.now_s


def test_stuck_queries_are_those_past_the_budget_longest_first():
    in_flight = {1: ("a", 90.0), 2: ("b", 99.5), 3: ("c", 80.0)}
    assert stuck_queries(in_flight, budget_s=5.0, now_s=100.0) == [("c", 20.0), ("a", 10.0)]
    assert stuck_queries(in_flight, budget_s=30.0, now_s=100.0) == []


def test_degraded_names_the_longest_query_and_leaves_a_healthy_status_alone():
    assert degraded(READY, [], 5.0) is READY
    st = degraded(READY, [("w2w/x/planner/plan", 12.34), ("w2w/x/planner/undo", 6.0)], 5.0)
    assert st.state == "degraded"
    assert st.detail == "a query on w2w/x/planner/plan has run 12.3 s, past its 5 s budget (and 1 more)"
    stopping = READY.model_copy(update={"state": "stopping"})
    assert degraded(stopping, [("k", 9.0)], 5.0).state == "stopping"  # stopping says more than stuck


def test_watchdog_counts_only_queries_still_running():
    clock = FakeClock()
    dog = Watchdog(2.0, clock=clock)
    qid = dog.begin("slow")
    clock.now_s += 1.0
    assert dog.status(READY).state == "ready"
    clock.now_s += 1.5
    assert dog.status(READY).state == "degraded" and dog.stuck() == [("slow", 2.5)]
    dog.end(qid)
    assert dog.status(READY) is READY


def test_a_blocked_handler_marks_the_service_degraded_then_ready_again():
    hub = MemoryHub()
    service_bus, client = MemoryBus("wd", hub), MemoryBus("wd", hub)
    release, entered, stop = threading.Event(), threading.Event(), threading.Event()

    def blocking(_key, req: TranslateRequest) -> TranslateResult:
        entered.set()
        release.wait(10)  # bounded: a failing test must not hang the suite
        return TranslateResult(translator="fake", model="none", tokens=req.text)

    def wire(bus):
        bus.serve(bus.keys.translate("fake"), TranslateRequest, blocking)
        return READY

    states: list[str] = []
    seen = {"degraded": threading.Event(), "ready-again": threading.Event()}

    def on_status(_key, st: ServiceStatus) -> None:
        states.append(st.state)
        if st.state == "degraded":
            seen["degraded"].set()
        elif st.state == "ready" and seen["degraded"].is_set():
            seen["ready-again"].set()

    client.subscribe(client.keys.status("planner", "default"), ServiceStatus, on_status)
    up = threading.Event()
    client.watch_alive(client.keys.alive("planner", "default"), lambda _k, alive: alive and up.set())
    settings = ServiceSettings(vessel="wd", query_budget_s=0.2)
    runner = threading.Thread(target=run_service, args=("planner", settings, wire, stop, service_bus), daemon=True)
    runner.start()
    asker = None
    try:
        assert up.wait(5), "the service never announced itself"
        asker = threading.Thread(target=lambda: client.request_one(client.keys.translate("fake"),
                                                                   TranslateRequest(text="x"), TranslateResult, 10),
                                 daemon=True)
        asker.start()
        assert entered.wait(5)
        assert seen["degraded"].wait(5), f"no degraded status was published (saw {states})"
        # a status query is answered while the worker is stuck, and tells the truth
        answer = client.request_one(client.keys.status("planner", "default"), StatusQuery(), ServiceStatus)
        assert answer.state == "degraded" and "past its 0.2 s budget" in answer.detail
        assert "/translate/fake has run" in answer.detail
        verdict, code = alive_verdict("planner", "default", "wd", True, answer)
        assert code == 1 and verdict.startswith("planner default is degraded: a query on ")
        services = [ServiceInfo(service="planner", name="default", state="degraded"),
                    ServiceInfo(service="translator", name="default", state="ready")]
        assert health_status(services) == "degraded"
        release.set()
        asker.join(5)
        assert seen["ready-again"].wait(5), f"the service did not say ready again (saw {states})"
        answer = client.request_one(client.keys.status("planner", "default"), StatusQuery(), ServiceStatus)
        assert answer.state == "ready"
        assert alive_verdict("planner", "default", "wd", True, answer) == ("alive: ready", 0)
    finally:
        release.set()
        stop.set()
        runner.join(5)
    assert not runner.is_alive()


def test_alive_verdicts():
    assert alive_verdict("asr", "default", "v", False, None) == ("asr default is not alive on vessel v", 1)
    text, code = alive_verdict("asr", "default", "v", True, "no service answered on k within 2 s")
    assert code == 1 and "did not answer a status query" in text
    restarted = READY.model_copy(update={"restarts": 2, "last_exit": -9})
    assert alive_verdict("planner", "default", "v", True, restarted) == \
        ("alive: ready (restarted 2 times, last exit -9)", 0)


def test_health_is_ok_only_with_a_planner_and_a_translator_and_nothing_degraded():
    ok = [ServiceInfo(service="planner", name="default", state="ready"),
          ServiceInfo(service="translator", name="default", state="ready")]
    assert health_status(ok) == "ok"
    assert health_status(ok[:1]) == "degraded"
    assert health_status([*ok, ServiceInfo(service="asr", name="default", state="degraded")]) == "degraded"
