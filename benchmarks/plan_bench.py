"""Planner throughput on a 1,000-command mission: prints waypoints per second.

The mission mixes every command kind; the baseline line is the same mission's commands parsed
only (no geodesy), measured in the same run, so the ratio says what planning adds.
"""

from __future__ import annotations

import random
import statistics
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from services.planner.pipeline import plan_and_check  # noqa: E402
from shared.language import parse_mission  # noqa: E402


def mission_tokens(n: int, seed: int = 0) -> str:
    rng = random.Random(seed)
    parts = ["[S: 38.7969, -75.1538]", "[Mv: 0, 50, 1, n, n]"]
    kinds = ["Mv", "Mv", "Az", "Cr", "Sp", "Tr"]
    while len(parts) < n - 1:
        k = rng.choice(kinds)
        if k == "Mv":
            parts.append(f"[Mv: {rng.randrange(0, 360, 15)}, {rng.randint(20, 200)}, 1, n, n]")
        elif k == "Az":
            parts.append(f"[Az: d, {rng.randint(2, 50)}]")
        elif k == "Cr":
            parts.append(f"[Cr: {rng.randint(1, 3)}, {rng.randint(10, 60)}, cw, n, n]")
        elif k == "Sp":
            parts.append(f"[Sp: {rng.randint(2, 4)}, {rng.randint(20, 80)}, ccw, n, n]")
        else:
            parts.append(f"[Tr: left, {rng.randint(10, 30)}, {rng.randint(60, 200)}, n, n]")
    parts.append("[E: 38.7969, -75.1538]")
    return " ".join(parts)


def main() -> None:
    tokens = mission_tokens(1000)
    parse_times, plan_times = [], []
    for _ in range(5):
        t = time.perf_counter()
        mission = parse_mission(tokens)
        parse_times.append(time.perf_counter() - t)
        t = time.perf_counter()
        plan = plan_and_check(mission)
        plan_times.append(time.perf_counter() - t)
    parse_s, plan_s = statistics.median(parse_times), statistics.median(plan_times)
    n = len(plan.waypoints)
    print(f"commands 1000  waypoints {n}")
    print(f"parse only (baseline)  {parse_s * 1000:.1f} ms")
    print(f"plan + checks          {plan_s * 1000:.1f} ms  ({plan_s / parse_s:.1f}x the parse)")
    print(f"waypoints per second   {n / plan_s:,.0f}")


if __name__ == "__main__":
    main()
