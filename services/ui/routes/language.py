"""The W2W language as the page needs it: the commands' legend, from the language's registry."""

from __future__ import annotations

from fastapi import APIRouter

from shared.language import COMMANDS, FIELDS

from ..api import CommandInfo, FieldInfo

router = APIRouter(prefix="/api")


@router.get("/commands", response_model=list[CommandInfo])
def commands() -> list[CommandInfo]:
    """Every command, in the registry's order: open to all, as the language contract is."""
    return [CommandInfo(symbol=symbol, name=spec.name, summary=spec.summary, aliases=list(spec.aliases),
                        fields=[FieldInfo(name=f, label=FIELDS[f].label, unit=FIELDS[f].unit) for f in spec.args],
                        color=spec.color, icon=spec.icon, arc=spec.arc)
            for symbol, spec in COMMANDS.items()]
