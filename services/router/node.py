"""Router process: listens on the configured endpoints until stopped.

With a certificate folder it is a secured router: TLS only, mutual, passwords checked against
the deployment's dictionary, and the default-deny access control list of `shared.acl` for the
clients and peer routers it expects.
"""

from __future__ import annotations

import logging
from typing import Annotated

from pathlib import Path

from pydantic import Field, field_validator, model_validator
from pydantic_settings import BaseSettings, NoDecode, SettingsConfigDict

from shared.acl import CLIENTS, access_control
from shared.bus import config_dict, to_zenoh
from shared.certs import ROUTERS, Identity, peer_routers
from shared.keys import check_name
from shared.service import stop_event
from shared.settings import DEFAULT_ENDPOINT, LEASE_MS, check_endpoint, plain_endpoints

log = logging.getLogger("w2w.router")
READY_LINE = "w2w-router-ready"


class RouterSettings(BaseSettings):
    model_config = SettingsConfigDict(env_prefix="W2W_ROUTER_", extra="forbid")

    listen: Annotated[list[str], NoDecode] = Field(default_factory=lambda: [DEFAULT_ENDPOINT],
                                                   description="endpoints to listen on, comma-separated")
    connect: Annotated[list[str], NoDecode] = Field(default_factory=list, description="other routers to join (shore, say)")
    certs: Path | None = Field(default=None, description="certificate folder (w2w certs init): TLS, passwords, ACL")
    identity: str = Field(default="router", description="this router's identity in the certificate folder")
    vessel: str = Field(default="local", description="the vessel whose keys the access control list covers")
    clients: Annotated[list[str], NoDecode] = Field(
        default_factory=lambda: [*CLIENTS], description="identities allowed to connect, comma-separated")
    lease_ms: int | None = Field(default=None, ge=LEASE_MS[0], le=LEASE_MS[1],
                                 description="declare a silent link dead after this many ms")

    @field_validator("listen", "connect", "clients", mode="before")
    @classmethod
    def _split(cls, v):
        return [p.strip() for p in v.split(",") if p.strip()] if isinstance(v, str) else v

    @field_validator("listen", "connect")
    @classmethod
    def _endpoints(cls, v: list[str]) -> list[str]:
        return [check_endpoint(e) for e in v]

    @field_validator("vessel")
    @classmethod
    def _vessel(cls, v: str) -> str:
        return check_name(v, "vessel")

    @field_validator("identity")
    @classmethod
    def _identity(cls, v: str) -> str:
        if v not in ROUTERS:
            raise ValueError(f"a router's identity is one of {', '.join(ROUTERS)}")
        return v

    @field_validator("clients")
    @classmethod
    def _clients(cls, v: list[str]) -> list[str]:
        unknown = [c for c in v if c not in CLIENTS]
        if unknown:
            raise ValueError(f"no access rules for {', '.join(unknown)}; known: {', '.join(CLIENTS)}")
        return v

    @model_validator(mode="after")
    def _secure(self):
        if self.certs is not None:
            Identity(self.certs, self.identity).check()
            plain = plain_endpoints([*self.listen, *self.connect])
            if plain:
                raise ValueError(f"certificates are configured but {', '.join(plain)} is not TLS")
        return self

    def config(self) -> dict:
        """The router's whole Zenoh configuration, as data."""
        ident = Identity(self.certs, self.identity) if self.certs is not None else None
        acl = access_control(self.vessel, self.clients, peer_routers(self.identity)) if ident is not None else None
        return config_dict("router", self.connect, self.listen, identity=ident, acl=acl, lease_ms=self.lease_ms)


def main(settings: RouterSettings) -> int:
    import zenoh

    stop = stop_event()
    session = zenoh.open(to_zenoh(settings.config()))
    log.info("router %s listening on %s%s", settings.identity, ", ".join(settings.listen),
             " (TLS, passwords, access control)" if settings.certs else "")
    print(f"{READY_LINE} {' '.join(settings.listen)}", flush=True)  # the launcher waits for this line
    try:
        stop.wait()
    finally:
        session.close()
    return 0
