"""The planner as a real process on a real router, killed with SIGKILL in the middle of a burst
of edits, undos and approvals from several clients: after a restart every version anyone was
told about is there, with its history and approvals. And a state file it cannot trust stops it
at start with a message, untouched."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import threading
from pathlib import Path

import pytest

from services.launcher import Launcher, Stack
from shared.bus import BusError, ZenohBus
from shared.messages import (ApproveReply, ApproveRequest, DraftQuery, HistoryQuery, HistoryReply, PlanReply,
                             PlanRequest, StepRequest)
from shared.profiles import Profile
from tests.stack import free_port

ROOT = Path(__file__).resolve().parents[1]
CLIENTS = 4
KILL_AFTER_ACKS = 400  # acknowledged changes before the kill; the clients are still sending then


def mission(client: int, n: int) -> str:
    return f"[S: 38.7969, -75.1538] [Mv: {client * 90}, {10 + n}, 1, n, n] [Az: d, {client + 1}] [E: 38.7968, -75.1535]"


def planner_only(tmp_path: Path, vessel: str) -> Stack:
    endpoint = f"tcp/127.0.0.1:{free_port()}"
    profile = Profile(name="planner-only", description="a router and the planner", services=("planner",),
                      secure=False, router_identity="router", router_listen=(endpoint,), router_connect=(),
                      services_connect=endpoint, lease_ms=None, certs=None)
    return Stack(endpoint=endpoint, vessel=vessel, state=tmp_path / "state", profile=profile)


def wait_alive(bus: ZenohBus, timeout_s: float = 60) -> None:
    up = threading.Event()
    handle = bus.watch_alive(bus.keys.alive("planner", "default"), lambda key, alive: alive and up.set())
    try:
        assert up.wait(timeout_s), "the planner did not come up"
    finally:
        handle.undeclare()


class Burst:
    """Clients editing, undoing and approving as fast as the planner answers; what was
    acknowledged is recorded, and every client stops at the first request that goes unanswered."""

    def __init__(self, bus: ZenohBus) -> None:
        self.bus = bus
        self.acked: dict[int, dict] = {}  # version → what its reply said
        self.approved: dict[int, str] = {}  # version → approver, when the reply said approved
        self.lock = threading.Lock()
        self.enough = threading.Event()
        self.failures: list[str] = []

    def _ack(self, draft) -> None:
        with self.lock:
            assert draft.version not in self.acked, f"version {draft.version} acknowledged twice"
            self.acked[draft.version] = {"tokens": draft.tokens, "author": draft.author, "action": draft.action,
                                         "restores": draft.restores}
            if len(self.acked) >= KILL_AFTER_ACKS:
                self.enough.set()

    def client(self, c: int) -> None:
        k = self.bus.keys
        try:
            for n in range(10_000):
                if c == 0 and n % 5 == 4:
                    reply = self.bus.request_one(k.undo, StepRequest(author=f"op{c}"), PlanReply, timeout_s=5)
                else:
                    reply = self.bus.request_one(k.plan, PlanRequest(tokens=mission(c, n), author=f"op{c}"),
                                                 PlanReply, timeout_s=5)
                if reply.draft is None:
                    continue  # nothing to undo: fine
                self._ack(reply.draft)
                if c == 1 and n % 3 == 0:
                    approval = self.bus.request_one(k.approve, ApproveRequest(version=reply.draft.version,
                                                                              author="sue"), ApproveReply, timeout_s=5)
                    if approval.approved:
                        with self.lock:
                            self.approved[approval.version] = "sue"
        except BusError as exc:  # the planner is gone: expected once it is killed
            self.failures.append(f"op{c}: {exc}")


def all_versions(bus: ZenohBus) -> list:
    out, before = [], None
    while True:
        page = bus.request_one(bus.keys.history, HistoryQuery(before=before, limit=500), HistoryReply, timeout_s=10)
        out += page.versions
        if not page.more:
            return out
        before = page.versions[-1].version


def test_sigkill_mid_burst_loses_nothing_acknowledged(tmp_path):
    stack = planner_only(tmp_path, "crash")
    launcher = Launcher(stack, start_timeout_s=60)
    try:
        launcher.start()
        bus = ZenohBus.open(stack.vessel, [stack.endpoint])
        try:
            burst = Burst(bus)
            clients = [threading.Thread(target=burst.client, args=(c,), daemon=True) for c in range(CLIENTS)]
            for t in clients:
                t.start()
            assert burst.enough.wait(120), f"only {len(burst.acked)} changes acknowledged: {burst.failures}"
            planner = next(p for key, p in launcher.children if key == "planner/default")
            os.kill(planner.pid, signal.SIGKILL)  # while the clients are still sending
            planner.wait()
            launcher.children.remove(("planner/default", planner))
            for t in clients:
                t.join(30)
            assert all(not t.is_alive() for t in clients) and len(burst.failures) == CLIENTS
            with burst.lock:
                acked, approved = dict(burst.acked), dict(burst.approved)
            assert approved and any(a["action"] == "undo" for a in acked.values())

            # the same command and environment as before, on the same state folder
            service, name, argv, env = next(p for p in stack.processes() if p[0] == "planner")
            launcher._spawn(service, name, argv, env)
            wait_alive(bus)
            versions = {d.version: d for d in all_versions(bus)}
            current = bus.request_one(bus.keys.draft_query, DraftQuery(), PlanReply, timeout_s=10).draft
        finally:
            bus.close()
    finally:
        launcher.stop()
    assert current.version == max(versions) >= max(acked)
    assert sorted(versions) == list(range(1, current.version + 1))  # no hole, nothing half-written
    for v, said in acked.items():
        got = versions[v]
        assert {"tokens": got.tokens, "author": got.author, "action": got.action, "restores": got.restores} == said, v
    for v, who in approved.items():
        assert versions[v].approved and versions[v].approved_by == who, v
    # the undo path is in the file too: each undo restored what was current before its state
    for d in versions.values():
        if d.action == "undo":
            assert versions[d.restores].tokens == d.tokens
    print(f"{len(acked)} acknowledged of {current.version} written before the kill; all there after restart")


def test_a_state_file_that_is_not_ours_stops_the_planner_at_start(tmp_path):
    state = tmp_path / "state"
    state.mkdir()
    foreign = state / "local.sqlite3"
    foreign.write_text("a shopping list, not a database\n" * 100)
    before = foreign.read_bytes()
    r = subprocess.run([sys.executable, "-m", "services.cli", "planner", "--state", str(state)], cwd=ROOT,
                       capture_output=True, text=True, timeout=60,
                       env={**os.environ, "W2W_CONNECT": f"tcp/127.0.0.1:{free_port()}"})
    assert r.returncode == 2, r.stderr
    assert "w2w planner:" in r.stderr and "is not a Word2Wave draft database" in r.stderr and "--state" in r.stderr
    assert foreign.read_bytes() == before
    r = subprocess.run([sys.executable, "-m", "services.cli", "planner", "--state", str(foreign)], cwd=ROOT,
                       capture_output=True, text=True, timeout=60)
    assert r.returncode == 2 and "bad setting state_dir" in r.stderr and "is not a folder" in r.stderr


@pytest.mark.parametrize("flag", ["--state", "W2W_STATE_DIR"])
def test_w2w_run_passes_the_state_folder_to_the_planner(tmp_path, flag, monkeypatch):
    from services.cli import build_parser

    if flag == "--state":
        args = build_parser(["run"]).parse_args(["run", "--state", str(tmp_path / "s")])
    else:
        monkeypatch.setenv("W2W_STATE_DIR", str(tmp_path / "s"))
        args = build_parser(["run"]).parse_args(["run"])
    stack = Stack(state=Path(args.state))
    assert stack.env_for("planner")["W2W_STATE_DIR"] == str((tmp_path / "s").resolve())
    assert "W2W_STATE_DIR" not in stack.env_for("ui")
