"""The draft store on its SQLite file: versions, shared undo/redo, conflicts, approval bound to
content, history pages; the file is checked at open and never written when it is not ours."""

from __future__ import annotations

import sqlite3

import pytest

from services.planner.draftdb import APPLICATION_ID, MIGRATIONS, StateError, db_path, open_draft_db
from services.planner.drafts import DraftStore, NothingToStep, StaleBase
from services.planner.profile import load_profile
from tests.conftest import PAPER_1

A = "[S: 38.7969, -75.1538] [Mv: 180, 30, 1, n, n] [E: 38.7968, -75.1535]"


def tokens(n: int) -> str:
    """A distinct small mission per n."""
    return f"[S: 38.7969, -75.1538] [Mv: 180, {10 + n}, 1, n, n] [E: 38.7968, -75.1535]"


@pytest.fixture
def open_store(tmp_path):
    opened = []

    def make(vessel="v", profile=None, state=tmp_path):
        store = DraftStore(open_draft_db(state, vessel), vessel, profile or load_profile())
        opened.append(store)
        return store

    yield make
    for s in opened:
        s.db.close()


def reopen(store: DraftStore, make) -> DraftStore:
    store.db.close()
    return make(store.vessel, store.profile, store.db.path.parent)


def test_a_new_file_is_wal_with_our_id_and_schema_version(open_store, tmp_path):
    store = open_store()
    conn = store.db.conn
    assert conn.execute("PRAGMA journal_mode").fetchone()[0] == "wal"
    assert conn.execute("PRAGMA application_id").fetchone()[0] == APPLICATION_ID
    assert conn.execute("PRAGMA user_version").fetchone()[0] == len(MIGRATIONS)
    assert store.db.path == tmp_path / "v.sqlite3" and store.current is None


def test_versions_history_and_approvals_survive_reopening(open_store):
    store = open_store()
    for n in range(5):
        store.propose(tokens(n), f"op{n}", text="said" if n == 2 else None)
    reply, approved = store.approve(5, "sue")
    assert reply.approved and approved.approved_by == "sue"
    before = [store.get(v) for v in range(1, 6)]
    store = reopen(store, open_store)
    assert store.current == before[-1] and store.current.approved
    assert [store.get(v) for v in range(1, 6)] == before
    assert before[2].action == "translate" and before[2].text == "said" and before[1].action == "edit"
    assert len({d.store_id for d in before}) == 1 and before[0].store_id == store.db.store_id


def test_undo_undo_redo_edit_as_in_an_editor(open_store):
    store = open_store()
    for n in range(1, 5):
        store.propose(tokens(n), "ana")  # v1..v4
    assert store.current.undo_to == 3 and store.current.redo_to is None
    v5 = store.undo("bo")
    assert (v5.version, v5.action, v5.restores, v5.tokens) == (5, "undo", 3, store.get(3).tokens)
    v6 = store.undo("bo")
    assert (v6.restores, v6.tokens) == (2, store.get(2).tokens)
    assert (v6.undo_to, v6.redo_to) == (1, 3)
    v7 = store.redo("ana")
    assert (v7.action, v7.restores, v7.tokens) == ("redo", 3, store.get(3).tokens)
    assert v7.redo_to == 4
    v8 = store.propose(tokens(9), "cy")  # an edit on v3's state: the redo path to v4 is gone
    assert v8.undo_to == 3 and v8.redo_to is None
    with pytest.raises(NothingToStep, match="nothing to redo"):
        store.redo("cy")
    v9 = store.undo("cy")
    assert v9.restores == 3 and v9.redo_to == 8  # redo now brings back cy's edit, not v4
    store = reopen(store, open_store)  # the undo path is in the file, not in memory
    assert store.redo("cy").restores == 8
    assert [store.undo("x").restores for _ in range(3)] == [3, 2, 1]
    with pytest.raises(NothingToStep, match="nothing to undo: version 1 is the first"):
        store.undo("x")


def test_a_change_on_a_stale_version_is_refused_and_writes_nothing(open_store):
    store = open_store()
    store.propose(tokens(1), "bo", base_version=0)
    store.propose(tokens(2), "ana", base_version=1)
    store.propose(tokens(3), "cy", base_version=2)
    store.propose(tokens(4), "ana", base_version=3)
    with pytest.raises(StaleBase) as err:
        store.propose(tokens(5), "bo", base_version=1)
    c = err.value.conflict
    assert (c.base_version, c.current_version, c.changed_by, c.authors) == (1, 4, "ana", ["ana", "cy"])
    assert c.current == store.current and store.current.version == 4
    for step in (store.undo, store.redo):
        with pytest.raises(StaleBase):
            step("bo", base_version=2)
    assert store.current.version == 4 and store.history().current_version == 4
    # without a base version: last writer wins, and the version says it was sent without one
    d = store.propose(tokens(6), "script")
    assert d.version == 5 and d.base_version is None
    assert store.get(4).base_version == 3


def test_history_pages_newest_first_without_plans(open_store):
    store = open_store()
    for n in range(12):
        store.propose(tokens(n), "ana")
    page = store.history(limit=5)
    assert [d.version for d in page.versions] == [12, 11, 10, 9, 8] and page.more
    assert all(d.plan is None for d in page.versions) and page.current_version == 12
    page = store.history(before=3, limit=5)
    assert [d.version for d in page.versions] == [2, 1] and not page.more


