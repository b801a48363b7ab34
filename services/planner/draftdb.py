"""The draft database of one vessel: a SQLite file under the state folder, opened, checked and
migrated. Only what is needed to trust the file lives here; what the rows mean is `drafts.py`.

A file that is not ours (another program's database, a text file, a damaged copy, one written
by a newer Word2Wave, another vessel's) is refused with a message saying what it is and what to
do; it is never written to, so nothing anyone saved is lost by starting the wrong planner.
"""

from __future__ import annotations

import fcntl
import os
import sqlite3
import time
import uuid
from contextlib import ExitStack
from dataclasses import dataclass
from pathlib import Path

from shared.errors import W2WError

# ``PRAGMA application_id`` of every draft database ("W2WD"): tells ours from other SQLite files.
APPLICATION_ID = 0x57325744
SUFFIX = ".sqlite3"

# Each entry takes the schema from the version before it (its index) to the next; a file's
# ``PRAGMA user_version`` says how many have been applied. Append, never edit a shipped one.
MIGRATIONS: tuple[str, ...] = (
    """
    CREATE TABLE meta (key TEXT PRIMARY KEY, value TEXT NOT NULL) STRICT;
    CREATE TABLE versions (
        version INTEGER PRIMARY KEY,
        tokens TEXT NOT NULL,
        text TEXT,
        author TEXT NOT NULL,
        changed_at_s REAL NOT NULL,
        action TEXT NOT NULL CHECK (action IN ('edit', 'translate', 'undo', 'redo')),
        base_version INTEGER,          -- what the author was looking at; NULL: not said (last writer wins)
        state INTEGER NOT NULL,        -- the edit whose content this version shows (itself, for an edit)
        prev_state INTEGER,            -- an edit's: the state it was made on, where Undo goes back to
        content_hash TEXT NOT NULL,
        plan BLOB NOT NULL             -- the checked plan as zlib-compressed JSON
    ) STRICT;
    -- Redo from a state goes to its newest edit: one index lookup, however long the history.
    CREATE INDEX versions_by_prev_state ON versions (prev_state, version) WHERE prev_state IS NOT NULL;
    CREATE TABLE approvals (
        version INTEGER PRIMARY KEY REFERENCES versions (version),
        content_hash TEXT NOT NULL,
        approved_by TEXT NOT NULL,
        approved_at_s REAL NOT NULL
    ) STRICT;
    """,
)


class StateError(W2WError):
    """A state folder or draft database the planner cannot use."""


@dataclass
class DraftDB:
    """An open, checked draft database, held by this process alone (a lock file says so)."""

    path: Path
    conn: sqlite3.Connection
    store_id: str
    _lock_fd: int

    def close(self) -> None:
        """Idempotent: a descriptor closed twice could be another file's by then."""
        if self._lock_fd < 0:
            return
        self.conn.close()
        os.close(self._lock_fd)  # closing the descriptor releases the lock
        self._lock_fd = -1


def db_path(state_dir: Path, vessel: str) -> Path:
    return state_dir / f"{vessel}{SUFFIX}"


def _take_lock(path: Path) -> int:
    """One planner per file: a second one would serve a stale current version from memory.
    The kernel drops the lock when the holder dies, even by SIGKILL, so a crash never blocks a restart."""
    lock = path.with_name(path.name + ".lock")
    fd = os.open(lock, os.O_RDWR | os.O_CREAT, 0o644)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except BlockingIOError:
        holder = os.pread(fd, 32, 0).decode(errors="replace").strip() or "?"
        os.close(fd)
        raise StateError(f"{path} is in use by another planner (pid {holder}); stop it first") from None
    os.ftruncate(fd, 0)
    os.pwrite(fd, str(os.getpid()).encode(), 0)
    return fd


def _read_header(conn: sqlite3.Connection, path: Path) -> tuple[int, int, list[str]]:
    """(application_id, user_version, table names), reading nothing but the header and schema."""
    try:
        app_id = conn.execute("PRAGMA application_id").fetchone()[0]
        user_version = conn.execute("PRAGMA user_version").fetchone()[0]
        tables = [r[0] for r in conn.execute("SELECT name FROM sqlite_schema WHERE type = 'table'")]
    except sqlite3.DatabaseError as exc:
        raise StateError(f"{path} is not a Word2Wave draft database ({exc}); it was left untouched: "
                         "move it away or point the planner at another state folder (--state)") from None
    return app_id, user_version, tables


