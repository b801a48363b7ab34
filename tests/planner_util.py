"""The real planner wiring on a bus, its draft database in a folder the test owns."""

from __future__ import annotations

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
