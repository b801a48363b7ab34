"""Load on the whole system: the real processes (`w2w run`'s launcher) on loopback, 50 clients at
once against the page's API, translate and plan each; requests/s and p50/p95/p99 latency, and the
planner's and UI's resident memory before and after.

Bounded: each phase stops after ``--requests`` answers or ``--max-s`` seconds, whichever first.
Loopback only: the stack listens on 127.0.0.1 ports picked free.

    .venv/bin/python benchmarks/load_bench.py [--clients 50] [--requests 1000] [--max-s 60]
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
import threading
import time
import urllib.error
import urllib.request
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from services.launcher import Launcher  # noqa: E402
from tests.stack import RunningStack  # noqa: E402

TEXT = "Start at 38.7969 N, 75.1538 W. Move south 100 m at a depth of 5 m. End at 38.7960 N, 75.1540 W."
TOKENS = ("[S: 38.7969, -75.1538] [Cr: 1, 10, cw, a, 1] [Mv: 180, 30, 1, n, n] "
          "[Tr: left, 100, 14, n, n] [E: 38.7968, -75.1535]")


def rss_mib(pid: int) -> float:
    """Resident set size of a process, from /proc (Linux)."""
    for line in Path(f"/proc/{pid}/status").read_text().splitlines():
        if line.startswith("VmRSS:"):
            return int(line.split()[1]) / 1024
    return float("nan")


def percentile(sorted_s: list[float], q: float) -> float:
    """Nearest-rank percentile of sorted values."""
    if not sorted_s:
        return float("nan")
    rank = max(1, min(len(sorted_s), round(q / 100 * len(sorted_s) + 0.5)))
    return sorted_s[rank - 1]


def load(base: str, path: str, body: dict, clients: int, requests: int, max_s: float) -> dict:
    """``clients`` threads asking in a loop until ``requests`` answers in all or ``max_s``."""
    data = json.dumps(body).encode()
    latencies_s: list[float] = []
    codes: dict[int, int] = {}
    lock = threading.Lock()
    left = [requests]
    deadline = time.monotonic() + max_s
    start = threading.Barrier(clients + 1)

    def client() -> None:
        start.wait()
        while time.monotonic() < deadline:
            with lock:
                if left[0] <= 0:
                    return
                left[0] -= 1
            req = urllib.request.Request(base + path, data=data, method="POST",
                                         headers={"content-type": "application/json"})
            t = time.perf_counter()
            try:
                with urllib.request.urlopen(req, timeout=30) as r:
                    r.read()
                    code = r.status
            except urllib.error.HTTPError as e:
                code = e.code
            except OSError:
                code = 0  # refused or timed out: counted, not hidden
            took = time.perf_counter() - t
            with lock:
                latencies_s.append(took)
                codes[code] = codes.get(code, 0) + 1

    threads = [threading.Thread(target=client, daemon=True) for _ in range(clients)]
    for th in threads:
        th.start()
    start.wait()
    t0 = time.perf_counter()
    for th in threads:
        th.join(max_s + 35)
    wall_s = time.perf_counter() - t0
    lat = sorted(latencies_s)
    return {"requests": len(lat), "wall_s": wall_s, "rps": len(lat) / wall_s if wall_s else 0.0, "codes": codes,
            "p50_ms": percentile(lat, 50) * 1e3, "p95_ms": percentile(lat, 95) * 1e3,
            "p99_ms": percentile(lat, 99) * 1e3}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--clients", type=int, default=50)
    ap.add_argument("--requests", type=int, default=1000, help="answers per phase, at most")
    ap.add_argument("--max-s", type=float, default=60.0, help="seconds per phase, at most")
    args = ap.parse_args()
    if not (1 <= args.clients <= 500 and 1 <= args.requests <= 100_000 and 0 < args.max_s <= 600):
        ap.error("clients 1..500, requests 1..100000, max-s (0, 600]")
    with tempfile.TemporaryDirectory() as tmp, RunningStack(Path(tmp), vessel="load") as s:
        launcher: Launcher = s.launcher
        pids = {name: launcher.process(key).pid for name, key in (("planner", "planner/default"), ("ui", "ui/ui"))}
        before = {name: rss_mib(pid) for name, pid in pids.items()}
        phases = {"translate": ("/api/translate", {"text": TEXT, "author": "load"}),
                  "plan": ("/api/plan", {"tokens": TOKENS, "author": "load"})}
        results = {name: load(s.base, path, body, args.clients, args.requests, args.max_s)
                   for name, (path, body) in phases.items()}
        after = {name: rss_mib(pid) for name, pid in pids.items()}
    print(f"load: {args.clients} concurrent clients, at most {args.requests} requests or {args.max_s:g} s per phase")
    for name, r in results.items():
        print(f"{name:>9}: {r['requests']} requests in {r['wall_s']:.1f} s = {r['rps']:.1f} req/s; "
              f"p50 {r['p50_ms']:.0f} ms, p95 {r['p95_ms']:.0f} ms, p99 {r['p99_ms']:.0f} ms; status codes {r['codes']}")
    for name in pids:
        print(f"{name:>9} RSS: {before[name]:.1f} MiB before, {after[name]:.1f} MiB after "
              f"({after[name] - before[name]:+.1f} MiB)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
