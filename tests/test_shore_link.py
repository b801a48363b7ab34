"""Shore and vessel on two hosts joined by a real link: two network namespaces and a veth pair,
the shore profile in one, the vessel profile in the other, every link TLS with the test's own CA.

Addresses are in 198.18.0.0/30 (the benchmarking range, RFC 2544) on that pair only; nothing
leaves the namespaces. Skipped, with the reason, where namespaces cannot be made (not root, no
iproute2, a sandbox without CAP_SYS_ADMIN).
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

from shared.certs import init

ROOT = Path(__file__).resolve().parents[1]
SHORE_IP, VESSEL_IP = "198.18.0.1", "198.18.0.2"
TAG = f"{os.getpid() % 100000}"
NS = {"shore": f"w2w-shore-{TAG}", "vessel": f"w2w-vessel-{TAG}"}
VETH = {"shore": f"w2ws{TAG}", "vessel": f"w2wv{TAG}"}
UI = "http://127.0.0.1:8000"
TEXT = "Start at 38.7969 N, 75.1538 W. Dive to 5 m. End at 38.7968 N, 75.1535 W."
UP_TIMEOUT_S = 180


def ip(*args: str) -> None:
    subprocess.run(["ip", *args], check=True, capture_output=True, text=True)


def probe(host: str, *args: str, timeout_s: float = 30) -> dict:
    out = subprocess.run(["ip", "netns", "exec", NS[host], sys.executable, "-m", "tests.netns_probe", *args],
                         cwd=ROOT, capture_output=True, text=True, timeout=timeout_s)
    lines = [ln for ln in out.stdout.splitlines() if ln.startswith("{")]
    assert lines, f"probe {args[0]} printed nothing: {out.stderr[-2000:]}"
    return json.loads(lines[-1])


def http(method: str, path: str, body: dict | None = None) -> dict:
    return probe("vessel", "http", method, UI + path, *( [json.dumps(body)] if body is not None else []))


@pytest.fixture(scope="module")
def link():
    if os.geteuid() != 0 or shutil.which("ip") is None:
        pytest.skip("network namespaces need root and iproute2 (`ip`)")
    try:
        ip("netns", "add", NS["shore"])
    except subprocess.CalledProcessError as exc:
        pytest.skip(f"cannot create a network namespace here: {exc.stderr.strip()}")
    try:
        ip("netns", "add", NS["vessel"])
        ip("link", "add", VETH["shore"], "type", "veth", "peer", "name", VETH["vessel"])
        for host, addr in (("shore", SHORE_IP), ("vessel", VESSEL_IP)):
            ip("link", "set", VETH[host], "netns", NS[host])
            ip("-n", NS[host], "addr", "add", f"{addr}/30", "dev", VETH[host])
            ip("-n", NS[host], "link", "set", VETH[host], "up")
            ip("-n", NS[host], "link", "set", "lo", "up")
        yield
    finally:
        for ns in NS.values():
            subprocess.run(["ip", "netns", "del", ns], capture_output=True)


class Host:
    """One `w2w run --profile …` inside a namespace, its output kept for the failure message."""

    def __init__(self, host: str, profile: str, env: dict[str, str], recordings: Path) -> None:
        self.lines: list[str] = []
        self.up = threading.Event()
        self.proc = subprocess.Popen(
            ["ip", "netns", "exec", NS[host], sys.executable, "-m", "services.cli", "run", "--profile", profile,
             "--recordings", str(recordings), "--state", str(recordings.parent / f"{host}-state")],
            cwd=ROOT, env={**os.environ, **env, "PYTHONUNBUFFERED": "1"}, stdout=subprocess.PIPE,
            stderr=subprocess.STDOUT, text=True)
        threading.Thread(target=self._read, daemon=True).start()

    def _read(self) -> None:
        for line in self.proc.stdout:
            self.lines.append(line)
            if line.startswith("Word2Wave is up"):
                self.up.set()
        self.up.set()  # it exited: wait_up tells which

    def wait_up(self) -> None:
        if not self.up.wait(UP_TIMEOUT_S) or not any(ln.startswith("Word2Wave is up") for ln in self.lines):
            raise AssertionError("stack did not come up:\n" + "".join(self.lines[-40:]))

    def stop(self) -> None:
        if self.proc.poll() is None:
            self.proc.send_signal(2)
            try:
                self.proc.wait(30)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()


@pytest.fixture(scope="module")
def stacks(link, tmp_path_factory):
    tmp = tmp_path_factory.mktemp("shore-link")
    certs = tmp / "certs"
    init(certs, hosts=[SHORE_IP])
    init(tmp / "other-ca")  # a second deployment: its certificates must not be accepted
    env = {"W2W_CERTS": str(certs), "W2W_SHORE": f"tls/{SHORE_IP}:7447"}
    shore = Host("shore", "shore", env, tmp / "shore-recordings")
    shore.wait_up()
    vessel = Host("vessel", "vessel", env, tmp / "recordings")
    try:
        vessel.wait_up()
        yield {"certs": certs, "other": tmp / "other-ca", "shore": shore, "vessel": vessel,
               "recordings": tmp / "recordings"}
    finally:
        vessel.stop()
        shore.stop()


def translators() -> list[str]:
    h = http("GET", "/api/health")
    return [s["name"] for s in h["body"]["services"] if s["service"] == "translator"]


def wait_for(predicate, timeout_s: float) -> float:
    """Seconds until ``predicate()`` held, polling the UI's health (each poll is a request)."""
    t0 = time.monotonic()
    while not predicate():
        if time.monotonic() - t0 > timeout_s:
            raise AssertionError(f"not within {timeout_s} s")
    return time.monotonic() - t0


