"""Item-by-item comparison of what was sent with what the vehicle stored."""

from __future__ import annotations

from ..mission_items import MissionItem

# A frame and its _INT twin mean the same thing; the vehicle may answer with either.
_SAME_FRAME = {0: 0, 5: 0, 3: 3, 6: 3, 10: 10, 11: 10, 2: 2}
COORD_STEP_DEG = 1e-7
ALT_TOL_M = 0.01


def _close(a: float, b: float) -> bool:
    return abs(a - b) <= 1e-5 * max(1.0, abs(a), abs(b))  # params travel as float32


def compare_items(sent: list[MissionItem], stored: list[MissionItem]) -> list[str]:
    """Differences as sentences; empty when the vehicle holds the mission intact. Item 0 is the
    home position, which ArduPilot replaces with its own, so it is not compared."""
    problems = []
    if len(sent) != len(stored):
        problems.append(f"the vehicle holds {len(stored)} items, {len(sent)} were sent")
    for seq, (a, b) in enumerate(zip(sent, stored)):
        if seq == 0:
            continue
        where = f"item {seq}"
        if a.command != b.command:
            problems.append(f"{where}: command {b.command}, sent {a.command}")
            continue
        if _SAME_FRAME.get(a.frame, a.frame) != _SAME_FRAME.get(b.frame, b.frame):
            problems.append(f"{where}: frame {b.frame}, sent {a.frame}")
        for name, x, y in (("lat", a.lat, b.lat), ("lon", a.lon, b.lon)):
            if abs(round(x / COORD_STEP_DEG) - round(y / COORD_STEP_DEG)) > 1:
                problems.append(f"{where}: {name} {y:.7f}, sent {x:.7f}")
        if abs(a.alt - b.alt) > ALT_TOL_M:
            problems.append(f"{where}: altitude {b.alt:.3f} m, sent {a.alt:.3f} m")
        for i, (x, y) in enumerate(zip(a.params, b.params), 1):
            if not _close(x, y):
                problems.append(f"{where}: param{i} {y:g}, sent {x:g}")
    return problems
