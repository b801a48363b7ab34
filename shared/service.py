"""Running a service: open the bus, wire it, announce it, wait for a stop signal, clean up."""

from __future__ import annotations

import logging
import signal
import threading
import time
from types import FrameType
from typing import Callable

from shared.bus import Bus, Declared, ZenohBus
from shared.messages import ServiceStatus, StatusQuery
from shared.settings import ServiceSettings
from shared.watchdog import Watchdog

log = logging.getLogger("w2w.service")


def setup_logging(level: str = "INFO") -> None:
    logging.basicConfig(level=level, format="%(asctime)s %(name)s %(levelname)s %(message)s")


def stop_event() -> threading.Event:
    """Set on SIGINT or SIGTERM, so every service stops the same way under a launcher or compose."""
    ev = threading.Event()

    def handler(signum: int, frame: FrameType | None) -> None:
        ev.set()

    signal.signal(signal.SIGINT, handler)
    signal.signal(signal.SIGTERM, handler)
    return ev


def supervised(status: ServiceStatus, settings: ServiceSettings) -> ServiceStatus:
    """The status with what the supervisor told this run: how often it was restarted, and how
    the run before it ended."""
    if settings.restarts == 0 and settings.last_exit is None:
        return status
    return status.model_copy(update={"restarts": settings.restarts, "last_exit": settings.last_exit})


def announce(bus: Bus, service: str, name: str, status: ServiceStatus | Callable[[], ServiceStatus]) -> Declared:
    """Publish the status, answer status queries from late joiners, and hold the liveliness
    token that says the service is up. A callable status is asked afresh for each query (a
    service whose figures change, such as the recogniser's real-time factor)."""
    key = bus.keys.status(service, name)
    current = status if callable(status) else (lambda: status)
    bus.publish(key, current())
    bus.serve(key, StatusQuery, lambda _k, _q: current(), watched=False)
    return bus.declare_alive(bus.keys.alive(service, name))


def watched_status(status: ServiceStatus | Callable[[], ServiceStatus], settings: ServiceSettings,
                   watchdog: Watchdog | None) -> Callable[[], ServiceStatus]:
    """The status to announce: the service's own, with the supervisor's counts and the
    watchdog's verdict applied."""
    base = status if callable(status) else (lambda: status)

    def current() -> ServiceStatus:
        st = supervised(base(), settings)
        return watchdog.status(st) if watchdog is not None else st

    return current


def run_service(service: str, settings: ServiceSettings,
                wire: Callable[[Bus], ServiceStatus | Callable[[], ServiceStatus]], stop: threading.Event | None = None,
                bus: Bus | None = None, closing: Callable[[], object] | None = None) -> int:
    """Wire the service onto a bus, then hold it until stopped. ``wire`` returns the status to
    announce; it is called before the liveliness token exists, so nobody sees a half-wired service.
    ``closing`` stops what the service runs beside its handlers (threads that publish) while the
    bus is still open."""
    stop = stop or stop_event()
    bus = bus or ZenohBus.open(settings.vessel, settings.connect, identity=settings.identity(service))
    status_key = bus.keys.status(service, settings.name)
    current: Callable[[], ServiceStatus] | None = None

    def verdict_changed(_stuck: bool) -> None:
        if current is not None:  # published as it happens: the UI hears of it without asking
            bus.publish(status_key, current())

    watchdog = Watchdog(settings.query_budget_s, verdict_changed)
    bus.watchdog = watchdog  # before wiring: every query the service serves is watched
    try:
        current = watched_status(wire(bus), settings, watchdog)
        watchdog.start()
        announce(bus, service, settings.name, current)
        log.info("%s %s ready on vessel %s via %s", service, settings.name, settings.vessel, settings.connect)
        stop.wait()
        bus.publish(status_key, current().model_copy(update={"state": "stopping", "at_s": time.time()}))
    finally:
        if closing is not None:
            closing()
        watchdog.close()
        bus.close()
    return 0
