"""Edits per second through the HTTP API with the draft database, against the in-memory store
it replaced (same run), and the planner's memory after 10,000 versions.

Both planners are real processes on a real Zenoh router on loopback: the database one is
``w2w planner --state DIR``; the baseline is this file's ``--memory-planner`` (the old store:
every version a Draft in a Python list). Edits go through the UI's FastAPI app (in this process,
over Zenoh) as the page sends them: ``POST /api/plan`` with ``base_version``. Memory is the
planner process's resident set (VmRSS), read from /proc.

    .venv/bin/python benchmarks/draft_bench.py [--rate-edits 500] [--versions 10000]
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from shared.language import parse_mission  # noqa: E402
from shared.messages import ApproveReply, Draft, HistoryReply  # noqa: E402

MISSION = ("[S: 38.7969, -75.1538] [Cr: 1, 10, cw, a, 1] [Mv: 180, {n}, 1, n, n] [Mv: 180, 10, 1, n, n] "
           "[Mv: 180, 100, 1, n, n] [Tr: left, 14, 100, n, n] [E: 38.7968, -75.1535]")


class MemoryDrafts:
    """The store the database replaced, as it was: every version held in a list in memory.
    Only what the edit path uses is here; a crash loses all of it."""

    location = "memory (lost on exit)"

    def __init__(self, vessel: str) -> None:
        from services.planner.profile import load_profile

        self.vessel, self.profile, self.geofence = vessel, load_profile(), None
        self.versions: list[Draft] = []
        self._lock = threading.Lock()

    @property
    def current(self) -> Draft | None:
        return self.versions[-1] if self.versions else None

    def propose(self, tokens: str, author: str, text: str | None = None, base_version: int | None = None) -> Draft:
        from services.planner.drafts import StaleBase
        from services.planner.pipeline import plan_and_check
        from shared.messages import Conflict

        plan = plan_and_check(parse_mission(tokens), self.profile, self.geofence)
        with self._lock:
            if base_version is not None and base_version != len(self.versions):
                raise StaleBase(Conflict(base_version=base_version, current_version=len(self.versions)))
            draft = Draft(vessel=self.vessel, version=len(self.versions) + 1, tokens=plan.tokens, text=text,
                          author=author, changed_at_s=time.time(), plan=plan)
            self.versions.append(draft)
        return draft

    def get(self, version: int | None = None) -> Draft | None:
        if version is None:
            return self.current
        return self.versions[version - 1] if 1 <= version <= len(self.versions) else None

    def history(self, before=None, limit=30) -> HistoryReply:
        return HistoryReply(versions=[], current_version=len(self.versions) or None)

    def approve(self, version: int, author: str):
        return ApproveReply(approved=False, version=version, error="not in the baseline"), None

    def undo(self, *a, **k):
        raise NotImplementedError

    redo = undo


def memory_planner(vessel: str, connect: str) -> int:
    """Child process: the planner wiring around the in-memory baseline store."""
    from services.planner.node import PlannerSettings, wire
    from shared.service import run_service, setup_logging

    setup_logging("WARNING")
    settings = PlannerSettings(vessel=vessel, connect=[connect])
    store = MemoryDrafts(vessel)
    return run_service("planner", settings, lambda bus: wire(bus, settings, store))


def rss_mib(pid: int) -> float:
    for line in Path(f"/proc/{pid}/status").read_text().splitlines():
        if line.startswith("VmRSS:"):
            return int(line.split()[1]) / 1024
    raise RuntimeError("no VmRSS")


def start_router(endpoint: str) -> subprocess.Popen:
    from services.router.node import READY_LINE

    proc = subprocess.Popen([sys.executable, "-m", "services.cli", "router"], cwd=ROOT, text=True,
                            stdout=subprocess.PIPE, env={**os.environ, "W2W_ROUTER_LISTEN": endpoint})
    for line in proc.stdout:
        if line.startswith(READY_LINE):
            threading.Thread(target=proc.stdout.read, daemon=True).start()  # keep draining its output
            return proc
    raise RuntimeError(f"the router did not start (exit code {proc.wait()})")


def run(kind: str, endpoint: str, state: Path, rate_edits: int, versions: int) -> dict:
    from fastapi.testclient import TestClient

    from services.ui.app import UISettings, create_app
    from shared.bus import ZenohBus

    vessel = f"bench-{kind}"
    env = {**os.environ, "W2W_VESSEL": vessel, "W2W_CONNECT": endpoint, "W2W_STATE_DIR": str(state)}
    argv = ([sys.executable, "-m", "services.cli", "planner"] if kind == "database" else
            [sys.executable, __file__, "--memory-planner", vessel, endpoint])
    planner = subprocess.Popen(argv, cwd=ROOT, env=env)
    watcher = ZenohBus.open(vessel, [endpoint])
    up = threading.Event()
    watcher.watch_alive(watcher.keys.alive("planner", "default"), lambda key, alive: alive and up.set())
    try:
        if not up.wait(60):
            raise RuntimeError(f"the {kind} planner did not come up")
        with TestClient(create_app(UISettings(vessel=vessel, connect=[endpoint]))) as client:
            def edit(n: int, base: int) -> float:
                t = time.perf_counter()
                r = client.post("/api/plan", json={"tokens": MISSION.format(n=10 + n % 500), "author": "bench",
                                                   "base_version": base})
                if r.status_code != 200:
                    raise RuntimeError(f"edit {n}: {r.status_code} {r.text[:200]}")
                return time.perf_counter() - t

            for n in range(20):  # warm up the paths (imports, connections)
                edit(n, n)
            rss_start = rss_mib(planner.pid)
            t0 = time.perf_counter()
            latencies = [edit(n, n) for n in range(20, 20 + rate_edits)]
            elapsed = time.perf_counter() - t0
            done = 20 + rate_edits
            for n in range(done, versions):
                edit(n, n)
            rss_end = rss_mib(planner.pid)
    finally:
        watcher.close()
        planner.terminate()
        planner.wait(30)
    size = sum(f.stat().st_size for f in state.glob(f"{vessel}.sqlite3*")) if kind == "database" else 0
    return {"edits_per_s": rate_edits / elapsed, "p50_ms": statistics.median(latencies) * 1000,
            "p95_ms": statistics.quantiles(latencies, n=20)[18] * 1000, "rss_start": rss_start, "rss_end": rss_end,
            "file_mib": size / 2**20}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rate-edits", type=int, default=500, help="timed edits per store")
    ap.add_argument("--versions", type=int, default=10_000, help="versions before memory is read")
    ap.add_argument("--memory-planner", nargs=2, metavar=("VESSEL", "ENDPOINT"), help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.memory_planner:
        sys.exit(memory_planner(*args.memory_planner))
    from tests.stack import free_port

    endpoint = f"tcp/127.0.0.1:{free_port()}"
    router = start_router(endpoint)
    try:
        with tempfile.TemporaryDirectory() as tmp:
            results = {kind: run(kind, endpoint, Path(tmp), args.rate_edits, args.versions)
                       for kind in ("memory", "database")}
    finally:
        router.terminate()
        router.wait(30)
    print(f"edits through POST /api/plan with base_version, {args.rate_edits} timed; memory after "
          f"{args.versions:,} versions (planner VmRSS)")
    for kind, label in (("memory", "in-memory store (baseline)"), ("database", "SQLite, WAL, synchronous=FULL")):
        r = results[kind]
        print(f"{label:31s} {r['edits_per_s']:7.1f} edits/s  p50 {r['p50_ms']:5.1f} ms  p95 {r['p95_ms']:5.1f} ms  "
              f"planner {r['rss_start']:6.1f} -> {r['rss_end']:6.1f} MiB"
              + (f"  file {r['file_mib']:.1f} MiB" if kind == "database" else ""))
    db, mem = results["database"], results["memory"]
    print(f"database / memory: {db['edits_per_s'] / mem['edits_per_s']:.2f}x the edit rate, "
          f"{db['rss_end'] - db['rss_start']:+.1f} MiB against {mem['rss_end'] - mem['rss_start']:+.1f} MiB "
          f"of growth over the run")


if __name__ == "__main__":
    main()
