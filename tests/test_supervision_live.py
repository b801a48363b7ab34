"""Supervision under a real ``w2w run``: kill -9 a service and it is back within 3 s while the
page's API keeps answering; a killed recorder's next file begins with the gap it left."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import threading
import time
import urllib.error
import urllib.request
from pathlib import Path

import pytest

from services.translator.translate import DEFAULT_CHECKPOINT
from shared.bus import ZenohBus
from shared.codec import decode_any
from shared.messages import RecordingGap
from shared.recording import read_recording
from tests.stack import free_port

pytestmark = pytest.mark.skipif(not (DEFAULT_CHECKPOINT / "ct2-int8" / "model.bin").exists(),
                                reason="no shipped translator checkpoint")

ROOT = Path(__file__).resolve().parents[1]
TOKENS = "[S: 38.7969, -75.1538] [Mv: 180, 100, 1, d, 5] [E: 38.796, -75.154]"
BACK_WITHIN_S = 3.0
RECORDER_BACK_WITHIN_S = 1.0


def call(base: str, method: str, path: str, body: dict | None = None, timeout: float = 10) -> tuple[int, dict]:
    data = json.dumps(body).encode() if body is not None else None
    req = urllib.request.Request(base + path, data=data, method=method, headers={"content-type": "application/json"})
    try:
        with urllib.request.urlopen(req, timeout=timeout) as r:
            return r.status, json.loads(r.read())
    except urllib.error.HTTPError as e:
        return e.code, json.loads(e.read() or b"{}")


def _pid_of(env_entry: str, program: str) -> int:
    """The pid of ``w2w <program>`` whose environment holds ``env_entry`` (this stack's own)."""
    for d in os.listdir("/proc"):
        if not d.isdigit():
            continue
        try:
            with open(f"/proc/{d}/environ", "rb") as f:
                env = f.read().split(b"\0")
            with open(f"/proc/{d}/cmdline", "rb") as f:
                argv = f.read().split(b"\0")
        except OSError:
            continue
        if env_entry.encode() in env and argv[-2:] == [program.encode(), b""]:
            return int(d)
    raise AssertionError(f"no {program} process with {env_entry}")


def service_pid(endpoint: str, service: str) -> int:
    """The pid of ``w2w <service>`` started for this stack (found by its W2W_CONNECT)."""
    return _pid_of(f"W2W_CONNECT={endpoint}", service)


class Watch:
    """The liveliness of one service as the test's own session sees it: events, not polling."""

    def __init__(self, bus: ZenohBus, service: str, name: str) -> None:
        self.down, self.up = threading.Event(), threading.Event()
        self.up_at = 0.0
        bus.watch_alive(bus.keys.alive(service, name), self._on)

    def _on(self, _key: str, alive: bool) -> None:
        if not alive:
            self.down.set()
        elif self.down.is_set():
            self.up_at = time.monotonic()
            self.up.set()


def kill_and_poll(base: str, bus: ZenohBus, endpoint: str, service: str, name: str, plan_codes=(200,)):
    """kill -9 the service; until it is back, ask /api/health and /api/plan again and again
    (bounded). Returns how long until its token was back, how long until a plan was served
    again, and every answer."""
    watch = Watch(bus, service, name)
    pid = service_pid(endpoint, service)
    killed_at = time.monotonic()
    os.kill(pid, signal.SIGKILL)
    answers = []
    deadline = killed_at + BACK_WITHIN_S + 5
    served_at = None  # when a plan was first answered 200 again after the restart
    while time.monotonic() < deadline and served_at is None:
        answers.append(("health", *call(base, "GET", "/api/health")))
        answers.append(("plan", *call(base, "POST", "/api/plan", {"tokens": TOKENS, "author": "test"})))
        if watch.up.is_set() and answers[-1][1] == 200:
            served_at = time.monotonic()
    assert watch.down.wait(1), f"{service} was never seen gone"
    assert watch.up.is_set(), f"{service} did not come back within {deadline - killed_at:.0f} s"
    assert served_at is not None, "no plan was answered after the restart"
    print(f"{service} back {watch.up_at - killed_at:.2f} s after kill -9, plans served again after "
          f"{served_at - killed_at:.2f} s; {len(answers)} answers meanwhile")
    for what, code, body in answers:
        ok = (200,) if what == "health" else plan_codes
        assert code in ok, f"{what} answered {code} {body} while {service} was restarting"
    # back means the page can use it again, not only that its token is there
    return watch.up_at - killed_at, served_at - killed_at, answers


class W2WRun:
    """``w2w run`` as a subprocess on free loopback ports, its output read line by line."""

    def __init__(self, tmp_path: Path) -> None:
        port, ui = free_port(), free_port()
        self.endpoint, self.base = f"tcp/127.0.0.1:{port}", f"http://127.0.0.1:{ui}"
        self.tmp = tmp_path
        self.proc = subprocess.Popen([sys.executable, "-m", "services.cli", "run", "--endpoint", self.endpoint,
                                      "--port", str(ui), "--recordings", str(tmp_path / "rec"),
                                      "--state", str(tmp_path / "st")],
                                     cwd=ROOT, env={**os.environ, "PYTHONUNBUFFERED": "1"}, stdout=subprocess.PIPE,
                                     stderr=subprocess.STDOUT, text=True)
        self.output: list[str] = []
        self._lines = threading.Condition()
        threading.Thread(target=self._read, daemon=True).start()

    def _read(self) -> None:
        for line in self.proc.stdout:
            with self._lines:
                self.output.append(line)
                self._lines.notify_all()

    def wait_line(self, start: str, timeout_s: float) -> bool:
        """Until a line of the launcher's output starts with ``start`` (bounded)."""
        with self._lines:
            return self._lines.wait_for(lambda: any(ln.startswith(start) or f" {start}" in ln for ln in self.output),
                                        timeout_s)

    def stop(self) -> None:
        self.proc.send_signal(signal.SIGINT)
        try:
            self.proc.wait(60)
        finally:
            if self.proc.poll() is None:
                self.proc.kill()


def router_pid(endpoint: str) -> int:
    """The pid of ``w2w router`` listening on this stack's endpoint (found by W2W_ROUTER_LISTEN)."""
    return _pid_of(f"W2W_ROUTER_LISTEN={endpoint}", "router")


ROUTER_BACK_WITHIN_S = 10.0  # from kill -9 of the router to the page planning again


def test_a_killed_router_is_restarted_alone_and_the_others_reconnect_on_their_own(tmp_path):
    run = W2WRun(tmp_path)
    try:
        assert run.wait_line("Word2Wave is up", 120), "the launcher never said it was up:\n" + "".join(run.output[-30:])
        assert call(run.base, "POST", "/api/plan", {"tokens": TOKENS, "author": "test"})[0] == 200
        services = [("translator", "default"), ("planner", "default"), ("recorder", "recorder"), ("asr", "default"),
                    ("ui", "ui")]
        pids = {s: service_pid(run.endpoint, s) for s, _ in services}
        killed_at = time.monotonic()
        os.kill(router_pid(run.endpoint), signal.SIGKILL)
        assert run.wait_line("restarted router/default", ROUTER_BACK_WITHIN_S), \
            "the router was not restarted:\n" + "".join(run.output[-30:])
        answers, served_at = [], None
        while served_at is None and time.monotonic() - killed_at < ROUTER_BACK_WITHIN_S:
            code, body = call(run.base, "POST", "/api/plan", {"tokens": TOKENS, "author": "test"})
            answers.append(code)
            if code == 200:
                served_at = time.monotonic()
            else:
                threading.Event().wait(0.05)  # pacing only: a refusal is at once, and the cores are shared
        assert served_at is not None, f"no plan was answered within {ROUTER_BACK_WITHIN_S:g} s: {answers}"
        print(f"router killed: plans served again after {served_at - killed_at:.2f} s; answers {answers}")
        # while the services redial, a plan is refused (503: nobody serves it) or times out (504), never a 500
        assert set(answers) <= {200, 503, 504}, answers
        # nobody else was restarted: the same processes, and no restart in their statuses
        assert {s: service_pid(run.endpoint, s) for s, _ in services} == pids
        code, health = call(run.base, "GET", "/api/health")
        by = {(s["service"], s["name"]): s for s in health["services"]}
        for key in services:
            assert key in by and by[key]["restarts"] == 0, (key, by.get(key))
        assert health["status"] == "ok", health
        log = "".join(run.output)
        assert "router/default exited with signal SIGKILL: restart 1 in 0.10 s" in log
        assert all(f"{s}/{n} exited" not in log for s, n in services), log
    finally:
        run.stop()


def test_killed_services_come_back_and_the_page_answers_throughout(tmp_path):
    run = W2WRun(tmp_path)
    endpoint, base, output = run.endpoint, run.base, run.output
    bus = None
    try:
        assert run.wait_line("Word2Wave is up", 120), "the launcher never said it was up:\n" + "".join(output[-30:])
        assert call(base, "POST", "/api/plan", {"tokens": TOKENS, "author": "test"})[0] == 200
        bus = ZenohBus.open("local", [endpoint])
        # the translator: plans need no translator, so they succeed all the while
        _, away_s, _ = kill_and_poll(base, bus, endpoint, "translator", "default")
        assert away_s < BACK_WITHIN_S, f"the translator was back only after {away_s:.2f} s"
        # the planner: while it is away a plan is refused at once (503), never left hanging
        _, away_s, answers = kill_and_poll(base, bus, endpoint, "planner", "default", plan_codes=(200, 503))
        assert away_s < BACK_WITHIN_S, f"the planner was back only after {away_s:.2f} s"
        assert any(a[0] == "plan" and a[1] == 503 for a in answers), "the planner's absence was never seen"
        # the recorder; its new file begins with the gap
        back_s, away_s, _ = kill_and_poll(base, bus, endpoint, "recorder", "recorder")
        assert away_s < BACK_WITHIN_S, f"the recorder was back only after {away_s:.2f} s"
        # the bound for the recorder: recording again (its token is declared only once it
        # has subscribed and opened its new file) in under a second
        assert back_s < RECORDER_BACK_WITHIN_S, f"the recorder was recording again only after {back_s:.2f} s"
        code, health = call(base, "GET", "/api/health")
        by = {(s["service"], s["name"]): s for s in health["services"]}
        for key in (("translator", "default"), ("planner", "default"), ("recorder", "recorder")):
            assert (by[key]["restarts"], by[key]["last_exit"]) == (1, -9), by[key]
        assert by[("ui", "ui")]["restarts"] == 0 and health["status"] == "ok"
        log = "".join(output)
        assert "planner/default exited with signal SIGKILL: restart 1 in 0.10 s" in log
    finally:
        if bus is not None:
            bus.close()
        run.stop()
    files = sorted((tmp_path / "rec").glob("*.mcap"), key=lambda p: p.stat().st_mtime_ns)
    assert len(files) == 2, files
    cut, fresh = read_recording(files[0]), read_recording(files[1])
    assert not cut.complete and fresh.complete
    first = fresh.messages[0]
    assert first.topic == "w2w/local/recorder/gap"
    gap = decode_any(first.data, first.encoding)
    assert isinstance(gap, RecordingGap) and gap.previous_file == files[0].name
    assert gap.from_s <= gap.to_s and gap.to_s - gap.from_s < 10
    # nothing the cut-off file holds is later than where the gap begins
    assert max(m.log_time_ns for m in cut.messages) / 1e9 == pytest.approx(gap.from_s)
