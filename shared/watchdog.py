"""A watchdog on a service's worker: which queries are being handled now, and since when.

A handler that never returns (a planner stuck in a loop) leaves the process alive and its
liveliness token held, so liveliness alone says "up" for a service that answers nobody. The
watchdog turns "a query has been running longer than its budget" into the service's status
(``degraded``), which the UI's health and ``w2w alive`` read. It waits on a condition until the
next deadline, so a change of verdict is published as it happens, without polling.
"""

from __future__ import annotations

import itertools
import logging
import threading
import time
from typing import Callable, TypeVar

from shared.messages import ServiceStatus

T = TypeVar("T")

log = logging.getLogger("w2w.watchdog")

Stuck = list[tuple[str, float]]  # (query key, seconds it has run)


def stuck_queries(in_flight: dict[int, tuple[str, float]], budget_s: float, now_s: float) -> Stuck:
    """The queries among ``in_flight`` (id -> (key, start time)) that have run past the budget,
    longest first."""
    over = [(key, now_s - start) for key, start in in_flight.values() if now_s - start > budget_s]
    return sorted(over, key=lambda kv: -kv[1])


def degraded(status: ServiceStatus, stuck: Stuck, budget_s: float) -> ServiceStatus:
    """The status as the watchdog sees it: unchanged while no query is stuck, else ``degraded``
    naming the query that has run longest."""
    if not stuck or status.state == "stopping":
        return status
    key, age_s = stuck[0]
    more = f" (and {len(stuck) - 1} more)" if len(stuck) > 1 else ""
    return status.model_copy(update={"state": "degraded", "at_s": time.time(),
                                     "detail": f"a query on {key} has run {age_s:.1f} s, past its "
                                               f"{budget_s:g} s budget{more}"})


class Watchdog:
    def __init__(self, budget_s: float, on_change: Callable[[bool], None] | None = None,
                 clock: Callable[[], float] = time.monotonic) -> None:
        if not budget_s > 0:
            raise ValueError(f"a watchdog budget must be positive, not {budget_s!r}")
        self.budget_s = budget_s
        self.clock = clock
        self._on_change = on_change
        self._in_flight: dict[int, tuple[str, float]] = {}
        self._ids = itertools.count()
        self._cond = threading.Condition()
        self._closed = False
        self._was_stuck = False
        self._thread: threading.Thread | None = None

    # -- the worker's side -----------------------------------------------------------------
    def begin(self, key: str) -> int:
        with self._cond:
            qid = next(self._ids)
            self._in_flight[qid] = (key, self.clock())
            self._cond.notify_all()
        return qid

    def end(self, qid: int) -> None:
        with self._cond:
            self._in_flight.pop(qid, None)
            self._cond.notify_all()

    def watch(self, key: str, handler: Callable[[], T]) -> T:
        """Run ``handler`` as one watched query on ``key``."""
        qid = self.begin(key)
        try:
            return handler()
        finally:
            self.end(qid)

    # -- the verdict -------------------------------------------------------------------------
    def stuck(self) -> Stuck:
        with self._cond:
            return stuck_queries(self._in_flight, self.budget_s, self.clock())

    def status(self, status: ServiceStatus) -> ServiceStatus:
        return degraded(status, self.stuck(), self.budget_s)

    def start(self) -> "Watchdog":
        """Call ``on_change(stuck)`` whenever the verdict changes, from a thread of its own."""
        self._thread = threading.Thread(target=self._run, daemon=True, name="watchdog")
        self._thread.start()
        return self

    def close(self) -> None:
        with self._cond:
            self._closed = True
            self._cond.notify_all()
        if self._thread is not None:
            self._thread.join(timeout=5)

    def _run(self) -> None:
        while True:
            with self._cond:
                if self._closed:
                    return
                now = self.clock()
                is_stuck = bool(stuck_queries(self._in_flight, self.budget_s, now))
                changed, self._was_stuck = is_stuck != self._was_stuck, is_stuck
                # sleep until the earliest query still within its budget would pass it, or until
                # a query begins or ends; with nothing in flight, until something happens
                pending = [start + self.budget_s - now for _, start in self._in_flight.values()
                           if now - start <= self.budget_s]
                timeout = max(min(pending), 0.0) + 1e-3 if pending else None
                if not changed:
                    self._cond.wait(timeout)
                    continue
            if is_stuck:
                log.warning("a query has run past its %g s budget: %s", self.budget_s, self.stuck())
            else:
                log.info("no query past its budget any more")
            if self._on_change is not None:
                try:
                    self._on_change(is_stuck)
                except Exception:  # publishing the verdict failed (a closing bus): the next change tries again
                    log.exception("could not publish the watchdog's verdict")
