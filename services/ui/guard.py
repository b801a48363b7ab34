"""Which requests the UI refuses before any route sees them: an unexpected Host (DNS rebinding)
or another page's origin changing state."""

from __future__ import annotations

from collections.abc import Mapping

from .settings import UISettings

LOOPBACK_HOSTS = ("127.0.0.1", "localhost", "::1")
STATE_CHANGING = ("POST", "PUT", "PATCH", "DELETE")


def host_name(host_header: str) -> str:
    """The name part of a Host header: ``[::1]:8000`` -> ``::1``, ``localhost:8000`` -> ``localhost``."""
    h = host_header.strip().lower()
    if h.startswith("["):
        return h[1:h.find("]")] if "]" in h else h
    return h.rsplit(":", 1)[0] if h.count(":") == 1 else h


def request_refusal(settings: UISettings, method: str, headers: Mapping[str, str]) -> str | None:
    """Why a request (or a WebSocket handshake, ``method`` "WS") must be refused, or None.

    On a loopback listener only loopback names may appear in Host: a page that rebinds its own
    DNS name to 127.0.0.1 still sends its name, so it is refused. A browser names the page that
    made a request in Origin; a state change or a WebSocket from another page is refused (a
    script without Origin, such as curl, is not a page in someone's browser)."""
    host = headers.get("host", "")
    allowed_hosts = {*LOOPBACK_HOSTS, *(host_name(o.split("://", 1)[1]) for o in settings.allowed_origins)}
    if settings.host in LOOPBACK_HOSTS and host_name(host) not in allowed_hosts:
        return f"unexpected Host {host!r}: this UI answers to {', '.join(sorted(allowed_hosts))} only"
    if method not in (*STATE_CHANGING, "WS"):
        return None
    origin = headers.get("origin")
    if origin is None:
        if headers.get("sec-fetch-site") == "cross-site":
            return "a request from another site may not change anything here"
        return None
    origin = origin.rstrip("/").lower()
    own = {f"{scheme}://{host.lower()}" for scheme in ("http", "https")}
    if origin in own or origin in settings.allowed_origins:
        return None
    return f"origin {origin!r} may not change anything here (allowed: this page's own" + \
        (f", {', '.join(settings.allowed_origins)})" if settings.allowed_origins else ")")
