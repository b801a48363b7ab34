"""Operators sign in: a local user file with hashed passwords, roles, and expiring sessions.

The user file has one line per operator, ``name:role:hash``, written by ``w2w users add``; the
hash is argon2id (argon2-cffi's RFC 9106 parameters, ``$argon2id$v=19$m=…``), so the file reveals
no password. Hashes of the earlier scrypt form (``scrypt$n$r$p$salt$key``, N = 2^14, below current
guidance) are still verified, and re-hashed with argon2id in the file at their next sign-in. Roles are ordered: a viewer watches, an operator edits the draft, a supervisor also
approves and uploads.

Sessions live in the server's memory only, keyed by a random token in an HttpOnly cookie: a
cookie the server did not hand out, or one past its lifetime, is simply not found (401). A
restart signs everyone out, which is the safe direction for a vehicle's control room.
"""

from __future__ import annotations

import base64
import hashlib
import hmac
import logging
import math
import os
import re
import secrets
import threading
import time
from dataclasses import dataclass
from pathlib import Path

from argon2 import PasswordHasher
from argon2.exceptions import InvalidHashError, VerificationError

from shared.errors import W2WError

log = logging.getLogger("w2w.ui.auth")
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


_ARGON2 = PasswordHasher()  # argon2id, RFC 9106 low-memory profile (t=3, 64 MiB, p=4)


def hash_password(password: str) -> str:
    return _ARGON2.hash(password)


def needs_rehash(stored: str) -> bool:
    """A hash of the old scheme, or argon2id with weaker parameters than today's."""
    if not stored.startswith("$argon2"):
        return True
    try:
        return _ARGON2.check_needs_rehash(stored)
    except InvalidHashError:
        return True


def scrypt_hash(password: str, salt: bytes | None = None, n: int = _SCRYPT["n"], r: int = _SCRYPT["r"],
                p: int = _SCRYPT["p"]) -> str:
    """The earlier scheme, kept to verify old user files (and to write them in tests)."""
    salt = salt or os.urandom(16)
    key = hashlib.scrypt(password.encode(), salt=salt, n=n, r=r, p=p, dklen=32)
    b64 = lambda b: base64.b64encode(b).decode()
    return f"scrypt${n}${r}${p}${b64(salt)}${b64(key)}"


def verify_password(password: str, stored: str) -> bool:
    if stored.startswith("$argon2"):
        try:
            return _ARGON2.verify(stored, password)
        except (VerificationError, InvalidHashError):
            return False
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

    def __init__(self, users: dict[str, tuple[str, str]], path: Path | None = None) -> None:
        self._users = users
        self.path = path
        self._lock = threading.Lock()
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
            if len(parts) != 3 or not _NAME.match(parts[0]) or parts[1] not in ROLES or not parts[2].startswith(("scrypt$", "$argon2id$")):
                raise AuthError(f"{path} line {i}: expected name:role:hash (argon2id or scrypt) with role one of "
                                f"{', '.join(ROLES)}")
            if parts[0] in users:
                raise AuthError(f"{path} line {i}: {parts[0]!r} appears twice")
            users[parts[0]] = (parts[1], parts[2])
        if not users:
            raise AuthError(f"{path} has no users: add one with `w2w users add {path} NAME --role supervisor`")
        return cls(users, Path(path))

    def check(self, name: str, password: str) -> User | None:
        role, stored = self._users.get(name, ("", self._dummy))
        ok = verify_password(password, stored)
        if not (ok and role):
            return None
        if needs_rehash(stored):
            self._rehash(name, role, password)
        return User(name, role)

    def _rehash(self, name: str, role: str, password: str) -> None:
        """The right password against an old hash: store today's hash in its place, in memory and
        in the file, so that old hashes leave the file as their users sign in."""
        new = hash_password(password)
        with self._lock:
            self._users[name] = (role, new)
            if self.path is not None:
                try:
                    replace_user_line(self.path, name, f"{name}:{role}:{new}")
                except OSError as exc:  # a read-only file keeps the old hash, which still verifies
                    log.warning("could not re-hash %s's password in %s: %s", name, self.path, exc.strerror)


def replace_user_line(path: Path, name: str, line: str) -> None:
    """Put ``line`` in place of ``name``'s line (or at the end), written to a private temporary
    file and renamed over the old one, so that a crash leaves one whole file or the other."""
    path = Path(path)
    lines = path.read_text(encoding="utf-8").splitlines() if path.exists() else []
    out = [line if ln.split(":", 1)[0] == name else ln for ln in lines]
    if line not in out:
        out.append(line)
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o600)
    with os.fdopen(fd, "w", encoding="utf-8") as f:
        f.write("\n".join(out) + "\n")
    os.replace(tmp, path)


def add_user(path: Path, name: str, role: str, password: str) -> None:
    """Add or replace one user in the file (created private if absent)."""
    if not _NAME.match(name):
        raise AuthError(f"user name {name!r} must be 1–64 letters, digits, '.', '_', '@' or '-'")
    if role not in ROLES:
        raise AuthError(f"role {role!r} is not one of {', '.join(ROLES)}")
    if len(password) < MIN_PASSWORD:
        raise AuthError(f"the password must have at least {MIN_PASSWORD} characters")
    replace_user_line(Path(path), name, f"{name}:{role}:{hash_password(password)}")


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


class SignInThrottle:
    """Failed sign-ins, counted per user name and per client address; past ``free_failures`` of
    either, the next try must wait ``base_s * 2^(extra failures)``, at most ``max_wait_s``, even
    with the right password (429 with Retry-After). A success clears the name and the address.

    Memory is bounded: at most ``max_entries`` keys are kept, the stalest dropped first, and a
    key whose wait is long over is forgotten."""

    def __init__(self, free_failures: int = 5, base_s: float = 1.0, max_wait_s: float = 900.0,
                 max_entries: int = 10_000, clock=time.monotonic) -> None:
        self.free_failures, self.base_s, self.max_wait_s = free_failures, base_s, max_wait_s
        self.max_entries = max_entries
        self._clock = clock
        self._lock = threading.Lock()
        self._failures: dict[str, tuple[int, float]] = {}  # key -> (failures, time of the last)

    @staticmethod
    def keys(name: str, address: str) -> tuple[str, str]:
        return f"user:{name}", f"addr:{address}"

    def _wait_s(self, failures: int) -> float:
        extra = failures - self.free_failures
        return 0.0 if extra < 0 else min(self.max_wait_s, self.base_s * 2.0 ** min(extra, 60))

    def retry_after_s(self, name: str, address: str) -> float:
        """Seconds until this name from this address may try again (0: now)."""
        now = self._clock()
        with self._lock:
            waits = [self._wait_s(n) - (now - last) for n, last in
                     (self._failures.get(k, (0, now)) for k in self.keys(name, address))]
        return max(0.0, *waits)

    def failed(self, name: str, address: str) -> None:
        now = self._clock()
        with self._lock:
            for k in self.keys(name, address):
                n, _ = self._failures.pop(k, (0, now))
                self._failures[k] = (n + 1, now)  # re-inserted: the dict's order is staleness
            horizon = now - 2 * self.max_wait_s
            while self._failures and (len(self._failures) > self.max_entries
                                      or next(iter(self._failures.values()))[1] < horizon):
                self._failures.pop(next(iter(self._failures)))

    def succeeded(self, name: str, address: str) -> None:
        with self._lock:
            for k in self.keys(name, address):
                self._failures.pop(k, None)


def retry_after_header(wait_s: float) -> str:
    return str(max(1, math.ceil(wait_s)))
