"""What the exporters share: the waypoints of each command, with the leg that leads into it."""

from __future__ import annotations

from shared.language import Mission, print_command
from shared.plan import Plan, Waypoint


def command_paths(mission: Mission, plan: Plan) -> list[list[Waypoint]]:
    """For each command, the waypoint it starts from (the previous one) and its own waypoints,
    so that a map drawing one command's layer draws the leg it travels."""
    own: list[list[Waypoint]] = [[] for _ in mission.commands]
    for w in plan.waypoints:
        own[w.command].append(w)
    paths: list[list[Waypoint]] = []
    previous: Waypoint | None = None
    for points in own:
        lead = [previous] if previous is not None and points else []
        paths.append(lead + points)
        if points:
            previous = points[-1]
    return paths


def command_properties(mission: Mission, index: int) -> dict:
    c = mission.commands[index]
    return {"command": index, "kind": c.kind, "tokens": print_command(c), **c.model_dump(exclude={"kind"})}

