"""CSV: one row per waypoint, with the command it came from."""

from __future__ import annotations

import csv
import io

from shared.language import Mission, format_number, print_command
from shared.plan import Plan

COLUMNS = ("seq", "command", "kind", "lat", "lon", "depth_m", "altitude_m", "speed_mps", "tokens")


def _num(v: float | None) -> str:
    return "" if v is None else format_number(v)


def to_csv(mission: Mission, plan: Plan) -> str:
    out = io.StringIO()
    writer = csv.writer(out, lineterminator="\n")
    writer.writerow(COLUMNS)
    for seq, w in enumerate(plan.waypoints):
        c = mission.commands[w.command]
        writer.writerow([seq, w.command, c.kind, _num(w.lat), _num(w.lon), _num(w.depth_m),
                         _num(w.altitude_m), _num(w.speed_mps), print_command(c)])
    return out.getvalue()