def test_a_mission_is_translated_across_the_link_over_tls(stacks):
    wait_for(lambda: translators() == ["default"], 30)  # the shore translator, seen on the vessel
    r = http("POST", "/api/translate", {"text": TEXT, "author": "ana"})
    assert r["status"] == 200, r
    assert r["body"]["tokens"] == "[S: 38.7969, -75.1538] [Az: d, 5] [E: 38.7968, -75.1535]"
    assert r["body"]["translator"] == "default"


def test_wrong_certificate_or_password_is_refused(stacks):
    shore = f"tls/{SHORE_IP}:7447"
    certs = str(stacks["certs"])
    assert probe("vessel", "connect", shore, certs, "launcher", "--timeout-s", "3") == {"connected": True}
    assert not probe("vessel", "connect", shore, str(stacks["other"]), "launcher", "--timeout-s", "3")["connected"]
    assert not probe("vessel", "connect", shore, certs, "launcher", "--password", "guess", "--timeout-s", "3")["connected"]
    # and on board: the vessel router refuses them alike
    assert not probe("vessel", "connect", "tls/localhost:7447", str(stacks["other"]), "ui", "--timeout-s", "3")["connected"]


def test_a_service_publishing_outside_its_acl_is_refused(stacks):
    certs = str(stacks["certs"])
    allowed = "w2w/local/status/translator/probe"
    outside = ["w2w/local/planner/draft/current", "w2w/local/vehicle/upload/status"]
    listener = subprocess.Popen(
        ["ip", "netns", "exec", NS["vessel"], sys.executable, "-m", "tests.netns_probe", "listen", "tls/localhost:7447",
         certs, "recorder", "w2w/**", allowed, "--timeout-s", "30"],
        cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        assert json.loads(listener.stdout.readline()) == {"ready": True}
        assert probe("shore", "publish", "tls/localhost:7447", certs, "translator", allowed, *outside) == {"rounds": 30}
        seen = json.loads(listener.stdout.readline())
    finally:
        listener.kill()
        listener.wait()
    assert seen["finished"] and allowed in seen["seen"]
    assert not set(outside) & set(seen["seen"]), seen  # the translator may not write the draft or upload status


def test_the_link_fails_and_comes_back_without_restarts(stacks):
    vessel, shore = stacks["vessel"], stacks["shore"]
    assert http("POST", "/api/plan", {"tokens": "[S: 38.7969, -75.1538] [Az: d, 4] [E: 38.7968, -75.1535]"})["status"] == 200
    ip("-n", NS["vessel"], "link", "set", VETH["vessel"], "down")
    try:
        gone_s = wait_for(lambda: translators() == [], 15)
        print(f"shore seen unreachable after {gone_s:.1f} s")
        t0 = time.monotonic()
        r = http("POST", "/api/translate", {"text": TEXT})
        assert r["status"] == 503 and r["body"]["detail"] == "no translator is running"
        assert time.monotonic() - t0 < 5  # fails fast (the probe's own start-up included)
        during = http("POST", "/api/plan", {"tokens": "[S: 38.7969, -75.1538] [Az: d, 6] [E: 38.7968, -75.1535]"})
        assert during["status"] == 200 and during["body"]["plan"]["stats"]["waypoint_count"] >= 3
    finally:
        ip("-n", NS["vessel"], "link", "set", VETH["vessel"], "up")
    back_s = wait_for(lambda: translators() == ["default"], 60)
    print(f"shore back {back_s:.1f} s after the link returned")
    r = http("POST", "/api/translate", {"text": TEXT})
    assert r["status"] == 200, r
    assert vessel.proc.poll() is None and shore.proc.poll() is None  # nothing restarted: the launchers still run
    assert not any("exited with code" in ln for ln in vessel.lines + shore.lines)

    vessel.stop()  # the recording is closed and complete
    from shared.recording import read_recording

    files = sorted(stacks["recordings"].glob("*.mcap"))
    assert files, "no recording"
    drafts = []
    topics = set()
    for f in files:
        for rec in read_recording(f).messages:
            topics.add(rec.topic)
            if rec.topic.endswith("/planner/draft/current"):
                drafts.append(json.loads(rec.data)["version"])
    versions = sorted(set(drafts))
    assert versions == list(range(1, max(versions) + 1)) and len(versions) >= 4, versions  # before, during, after
    assert any("/trace/translate/" in t for t in topics)  # the shore's replies are in the vessel's recording
