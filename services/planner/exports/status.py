"""What an exported file says about the draft it came from: approved (by whom, bound to which
content) or not. An unapproved export is given only when asked for, and then says so in its name
and, where the format has a place for it, inside (GeoJSON properties, a ``w2w`` member of the
``.plan``); KML and CSV carry it in the name alone."""

from __future__ import annotations

import json

from shared.messages import Draft

from . import FORMATS


def export_status(draft: Draft) -> dict:
    errors = sum(1 for c in draft.plan.checks if c.level == "error") if draft.plan else 0
    status = {"approval_status": "approved" if draft.approved else "unapproved", "draft_version": draft.version,
              "error_checks": errors}
    if draft.approved:
        status.update(approved_by=draft.approved_by, content_hash=draft.content_hash)
    return status


def export_refusal(draft: Draft, unapproved_ok: bool) -> str | None:
    if draft.approved or unapproved_ok:
        return None
    return (f"version {draft.version} is not approved: approve it first, or ask for an unapproved copy "
            "(?unapproved=1), which says so in its name and content")


def file_name(draft: Draft, fmt: str) -> str:
    return f"mission-v{draft.version}{'' if draft.approved else '-unapproved'}{FORMATS[fmt].suffix}"


def mark(fmt: str, text: str, status: dict) -> str:
    """The export ``text`` with ``status`` written into it where the format allows."""
    if fmt == "geojson":
        doc = json.loads(text)
        for feature in doc["features"]:
            feature["properties"].update(status)
        return json.dumps(doc, indent=1)
    if fmt == "qgc":
        doc = json.loads(text)
        doc["w2w"] = status  # QGroundControl ignores members it does not know
        return json.dumps(doc, indent=1)
    return text