def _check_integrity(conn: sqlite3.Connection, path: Path) -> None:
    try:
        problems = [r[0] for r in conn.execute("PRAGMA quick_check(5)")]
    except sqlite3.DatabaseError as exc:
        problems = [str(exc)]
    if problems != ["ok"]:
        said = " ".join("; ".join(problems).replace("*** in database main ***", "").split())
        raise StateError(f"{path} is damaged ({said}); it was left untouched. Restore it from a "
                         f"backup, or try `sqlite3 {path} .recover`, or move it away to start a new draft history")


def _migrate(conn: sqlite3.Connection, path: Path, user_version: int, vessel: str,
             migrations: tuple[str, ...]) -> None:
    conn.execute("BEGIN IMMEDIATE")
    try:
        for step in range(user_version, len(migrations)):
            # executescript would commit the open transaction; run the statements one by one instead
            for statement in _statements(migrations[step]):
                conn.execute(statement)
        if user_version == 0:
            conn.execute(f"PRAGMA application_id = {APPLICATION_ID}")
            conn.executemany("INSERT INTO meta (key, value) VALUES (?, ?)",
                             [("store_id", uuid.uuid4().hex), ("vessel", vessel), ("created_at_s", repr(time.time()))])
        conn.execute(f"PRAGMA user_version = {len(migrations)}")
        conn.execute("COMMIT")
    except sqlite3.Error as exc:
        if conn.in_transaction:
            conn.execute("ROLLBACK")
        raise StateError(f"{path}: migrating the schema from version {user_version} failed ({exc}); "
                         "nothing was changed") from None


def _statements(script: str) -> list[str]:
    out, buf = [], ""
    for line in script.splitlines(keepends=True):
        buf += line
        if sqlite3.complete_statement(buf):
            out.append(buf.strip())
            buf = ""
    if buf.strip():
        out.append(buf.strip())
    return [s for s in out if s]


def open_draft_db(state_dir: Path, vessel: str, migrations: tuple[str, ...] = MIGRATIONS) -> DraftDB:
    """Open (or create) the vessel's draft database in ``state_dir``; StateError if it cannot be trusted."""
    try:
        state_dir.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise StateError(f"cannot create the state folder {state_dir}: {exc.strerror}") from None
    path = db_path(state_dir, vessel)
    with ExitStack() as undo_on_failure:
        lock_fd = _take_lock(path)
        undo_on_failure.callback(os.close, lock_fd)
        # autocommit (isolation_level None): transactions are begun and committed explicitly;
        # the store serialises its use of the one connection across the bus's threads
        conn = sqlite3.connect(path, isolation_level=None, check_same_thread=False, timeout=10.0)
        undo_on_failure.callback(conn.close)
        store_id = _open_checked(conn, path, vessel, migrations)
        undo_on_failure.pop_all()
    return DraftDB(path=path, conn=conn, store_id=store_id, _lock_fd=lock_fd)


def _open_checked(conn: sqlite3.Connection, path: Path, vessel: str, migrations: tuple[str, ...]) -> str:
    app_id, user_version, tables = _read_header(conn, path)
    fresh = app_id == 0 and user_version == 0 and not tables
    if not fresh and app_id != APPLICATION_ID:
        what = f"tables {', '.join(tables[:5])}" if tables else f"application id {app_id:#x}"
        raise StateError(f"{path} is a SQLite database of another program ({what}), not a Word2Wave draft "
                         "database; it was left untouched: move it away or use another state folder (--state)")
    if user_version > len(migrations):
        raise StateError(f"{path} has schema version {user_version}, newer than this planner knows "
                         f"({len(migrations)}): it was written by a newer Word2Wave; run that one")
    if not fresh:
        _check_integrity(conn, path)
        owner = conn.execute("SELECT value FROM meta WHERE key = 'vessel'").fetchone() if "meta" in tables else None
        if owner is not None and owner[0] != vessel:
            raise StateError(f"{path} holds the drafts of vessel {owner[0]!r}, not {vessel!r}; it was left untouched")
    # WAL: readers never block the writer, and a commit is one append to the log
    conn.execute("PRAGMA journal_mode = WAL")
    # FULL: a commit is on disk (fsync) before it returns, so an acknowledged version survives
    # a power cut as well as a killed process
    conn.execute("PRAGMA synchronous = FULL")
    conn.execute("PRAGMA foreign_keys = ON")
    if user_version < len(migrations):
        _migrate(conn, path, user_version, vessel, migrations)
    return conn.execute("SELECT value FROM meta WHERE key = 'store_id'").fetchone()[0]
