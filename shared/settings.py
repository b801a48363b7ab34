"""Settings every service shares, from flags and ``W2W_*`` environment variables.

Bad values are refused at start with the variable's name, never discovered later.
"""

from __future__ import annotations

import re
from pathlib import Path
from collections.abc import Iterable
from typing import Annotated, Self

from pydantic import Field, field_validator, model_validator
from pydantic_settings import BaseSettings, NoDecode, SettingsConfigDict

from shared.certs import Identity
from shared.keys import check_name

DEFAULT_ENDPOINT = "tcp/127.0.0.1:7447"
LEASE_MS = (500, 60_000)  # the range a router's link lease may be set in
_ENDPOINT = re.compile(r"^(tcp|udp|tls|quic|ws|unixsock-stream)/[^\s]+$")


def check_endpoint(value: str) -> str:
    if not _ENDPOINT.match(value):
        raise ValueError(f"{value!r} is not a Zenoh endpoint such as tcp/127.0.0.1:7447")
    if value.split("/", 1)[0] in ("tcp", "udp", "tls", "quic", "ws"):
        host_port = value.split("/", 1)[1].split("#", 1)[0]
        port = host_port.rsplit(":", 1)[-1] if ":" in host_port else ""
        if not port.isdigit() or not 0 < int(port) < 65536:
            raise ValueError(f"{value!r} has no valid port")
    return value


def plain_endpoints(endpoints: Iterable[str]) -> list[str]:
    """The endpoints that would carry traffic in the clear (not TLS or QUIC)."""
    return [e for e in endpoints if not e.startswith(("tls/", "quic/"))]


class ServiceSettings(BaseSettings):
    model_config = SettingsConfigDict(env_prefix="W2W_", extra="forbid")

    vessel: str = Field(default="local", description="namespace of this vessel's keys")
    connect: Annotated[list[str], NoDecode] = Field(default_factory=lambda: [DEFAULT_ENDPOINT],
                                                    description="router endpoints, comma-separated")
    name: str = Field(default="default", description="this instance's name among services of its kind")
    certs: Path | None = Field(default=None, description="certificate folder from `w2w certs init`: "
                               "TLS with this service's certificate and password on every link")
    query_budget_s: float = Field(default=30.0, gt=0, le=3600, description="longest a query may run before "
                                  "the watchdog marks the service degraded")
    # set by the supervisor (w2w run) when it restarts a service, so that its status tells
    restarts: int = Field(default=0, ge=0, le=1_000_000, description="times this service was restarted")
    last_exit: int | None = Field(default=None, ge=-128, le=255,
                                  description="exit status of the previous run (negative: killed by that signal)")

    @field_validator("vessel", "name")
    @classmethod
    def _names(cls, v: str) -> str:
        return check_name(v)

    @field_validator("connect", mode="before")
    @classmethod
    def _split(cls, v: object) -> object:
        if isinstance(v, str):
            v = [p.strip() for p in v.split(",") if p.strip()]
        return v

    @field_validator("connect")
    @classmethod
    def _endpoints(cls, v: list[str]) -> list[str]:
        if not v:
            raise ValueError("at least one router endpoint is needed")
        return [check_endpoint(e) for e in v]

    @field_validator("certs")
    @classmethod
    def _certs(cls, v: Path | None) -> Path | None:
        if v is not None and not (v / "ca.pem").is_file():
            raise ValueError(f"{v} holds no ca.pem: create it with `w2w certs init {v}`")
        return v

    @model_validator(mode="after")
    def _secure_links_are_tls(self) -> Self:
        plain = plain_endpoints(self.connect)
        if self.certs is not None and plain:
            raise ValueError(f"certificates are configured but {', '.join(plain)} is not a TLS endpoint "
                             "(tls/host:port): the link would go in the clear")
        return self

    def identity(self, service: str) -> Identity | None:
        """This service's identity on secured links, or None on plain loopback."""
        return Identity(self.certs, service).check() if self.certs is not None else None
