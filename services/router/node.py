"""Router process: listens on the configured endpoints until stopped."""

from __future__ import annotations

import logging
from typing import Annotated

from pydantic import Field, field_validator
from pydantic_settings import BaseSettings, NoDecode, SettingsConfigDict

from shared.bus import zenoh_config
from shared.service import stop_event
from shared.settings import DEFAULT_ENDPOINT, check_endpoint

log = logging.getLogger("w2w.router")
READY_LINE = "w2w-router-ready"


class RouterSettings(BaseSettings):
    model_config = SettingsConfigDict(env_prefix="W2W_ROUTER_", extra="forbid")

    listen: Annotated[list[str], NoDecode] = Field(default_factory=lambda: [DEFAULT_ENDPOINT],
                                                   description="endpoints to listen on, comma-separated")
    connect: Annotated[list[str], NoDecode] = Field(default_factory=list, description="other routers to join (shore, say)")

    @field_validator("listen", "connect", mode="before")
    @classmethod
    def _split(cls, v):
        return [p.strip() for p in v.split(",") if p.strip()] if isinstance(v, str) else v

    @field_validator("listen", "connect")
    @classmethod
    def _endpoints(cls, v: list[str]) -> list[str]:
        return [check_endpoint(e) for e in v]


def main(settings: RouterSettings) -> int:
    import zenoh

    stop = stop_event()
    session = zenoh.open(zenoh_config("router", connect=settings.connect, listen=settings.listen))
    log.info("router listening on %s", ", ".join(settings.listen))
    print(f"{READY_LINE} {' '.join(settings.listen)}", flush=True)  # the launcher waits for this line
    try:
        stop.wait()
    finally:
        session.close()
    return 0
