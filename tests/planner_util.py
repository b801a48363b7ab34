"""The real planner wiring on a bus, its draft database in a folder the test owns."""

from __future__ import annotations

import functools
import time
from contextlib import contextmanager
from pathlib import Path
from typing import Iterator

from services.planner.drafts import DraftStore
from services.planner.node import PlannerSettings, open_store, wire
from shared.bus import Bus
from shared.service import announce


@contextmanager
def planner_on(bus: Bus, state_dir: Path, **settings) -> Iterator[DraftStore]:
    """Wire and announce a planner on ``bus``; its database is closed (and unlocked) on exit."""
    s = PlannerSettings(vessel=bus.keys.vessel, state_dir=state_dir, **settings)
    store = open_store(s)
    try:
        announce(bus, "planner", s.name, wire(bus, s, store))
        yield store
    finally:
        store.db.close()


@functools.cache
def machine_scale() -> float:
    """How much slower than its design machine this one plans now, measured once per run: the time
    of a reference mission of 10,000 waypoints against the 0.15 s it takes on an idle 2-core
    machine (never below 1). A budget in seconds is multiplied by it, so a loaded CI machine
    checks the same bound on work instead of failing on wall-clock noise."""
    from services.planner.pipeline import plan_and_check

    reference = "[S: 38.7969, -75.1538] " + "[Cr: 1, 9, cw, n, n] " * 900 + "[E: 38.7968, -75.1535]"
    t = time.perf_counter()
    plan_and_check(reference)
    return max(1.0, (time.perf_counter() - t) / 0.15)
