"""The mission draft of one vessel: versions, who changed what, undo and redo, approval.

Every version is a row of the vessel's draft database (`draftdb.py`), written in its own
transaction; a caller hears of a version only after that transaction has committed, so a killed
planner loses nothing it acknowledged. Only the current version is held in memory.

Undo and redo work as in an editor, on one history shared by every operator. Each edit is a
*state*; an edit remembers the state it was made on (``prev_state``). Undo brings back the
state before the current one, Redo the newest edit made on the current one. So after edits
v1..v4, Undo gives v5 = v3, Undo again v6 = v2, Redo v7 = v3, and a new edit made on v2's or v3's
state becomes the newest child there, which is what clears the old redo path. Undo and redo are
versions too, so everyone sees them and they survive a restart.
"""

from __future__ import annotations

import hashlib
import json
import sqlite3
import threading
import time
import zlib
from contextlib import contextmanager
from typing import Callable, Iterator

from shared.errors import W2WError
from shared.language import parse_mission
from shared.messages import ApproveReply, Conflict, Draft, HistoryReply
from shared.plan import Plan

from .draftdb import DraftDB, StateError
from .geofence import Geofence
from .limits import PlanLimits
from .pipeline import plan_and_check
from .profile import VehicleProfile
from .upload import refuse_reason


class StaleBase(W2WError):
    """A change made on a version that is no longer the current one: nothing was written."""

    def __init__(self, conflict: Conflict) -> None:
        super().__init__(f"the draft is at version {conflict.current_version} (by {conflict.changed_by or 'nobody'}), "
                         f"not {conflict.base_version}")
        self.conflict = conflict


class NothingToStep(W2WError):
    """Undo at the first state, or redo with nothing undone."""


def content_hash(tokens: str, profile: VehicleProfile, geofence: Geofence | None) -> str:
    """What an approval is bound to: the tokens and everything they were checked against."""
    doc = {"tokens": tokens, "vehicle": profile.model_dump(mode="json"),
           "geofence": geofence.polygons if geofence is not None else None}
    return hashlib.sha256(json.dumps(doc, sort_keys=True, separators=(",", ":")).encode()).hexdigest()


def state_of(draft: Draft) -> int:
    """The edit whose content a version shows: itself, or the one an undo/redo brought back."""
    return draft.restores if draft.restores is not None else draft.version


def who_changed(authors: list[str]) -> list[str]:
    """Each author once, in the order they first changed the draft."""
    return list(dict.fromkeys(authors))


# One SELECT builds a Draft; undo_to and redo_to come from the index, however long the history.
_COLUMNS = """v.version, v.tokens, v.text, v.author, v.changed_at_s, v.action, v.base_version, v.state,
    v.content_hash, a.approved_by, a.approved_at_s,
    (SELECT s.prev_state FROM versions s WHERE s.version = v.state) AS undo_to,
    (SELECT max(c.version) FROM versions c WHERE c.prev_state = v.state) AS redo_to"""


