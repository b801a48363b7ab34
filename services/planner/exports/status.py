"""What an exported file says about the draft it came from: approved (by whom, bound to which
content) or not. An unapproved export is given only when asked for, and then says so in its name
and, where the format has a place for it, inside (GeoJSON properties, a ``w2w`` member of the
``.plan``); KML and CSV carry it in the name alone."""

from __future__ import annotations

from shared.language import parse_mission
from shared.messages import Draft, ExportFormat, ExportFormats, ExportReply, ExportRequest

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


def export_reply(draft: Draft | None, req: ExportRequest) -> ExportReply:
    """What the planner answers to an export query, given the version asked for (None: there is none)."""
    f = FORMATS.get(req.format)
    if f is None:
        return ExportReply(outcome="no_format", detail=f"no export format {req.format!r}: choose one of "
                                                       f"{', '.join(FORMATS)}")
    if draft is None:
        return ExportReply(outcome="no_draft", detail="no draft yet" if req.version is None else f"no version {req.version}")
    refusal = export_refusal(draft, req.unapproved)
    if refusal is not None:
        return ExportReply(outcome="not_approved", detail=refusal)
    text = f.mark(f.write(parse_mission(draft.tokens), draft.plan), export_status(draft))
    return ExportReply(outcome="ok", text=text, media_type=f.media_type, file_name=file_name(draft, f.name))


def export_formats() -> ExportFormats:
    return ExportFormats(formats=[ExportFormat(name=f.name, label=f.label, suffix=f.suffix, media_type=f.media_type,
                                               readable=f.reader is not None) for f in FORMATS.values()])
