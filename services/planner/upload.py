"""Uploading an approved draft: when it is refused, and what the vehicle service is asked to load."""

from __future__ import annotations

from shared.language import parse_mission, print_command
from shared.messages import Draft, MissionItemSpec, MissionLoad

from .mission_items import commanded_items, home_item


def refuse_reason(draft: Draft | None, version: int) -> str | None:
    if draft is None:
        return "there is no draft"
    if draft.version != version:
        return f"version {version} is not the current draft (version {draft.version})"
    if not draft.approved:
        return f"version {version} is not approved: approve it first"
    if draft.plan is None or not draft.plan.waypoints:
        return "the draft has no planned waypoints"
    return None


def mission_load(draft: Draft, author: str, to: str | None) -> MissionLoad:
    """What the vehicle service is asked to load for an approved draft: the MAVLink items (item 0
    home), each with the W2W command it flies, and the commands themselves for its progress."""
    mission = parse_mission(draft.tokens)
    home = home_item(draft.plan)
    items = [(home, None), *commanded_items(mission, draft.plan)]
    return MissionLoad(version=draft.version, author=author, to=to, commands=[print_command(c) for c in mission.commands],
                       items=[MissionItemSpec(command=i.command, frame=i.frame, params=list(i.params), lat=i.lat,
                                              lon=i.lon, alt=i.alt, w2w_command=index) for i, index in items])