class DraftStore:
    def __init__(self, db: DraftDB, vessel: str, profile: VehicleProfile, geofence: Geofence | None = None,
                 clock: Callable[[], float] = time.time, limits: PlanLimits | None = None) -> None:
        self.db = db
        self.vessel = vessel
        self.profile = profile
        self.geofence = geofence
        self.limits = limits or PlanLimits.from_profile(profile)
        self.clock = clock
        # One connection, used under this lock: writes are serialised here, and the check of a
        # base version and the insert that follows it are one atomic step.
        self._lock = threading.Lock()
        self._current: Draft | None = self._read_newest()

    # ---------------------------------------------------------------- reading
    @property
    def current(self) -> Draft | None:
        return self._current

    @property
    def location(self) -> str:
        return str(self.db.path)

    def get(self, version: int | None = None) -> Draft | None:
        if version is None:
            return self._current
        with self._lock:
            return self._read(version)

    def history(self, before: int | None = None, limit: int = 30) -> HistoryReply:
        """Versions newest first, without plans; ``more`` says whether older ones remain."""
        with self._lock:
            rows = self.db.conn.execute(
                f"SELECT {_COLUMNS} FROM versions v LEFT JOIN approvals a USING (version) "
                "WHERE v.version < ? ORDER BY v.version DESC LIMIT ?",
                (before if before is not None else 2**62, limit + 1)).fetchall()
        cur = self._current
        return HistoryReply(versions=[self._draft(r, None) for r in rows[:limit]], more=len(rows) > limit,
                            current_version=cur.version if cur else None, store_id=self.db.store_id)

    def _read(self, version: int) -> Draft | None:
        row = self.db.conn.execute(
            f"SELECT {_COLUMNS}, v.plan FROM versions v LEFT JOIN approvals a USING (version) WHERE v.version = ?",
            (version,)).fetchone()
        return self._draft(row[:-1], row[-1]) if row else None

    def _read_newest(self) -> Draft | None:
        newest = self.db.conn.execute("SELECT max(version) FROM versions").fetchone()[0]
        return self._read(newest) if newest is not None else None

    def _draft(self, row: tuple, plan_blob: bytes | None) -> Draft:
        (version, tokens, text, author, changed_at_s, action, base_version, state, chash, approved_by, approved_at_s,
         undo_to, redo_to) = row
        plan = Plan.model_validate_json(zlib.decompress(plan_blob)) if plan_blob is not None else None
        return Draft(vessel=self.vessel, version=version, tokens=tokens, text=text, author=author,
                     changed_at_s=changed_at_s, plan=plan, approved=approved_by is not None, approved_by=approved_by,
                     approved_at_s=approved_at_s, store_id=self.db.store_id, action=action,
                     restores=state if state != version else None, base_version=base_version,
                     undo_to=undo_to, redo_to=redo_to, content_hash=chash)

    # ---------------------------------------------------------------- writing
    @contextmanager
    def _transaction(self) -> Iterator[sqlite3.Connection]:
        conn = self.db.conn
        # IMMEDIATE: take the write lock at the start, so a commit cannot fail on a busy upgrade
        conn.execute("BEGIN IMMEDIATE")
        try:
            yield conn
            conn.execute("COMMIT")
        except BaseException:  # whatever stopped it (even Ctrl-C), the transaction must not stay open
            if conn.in_transaction:  # a failed COMMIT (disk full, I/O) may have rolled back already
                conn.execute("ROLLBACK")
            raise

    def _refuse_stale(self, base_version: int | None) -> None:
        cur = self._current
        cur_version = cur.version if cur else 0
        if base_version is None or base_version == cur_version:
            return
        authors = [a for (a,) in self.db.conn.execute(
            "SELECT author FROM versions WHERE version > ? ORDER BY version", (base_version,))]
        raise StaleBase(Conflict(base_version=base_version, current_version=cur_version,
                                 changed_by=cur.author if cur else "", authors=who_changed(authors), current=cur))

    def _insert(self, *, tokens: str, text: str | None, author: str, action: str, base_version: int | None,
                state: int | None, prev_state: int | None, chash: str, plan_blob: bytes) -> Draft:
        """Write the next version and make it current; returns only once it is committed."""
        version = (self._current.version if self._current else 0) + 1
        try:
            with self._transaction() as conn:
                conn.execute("INSERT INTO versions (version, tokens, text, author, changed_at_s, action, base_version, "
                             "state, prev_state, content_hash, plan) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)",
                             (version, tokens, text, author, self.clock(), action, base_version,
                              state if state is not None else version, prev_state, chash, plan_blob))
        except sqlite3.Error as exc:
            raise StateError(f"version {version} could not be saved ({exc}); nothing changed") from None
        self._current = self._read(version)
        return self._current

    def propose(self, tokens: str, author: str, text: str | None = None, base_version: int | None = None) -> Draft:
        """Plan the tokens and make them the current draft. Raises ParseError on bad tokens,
        StaleBase when ``base_version`` is given and is not the current version."""
        mission = parse_mission(tokens)
        # planning is the slow part and needs no lock; the version check is made under it
        plan = plan_and_check(mission, self.profile, self.geofence, self.limits)
        blob = zlib.compress(plan.model_dump_json().encode())
        chash = content_hash(plan.tokens, self.profile, self.geofence)
        with self._lock:
            self._refuse_stale(base_version)
            cur = self._current
            return self._insert(tokens=plan.tokens, text=text, author=author, action="translate" if text else "edit",
                                base_version=base_version, state=None, prev_state=state_of(cur) if cur else None,
                                chash=chash, plan_blob=blob)

    def undo(self, author: str, base_version: int | None = None) -> Draft:
        return self._step("undo", author, base_version)

    def redo(self, author: str, base_version: int | None = None) -> Draft:
        return self._step("redo", author, base_version)

    def _step(self, action: str, author: str, base_version: int | None) -> Draft:
        with self._lock:
            self._refuse_stale(base_version)
            cur = self._current
            if cur is None:
                raise NothingToStep(f"there is no draft to {action}")
            target = cur.undo_to if action == "undo" else cur.redo_to
            if target is None:
                raise NothingToStep(f"nothing to undo: version {state_of(cur)} is the first" if action == "undo"
                                    else "nothing to redo: no undone change follows this version")
            tokens, chash, blob = self.db.conn.execute(
                "SELECT tokens, content_hash, plan FROM versions WHERE version = ?", (target,)).fetchone()
            return self._insert(tokens=tokens, text=None, author=author, action=action, base_version=base_version,
                                state=target, prev_state=None, chash=chash, plan_blob=blob)

    # ---------------------------------------------------------------- approval
    def content_hash(self, tokens: str) -> str:
        return content_hash(tokens, self.profile, self.geofence)

    def approve(self, version: int, author: str) -> tuple[ApproveReply, Draft | None]:
        """Approve the current version if it has no error. Returns the reply and, when newly
        approved, the updated draft to publish. The approval is bound to the version's content hash."""
        with self._lock:
            cur = self._current
            if cur is None:
                return ApproveReply(approved=False, version=version, error="there is no draft to approve"), None
            if version != cur.version:
                return ApproveReply(approved=False, version=version,
                                    error=f"version {version} is not the current draft (version {cur.version})"), None
            if cur.approved:
                return ApproveReply(approved=True, version=version), None
            if cur.content_hash != self.content_hash(cur.tokens):
                return ApproveReply(approved=False, version=version,
                                    error=f"version {version} was checked against another vehicle profile or geofence "
                                          "than the planner has now: re-plan it (press Enter in the token line) "
                                          "to check it against this one"), None
            blocking = [c for c in cur.plan.checks if c.level == "error"] if cur.plan else []
            if blocking:
                return ApproveReply(approved=False, version=version, blocking=blocking,
                                    error=f"{len(blocking)} error check(s) block approval: {blocking[0].message}"), None
            try:
                with self._transaction() as conn:
                    conn.execute("INSERT INTO approvals (version, content_hash, approved_by, approved_at_s) "
                                 "VALUES (?, ?, ?, ?)", (version, cur.content_hash, author, self.clock()))
            except sqlite3.Error as exc:
                raise StateError(f"the approval of version {version} could not be saved ({exc})") from None
            self._current = self._read(version)
            return ApproveReply(approved=True, version=version), self._current

    def upload_refusal(self, cur: Draft | None, version: int) -> str | None:
        """Why ``version`` may not be uploaded when ``cur`` is the current draft (the one the
        caller will upload), or None. Beyond being the approved current version, its content must
        still be what was approved (the same tokens, vehicle and geofence)."""
        reason = refuse_reason(cur, version)
        if reason is not None:
            return reason
        with self._lock:
            (approved_hash,) = self.db.conn.execute("SELECT content_hash FROM approvals WHERE version = ?",
                                                    (version,)).fetchone()
        if approved_hash != self.content_hash(cur.tokens):
            return (f"version {version} is not what was approved: the vehicle profile or geofence changed since; "
                    "re-plan and approve it again")
        return None
