"""Deployment profiles: which services run on this machine and how its router links up.

A profile is a TOML file in ``deploy/profiles/`` (``local``, ``vessel``, ``shore``) or any path.
Which services a shipped profile runs is said by the services themselves (`shared.manifest`);
a profile of another name lists them in ``run``.
Selecting one is ``w2w run --profile NAME`` or ``W2W_PROFILE=NAME``; endpoints that differ per
site come from the environment, not from editing the file:

    W2W_SHORE         the vessel router's shore endpoints (replaces [router].connect)
    W2W_ROUTER_LISTEN the router's own endpoints (replaces [router].listen)
    W2W_CERTS         the certificate folder of a secure profile (default deploy/certs)
"""

from __future__ import annotations

import os
import tomllib
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

from shared.certs import ROUTERS, CertError, Identity, peer_routers
from shared.errors import W2WError
from shared.manifest import RUNNABLE, runs_in
from shared.settings import LEASE_MS, check_endpoint, plain_endpoints

ROOT = Path(__file__).resolve().parents[1]
PROFILES = ROOT / "deploy" / "profiles"
DEFAULT_CERTS = ROOT / "deploy" / "certs"
SERVICES = RUNNABLE
_TOP = {"description", "run", "secure", "router", "services"}
_ROUTER = {"identity", "listen", "connect", "lease_ms"}


class ProfileError(W2WError):
    """A profile that is missing or says something impossible."""


@dataclass(frozen=True)
class Profile:
    name: str
    description: str
    services: tuple[str, ...]
    secure: bool
    router_identity: str
    router_listen: tuple[str, ...]
    router_connect: tuple[str, ...]
    services_connect: str
    lease_ms: int | None
    certs: Path | None  # the certificate folder when secure

    @property
    def peers(self) -> tuple[str, ...]:
        """The router identities at the other end of this router's links."""
        return tuple(peer_routers(self.router_identity))

    @property
    def clients(self) -> tuple[str, ...]:
        """Identities that connect to this router: its services, and the launcher watching them."""
        return (*self.services, "launcher")

    def identity(self, name: str) -> Identity | None:
        return Identity(self.certs, name).check() if self.certs is not None else None

    def router_settings(self, vessel: str) -> dict[str, object]:
        """The router's settings (`services.router.node.RouterSettings` fields) for this profile."""
        return {"listen": list(self.router_listen), "connect": list(self.router_connect),
                "identity": self.router_identity, "vessel": vessel, "lease_ms": self.lease_ms,
                "certs": self.certs, "clients": list(self.clients)}


def _endpoints(value: object, where: str, secure: bool) -> tuple[str, ...]:
    if isinstance(value, str):
        value = [p.strip() for p in value.split(",") if p.strip()]
    if not isinstance(value, list) or not all(isinstance(v, str) for v in value):
        raise ProfileError(f"{where} must be a list of endpoints")
    try:
        out = tuple(check_endpoint(v) for v in value)
    except ValueError as exc:
        raise ProfileError(f"{where}: {exc}") from None
    plain = plain_endpoints(out)
    if secure and plain:
        raise ProfileError(f"{where}: {', '.join(plain)} is not TLS, but the profile is secure")
    return out


def dial_endpoint(listen: str, usual: str) -> str:
    """Where this machine's services dial a router that listens on ``listen``: that endpoint,
    with a wildcard address (0.0.0.0, [::]) replaced by the host they usually dial (for TLS,
    the name in the router's certificate), so that W2W_ROUTER_LISTEN moves the services too."""
    proto, rest = listen.split("/", 1)
    addr, _, suffix = rest.partition("#")
    host, _, port = addr.rpartition(":")
    if host in ("0.0.0.0", "[::]", "::"):
        host = usual.split("/", 1)[1].split("#", 1)[0].rpartition(":")[0]
    return f"{proto}/{host}:{port}" + (f"#{suffix}" if suffix else "")


def load(name: str | Path, env: Mapping[str, str] | None = None) -> Profile:
    """A profile by name (``deploy/profiles/NAME.toml``) or path, with the environment's overrides."""
    env = os.environ if env is None else env
    path = Path(name) if str(name).endswith(".toml") else PROFILES / f"{name}.toml"
    if not path.is_file():
        known = ", ".join(sorted(p.stem for p in PROFILES.glob("*.toml")))
        raise ProfileError(f"no profile {str(name)!r} (looked for {path}); known: {known}")
    try:
        data = tomllib.loads(path.read_text(encoding="utf-8"))
    except tomllib.TOMLDecodeError as exc:
        raise ProfileError(f"{path}: {exc}") from None
    for section, allowed in (("", _TOP), ("router", _ROUTER), ("services", {"connect"})):
        table = data if not section else data.get(section, {})
        if not isinstance(table, dict):
            raise ProfileError(f"{path}: [{section}] must be a table")
        extra = set(table) - allowed
        if extra:
            raise ProfileError(f"{path}: unknown {'key' if len(extra) == 1 else 'keys'} "
                               f"{', '.join(sorted(extra))}{f' in [{section}]' if section else ''}")
    run = data.get("run", list(runs_in(path.stem)) or None)
    names = run if isinstance(run, list) else None
    if not names or any(s not in SERVICES for s in names):
        raise ProfileError(f"{path}: run must list some of {', '.join(SERVICES)}")
    secure = data.get("secure", False)
    if not isinstance(secure, bool):
        raise ProfileError(f"{path}: secure must be true or false")
    router = data.get("router", {})
    ident = router.get("identity", "router")
    if ident not in ROUTERS:
        raise ProfileError(f"{path}: [router] identity must be one of {', '.join(ROUTERS)}")
    listen = _endpoints(env.get("W2W_ROUTER_LISTEN") or router.get("listen", []), "router listen", secure)
    if not listen:
        raise ProfileError(f"{path}: the router listens nowhere")
    connect = _endpoints(env.get("W2W_SHORE") or router.get("connect", []), "router connect", secure)
    lease = router.get("lease_ms")
    if lease is not None and (not isinstance(lease, int) or not LEASE_MS[0] <= lease <= LEASE_MS[1]):
        raise ProfileError(f"{path}: lease_ms must be a whole number of milliseconds from {LEASE_MS[0]} to {LEASE_MS[1]}")
    svc_connect = _endpoints([data.get("services", {}).get("connect", listen[0])], "services connect", secure)[0]
    if env.get("W2W_ROUTER_LISTEN"):
        svc_connect = dial_endpoint(listen[0], svc_connect)
    certs = None
    if secure:
        certs = Path(env.get("W2W_CERTS") or DEFAULT_CERTS)
        for who in (ident, *names, "launcher"):
            try:
                Identity(certs, who).check()
            except CertError as exc:
                raise ProfileError(f"profile {path.stem} is secure: {exc}") from None
    return Profile(name=path.stem, description=str(data.get("description", "")), services=tuple(names),
                   secure=secure, router_identity=ident, router_listen=listen, router_connect=connect,
                   services_connect=svc_connect, lease_ms=lease, certs=certs)