def test_approval_is_bound_to_the_content_it_was_given_for(open_store, tmp_path):
    store = open_store()
    store.propose(PAPER_1, "ana")
    assert store.upload_refusal(store.current, 1) == "version 1 is not approved: approve it first"
    assert store.approve(1, "sue")[0].approved
    assert store.upload_refusal(store.current, 1) is None
    # the planner restarts with another vehicle: the approved content is no longer what was checked
    other = load_profile().model_copy(update={"max_depth_m": 50.0})
    store.db.close()
    store = open_store(profile=other)
    assert store.current.approved
    assert "not what was approved" in store.upload_refusal(store.current, 1)
    store.propose(A, "ana")
    reply, _ = store.approve(1, "sue")
    assert not reply.approved and "not the current draft" in reply.error


def test_approval_of_a_version_checked_against_another_vehicle_is_refused(open_store):
    store = open_store()
    store.propose(PAPER_1, "ana")
    store.db.close()
    store = open_store(profile=load_profile().model_copy(update={"max_depth_m": 50.0}))
    reply, draft = store.approve(1, "sue")
    assert not reply.approved and draft is None and "another vehicle profile" in reply.error


def test_blocking_errors_still_block_approval(open_store):
    store = open_store()
    store.propose("[S: 38.8, -75.1] [Az: d, 400] [E: 38.8, -75.1]", "ana")
    reply, _ = store.approve(1, "sue")
    assert not reply.approved and reply.blocking[0].code == "VEHICLE_MAX_DEPTH"


# ------------------------------------------------------------------ files we must not trust
def test_a_file_that_is_not_sqlite_is_refused_untouched(tmp_path):
    path = db_path(tmp_path, "v")
    path.write_bytes(b"my notes, not a database\n" * 200)
    before = path.read_bytes()
    with pytest.raises(StateError, match="is not a Word2Wave draft database .*left untouched"):
        open_draft_db(tmp_path, "v")
    assert path.read_bytes() == before


def test_another_programs_database_is_refused_untouched(tmp_path):
    path = db_path(tmp_path, "v")
    with sqlite3.connect(path) as conn:
        conn.execute("CREATE TABLE invoices (id INTEGER PRIMARY KEY, total REAL)")
        conn.execute("INSERT INTO invoices (total) VALUES (9.5)")
    conn.close()
    before = path.read_bytes()
    with pytest.raises(StateError, match="another program .*invoices"):
        open_draft_db(tmp_path, "v")
    assert path.read_bytes() == before and not path.with_name("v.sqlite3-wal").exists()


def test_a_newer_schema_is_refused(open_store, tmp_path):
    store = open_store()
    store.db.conn.execute(f"PRAGMA user_version = {len(MIGRATIONS) + 1}")
    store.db.close()
    with pytest.raises(StateError, match="written by a newer Word2Wave"):
        open_draft_db(tmp_path, "v")


def test_a_damaged_file_is_refused(open_store, tmp_path):
    store = open_store()
    for n in range(40):
        store.propose(PAPER_1.replace("30", str(30 + n)), "ana")
    store.db.conn.execute("PRAGMA wal_checkpoint(TRUNCATE)")
    store.db.close()
    path = db_path(tmp_path, "v")
    data = bytearray(path.read_bytes())
    page = 4096
    assert len(data) > 6 * page
    data[2 * page:5 * page] = b"\x5a" * (3 * page)  # pages of the tables, overwritten
    path.write_bytes(bytes(data))
    with pytest.raises(StateError, match="is damaged .*left untouched"):
        open_draft_db(tmp_path, "v")
    assert path.read_bytes() == bytes(data)


def test_another_vessels_file_is_refused(open_store, tmp_path):
    store = open_store("alpha")
    store.db.close()
    db_path(tmp_path, "alpha").rename(db_path(tmp_path, "beta"))
    with pytest.raises(StateError, match="drafts of vessel 'alpha', not 'beta'"):
        open_draft_db(tmp_path, "beta")


def test_one_planner_per_file(open_store, tmp_path):
    open_store()
    with pytest.raises(StateError, match="in use by another planner"):
        open_draft_db(tmp_path, "v")


def test_migrations_are_applied_in_order_and_keep_the_data(tmp_path):
    db = open_draft_db(tmp_path, "v", migrations=MIGRATIONS)
    store = DraftStore(db, "v", load_profile())
    store.propose(A, "ana")
    db.close()
    extra = MIGRATIONS + ("ALTER TABLE versions ADD COLUMN note TEXT;",)
    db = open_draft_db(tmp_path, "v", migrations=extra)
    try:
        assert db.conn.execute("PRAGMA user_version").fetchone()[0] == len(extra)
        assert "note" in {r[1] for r in db.conn.execute("PRAGMA table_info(versions)")}
        assert DraftStore(db, "v", load_profile()).current.tokens == A
    finally:
        db.close()


def test_a_state_path_that_is_a_file_is_a_bad_setting(tmp_path):
    from pydantic import ValidationError

    from services.planner.node import PlannerSettings

    (tmp_path / "f").write_text("x")
    with pytest.raises(ValidationError, match="is not a folder"):
        PlannerSettings(state_dir=tmp_path / "f")
    assert PlannerSettings().state_dir.name == "state"
