"""The UI service's settings (``W2W_*`` variables or flags), validated at start."""

from __future__ import annotations

import re
from pathlib import Path
from typing import Annotated

from pydantic import Field, field_validator
from pydantic_settings import NoDecode

from shared.settings import ServiceSettings


class UISettings(ServiceSettings):
    name: str = "ui"
    host: str = "127.0.0.1"
    port: int = Field(default=8000, ge=1, le=65535)
    translate_timeout_s: float = Field(default=10.0, gt=0, le=120)
    plan_timeout_s: float = Field(default=10.0, gt=0, le=120)
    vehicle_timeout_s: float = Field(default=30.0, gt=0, le=300, description="longest a start, pause or abort "
                                     "may wait for the vehicle's acknowledgements")
    tiles_url: str | None = Field(default=None, description="optional tile layer, e.g. http://127.0.0.1:8080/{z}/{x}/{y}.png")
    users: Path | None = Field(default=None, description="user file (w2w users add): operators sign in; "
                               "without it the page is open to anyone who reaches it")
    session_ttl_s: float = Field(default=8 * 3600, ge=60, le=7 * 24 * 3600, description="how long a sign-in lasts")
    secure_cookie: bool = Field(default=False, description="mark the session cookie Secure (behind HTTPS)")
    allowed_origins: Annotated[list[str], NoDecode] = Field(
        default_factory=list, description="origins besides the page's own that may change state or open the "
        "WebSocket, comma-separated (a reverse proxy's https://ops.example.org)")

    @field_validator("allowed_origins", mode="before")
    @classmethod
    def _origins(cls, v):
        if isinstance(v, str):
            v = [p.strip() for p in v.split(",") if p.strip()]
        for origin in v:
            if not re.match(r"^https?://[^/\s]+$", origin):
                raise ValueError(f"{origin!r} is not an origin such as https://ops.example.org (no path)")
        return [o.rstrip("/").lower() for o in v]
