"""A stuck planner is restarted by its supervisor: under a real launcher, a planner whose plan
handler never returns is marked degraded by its watchdog, killed once it has stayed degraded
past the grace, restarted by the same restart policy, and the page's API plans again."""

from __future__ import annotations

import logging
import sys
import threading
import time

from services.launcher import Launcher, RestartPolicy, Stack
from shared.bus import BusError, ZenohBus
from shared.messages import PlanRequest, PlanReply, ServiceStatus
from tests.stack import RunningStack
from tests.stuck_planner import STUCK_AUTHOR

TOKENS = "[S: 38.7969, -75.1538] [Mv: 180, 100, 1, d, 5] [E: 38.796, -75.154]"
QUERY_BUDGET_S = 0.5
DEGRADED_GRACE_S = 1.0
# from the stuck query's start: budget, grace, the 0.1 s first restart delay and a planner's
# start-up (a few seconds on a loaded 2-core machine)
BACK_WITHIN_S = 20.0


class StuckPlannerStack(Stack):
    """The router, the planner and the UI only (plans need nothing else), with the planner run
    as tests/stuck_planner.py."""

    @property
    def services(self) -> list[str]:
        return ["router", "planner", "ui"]

    def processes(self):
        return [(service, name, [sys.executable, "-m", "tests.stuck_planner"] if service == "planner" else argv, env)
                for service, name, argv, env in super().processes()]


def test_a_planner_stuck_past_the_grace_is_killed_restarted_and_plans_again(tmp_path, caplog):
    running = RunningStack(tmp_path, env={"W2W_QUERY_BUDGET_S": str(QUERY_BUDGET_S)})
    running.stack = StuckPlannerStack(**{f: getattr(running.stack, f) for f in running.stack.__dataclass_fields__})
    running.launcher = Launcher(running.stack, start_timeout_s=90, policy=RestartPolicy(degraded_s=DEGRADED_GRACE_S))
    caplog.set_level(logging.WARNING, logger="w2w.launcher")
    with running:
        assert running.call("POST", "/api/plan", {"tokens": TOKENS, "author": "test"})[0] == 200
        bus = ZenohBus.open(running.stack.vessel, [running.stack.endpoint])
        try:
            degraded, back = threading.Event(), threading.Event()

            def on_status(_key: str, st: ServiceStatus) -> None:
                if st.service != "planner":
                    return
                if st.state == "degraded":
                    degraded.set()
                elif st.state == "ready" and degraded.is_set() and st.restarts == 1:
                    back.set()  # the restarted process, not the old one recovering

            bus.subscribe(bus.keys.status("planner", "default"), ServiceStatus, on_status)
            first_pid = running.process("planner/default").pid
            started = time.monotonic()
            outcome: list[BaseException] = []

            def stuck_plan() -> None:
                try:
                    bus.request_one(bus.keys.plan, PlanRequest(tokens=TOKENS, author=STUCK_AUTHOR), PlanReply,
                                    timeout_s=BACK_WITHIN_S)
                except BusError as exc:  # NoReplier is one: the planner died with the query unanswered
                    outcome.append(exc)

            asker = threading.Thread(target=stuck_plan, daemon=True)
            asker.start()
            assert degraded.wait(QUERY_BUDGET_S + 10), "the stuck planner was never reported degraded"
            assert back.wait(BACK_WITHIN_S), f"the planner was not restarted within {BACK_WITHIN_S:g} s"
            back_s = time.monotonic() - started
            asker.join(BACK_WITHIN_S)
            assert not asker.is_alive() and outcome, "the stuck plan was answered, or its caller still waits"
            proc = running.process("planner/default")
            assert proc.pid != first_pid and proc.poll() is None
            # killed by the launcher, no sooner than budget + grace after the stuck query began
            assert back_s > QUERY_BUDGET_S + DEGRADED_GRACE_S
            sup = running.launcher.supervised["planner/default"]
            assert (sup.restarts, sup.last_exit) == (1, -9)
            why = [r.getMessage() for r in caplog.records if "degraded for" in r.getMessage()]
            assert len(why) == 1 and why[0].startswith("planner/default has been degraded for ")
            assert f"past the {DEGRADED_GRACE_S:g} s grace (a query on " in why[0]
            assert "planner/default exited with signal SIGKILL: restart 1 in 0.10 s" in caplog.text
            # the page plans again, from the restarted planner, once the UI has seen it come back (its
            # liveliness token can reach the UI a moment after the planner's own ready status)
            deadline = time.monotonic() + 10
            code, body = running.call("POST", "/api/plan", {"tokens": TOKENS, "author": "test"})
            while code == 503 and time.monotonic() < deadline:
                threading.Event().wait(0.05)  # pacing only: a 503 is answered at once
                code, body = running.call("POST", "/api/plan", {"tokens": TOKENS, "author": "test"})
            assert code == 200, body
            code, health = running.call("GET", "/api/health")
            planner = next(s for s in health["services"] if s["service"] == "planner")
            assert (planner["state"], planner["restarts"], planner["last_exit"]) == ("ready", 1, -9)
        finally:
            bus.close()
