"""What the exporters share: each command's properties (its path is `geometry.command_paths`)."""

from __future__ import annotations

from shared.language import Mission, print_command


def command_properties(mission: Mission, index: int) -> dict:
    c = mission.commands[index]
    return {"command": index, "kind": c.kind, "tokens": print_command(c), **c.model_dump(exclude={"kind"})}

