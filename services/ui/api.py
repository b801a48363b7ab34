"""Request and response bodies of the HTTP API (the bus messages are reused as they are)."""

from __future__ import annotations

from pydantic import BaseModel, ConfigDict, Field, field_validator

from shared.messages import BASE_VERSION_HELP, Doubt, Draft, ServiceInfo
from shared.plan import Plan


# JSON integers stay exact up to 2^53; a version beyond it is no version the planner could hold,
# and SQLite's 64-bit integers would overflow on some of them.
MAX_VERSION = 2 ** 53


def utf8_text(value):
    """Refuse strings that are not Unicode text: JSON's escapes can carry a lone surrogate
    (``"\\ud800"``), which Python keeps but no UTF-8 encoder (the bus, SQLite) can write."""
    if isinstance(value, str):
        try:
            value.encode("utf-8")
        except UnicodeEncodeError as exc:
            raise ValueError(f"not Unicode text: {exc.reason} at character {exc.start}") from None
    return value


class _Body(BaseModel):
    model_config = ConfigDict(extra="forbid")

    @field_validator("*")
    @classmethod
    def _text(cls, v):
        return utf8_text(v)


class TranslateBody(_Body):
    text: str = Field(min_length=1, max_length=4000)
    translator: str | None = Field(default=None, description="a translator's name; any live one when absent")
    author: str = Field(default="operator", min_length=1, max_length=100)
    base_version: int | None = Field(default=None, ge=0, le=MAX_VERSION, description=BASE_VERSION_HELP)
    from_speech: bool = Field(default=False, description="the text is what the speech recogniser heard: the "
                                                         "commands with values recognisers mishear are marked")


class PlanBody(_Body):
    tokens: str = Field(min_length=1, max_length=20_000)
    author: str = Field(default="operator", min_length=1, max_length=100)
    text: str | None = Field(default=None, max_length=4000)
    base_version: int | None = Field(default=None, ge=0, le=MAX_VERSION, description=BASE_VERSION_HELP)


class StepBody(_Body):
    """Undo or redo."""

    author: str = Field(default="operator", min_length=1, max_length=100)
    base_version: int | None = Field(default=None, ge=0, le=MAX_VERSION, description=BASE_VERSION_HELP)


class ApproveBody(_Body):
    version: int = Field(ge=1, le=MAX_VERSION)
    author: str = Field(default="operator", min_length=1, max_length=100)


class UploadBody(_Body):
    version: int = Field(ge=1, le=MAX_VERSION)
    author: str = Field(default="operator", min_length=1, max_length=100)
    to: str | None = Field(default=None, max_length=200, description="vehicle address; the planner's default when absent")


class LoginBody(_Body):
    name: str = Field(min_length=1, max_length=64)
    password: str = Field(min_length=1, max_length=1000)


class Me(BaseModel):
    name: str
    role: str
    expires_at_s: float | None
    sign_in: bool = Field(description="whether this UI asks operators to sign in")


class TranslateResponse(BaseModel):
    tokens: str
    plan: Plan
    draft: Draft
    translator: str
    confidence: list[float]
    uncertain: list[Doubt] = Field(default_factory=list,
                                   description="commands the translator is not sure of; the page asks an operator "
                                               "to confirm each before it approves")


class Health(BaseModel):
    status: str
    vessel: str
    services: list[ServiceInfo]


class ErrorBody(BaseModel):
    detail: str


class ConflictBody(BaseModel):
    """409: the draft moved on from ``base_version``; nothing was written."""

    detail: str
    base_version: int
    current_version: int
    changed_by: str
    authors: list[str]
    current: Draft | None
    tokens: str | None = Field(default=None, description="/api/translate: the translation that was not applied, "
                               "to re-apply without translating again")
    text: str | None = None


class FieldInfo(BaseModel):
    name: str = Field(description="the command model's field")
    label: str
    unit: str = Field(description="°, m, m/s, or empty")


class CommandInfo(BaseModel):
    """One command of the W2W language as the page's legend shows it (from the registry)."""

    symbol: str
    name: str
    summary: str
    aliases: list[str]
    fields: list[FieldInfo] = Field(description="the arguments in token order")
    color: str
    icon: str
    arc: bool = Field(description="its waypoints sample a curve: only its ends are numbered")
