"""Operators sign in: a local user file with hashed passwords, roles, and expiring sessions.

The user file has one line per operator, ``name:role:hash``, written by ``w2w users add``; the
hash is scrypt with a per-user salt (``scrypt$n$r$p$salt$key``, base64), so the file reveals no
password. Roles are ordered: a viewer watches, an operator edits the draft, a supervisor also
approves and uploads.

Sessions live in the server's memory only, keyed by a random token in an HttpOnly cookie: a
cookie the server did not hand out, or one past its lifetime, is simply not found (401). A
restart signs everyone out, which is the safe direction for a vehicle's control room.
"""

from __future__ import annotations

import base64
import hashlib
import hmac
import os
import re
import secrets
import threading
import time
from dataclasses import dataclass
from pathlib import Path

from shared.language import W2WError

ROLES = ("viewer", "operator", "supervisor")
COOKIE = "w2w_session"
_NAME = re.compile(r"^[A-Za-z0-9_.@-]{1,64}$")
_SCRYPT = {"n": 2 ** 14, "r": 8, "p": 1}
MIN_PASSWORD = 8


class AuthError(W2WError):
    """A user file or user entry that cannot be used."""


@dataclass(frozen=True)
class User:
    name: str
    role: str

    def may(self, role: str) -> bool:
        return ROLES.index(self.role) >= ROLES.index(role)


def hash_password(password: str, salt: bytes | None = None, n: int = _SCRYPT["n"], r: int = _SCRYPT["r"],
                  p: int = _SCRYPT["p"]) -> str:
    salt = salt or os.urandom(16)
    key = hashlib.scrypt(password.encode(), salt=salt, n=n, r=r, p=p, dklen=32)
    b64 = lambda b: base64.b64encode(b).decode()
    return f"scrypt${n}${r}${p}${b64(salt)}${b64(key)}"


def verify_password(password: str, stored: str) -> bool:
    try:
        algo, n, r, p, salt, key = stored.split("$")
        if algo != "scrypt":
            return False
        got = hashlib.scrypt(password.encode(), salt=base64.b64decode(salt), n=int(n), r=int(r), p=int(p),
                             dklen=len(base64.b64decode(key)))
    except (ValueError, TypeError):
        return False
    return hmac.compare_digest(got, base64.b64decode(key))


class UserStore:
    """The user file, read once at start: a bad line stops the UI with its line number."""

    def __init__(self, users: dict[str, tuple[str, str]]) -> None:
        self._users = users
        # a wrong name costs as much time as a wrong password: names cannot be probed
        self._dummy = hash_password(secrets.token_hex(8))

    @classmethod
    def load(cls, path: Path) -> "UserStore":
        try:
            lines = Path(path).read_text(encoding="utf-8").splitlines()
        except OSError as exc:
            raise AuthError(f"cannot read the user file {path}: {exc.strerror}") from None
        users: dict[str, tuple[str, str]] = {}
        for i, line in enumerate(lines, 1):
            line = line.strip()
            if not line or line.startswith("#"):
                continue
            parts = line.split(":")
            if len(parts) != 3 or not _NAME.match(parts[0]) or parts[1] not in ROLES or not parts[2].startswith("scrypt$"):
                raise AuthError(f"{path} line {i}: expected name:role:scrypt-hash with role one of {', '.join(ROLES)}")
            if parts[0] in users:
                raise AuthError(f"{path} line {i}: {parts[0]!r} appears twice")
            users[parts[0]] = (parts[1], parts[2])
        if not users:
            raise AuthError(f"{path} has no users: add one with `w2w users add {path} NAME --role supervisor`")
        return cls(users)

    def check(self, name: str, password: str) -> User | None:
        role, stored = self._users.get(name, ("", self._dummy))
        ok = verify_password(password, stored)
        return User(name, role) if ok and role else None


def add_user(path: Path, name: str, role: str, password: str) -> None:
    """Add or replace one user in the file (created private if absent)."""
    if not _NAME.match(name):
        raise AuthError(f"user name {name!r} must be 1–64 letters, digits, '.', '_', '@' or '-'")
    if role not in ROLES:
        raise AuthError(f"role {role!r} is not one of {', '.join(ROLES)}")
    if len(password) < MIN_PASSWORD:
        raise AuthError(f"the password must have at least {MIN_PASSWORD} characters")
    path = Path(path)
    lines = path.read_text(encoding="utf-8").splitlines() if path.exists() else []
    lines = [ln for ln in lines if ln.split(":", 1)[0] != name]
    lines.append(f"{name}:{role}:{hash_password(password)}")
    fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o600)
    with os.fdopen(fd, "w", encoding="utf-8") as f:
        f.write("\n".join(lines) + "\n")


@dataclass(frozen=True)
class Session:
    user: User
    expires_at: float


class SessionStore:
    def __init__(self, ttl_s: float, clock=time.time) -> None:
        self.ttl_s = ttl_s
        self._clock = clock
        self._lock = threading.Lock()
        self._sessions: dict[str, Session] = {}

    def open(self, user: User) -> tuple[str, Session]:
        token = secrets.token_urlsafe(32)
        session = Session(user, self._clock() + self.ttl_s)
        with self._lock:
            now = self._clock()
            self._sessions = {t: s for t, s in self._sessions.items() if s.expires_at > now}
            self._sessions[token] = session
        return token, session

    def get(self, token: str | None) -> Session | str:
        """The session, or why there is none."""
        if not token:
            return "sign in first"
        with self._lock:
            session = self._sessions.get(token)
            if session is not None and session.expires_at <= self._clock():
                del self._sessions[token]
                return "the session has expired: sign in again"
        return session if session is not None else "not a valid session: sign in again"

    def close(self, token: str | None) -> None:
        with self._lock:
            self._sessions.pop(token or "", None)
