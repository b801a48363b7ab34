"""The real processes over a real Zenoh router on loopback: UI API → translator → planner,
recorded to MCAP; liveliness on SIGKILL; two translators; replay; malformed messages."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import threading
import time

import pytest

from services.translator.translate import DEFAULT_CHECKPOINT
from shared.bus import ZenohBus
from shared.codec import decode_any, encode
from shared.messages import Draft
from shared.recording import read_recording
from shared.replay import replay
from tests.stack import RunningStack

pytestmark = pytest.mark.skipif(not (DEFAULT_CHECKPOINT / "ct2-int8" / "model.bin").exists(),
                                reason="no shipped translator checkpoint")

# A short mission: these tests are about the services, not the model's accuracy (tested apart).
TEXT = "Start at 38.7969 N, 75.1538 W. Move south 100 m at a depth of 5 m. End at 38.7960 N, 75.1540 W."
EXPECTED = "[S: 38.7969, -75.1538] [Mv: 180, 100, 1, d, 5] [E: 38.796, -75.154]"


@pytest.fixture(scope="module")
def stack(tmp_path_factory):
    with RunningStack(tmp_path_factory.mktemp("stack"), translators=("alpha", "beta")) as s:
        yield s


def test_text_in_plan_out(stack):
    code, body = stack.call("POST", "/api/translate", {"text": TEXT, "author": "ana"})
    assert code == 200, body
    assert body["tokens"] == EXPECTED
    assert body["plan"]["stats"]["waypoint_count"] == 3 and body["plan"]["checks"] == []
    code, draft = stack.call("GET", "/api/draft")
    assert code == 200 and draft["tokens"] == EXPECTED and draft["author"] == "ana"
    code, health = stack.call("GET", "/api/health")
    names = {(s["service"], s["name"]) for s in health["services"]}
    assert {("translator", "alpha"), ("translator", "beta"), ("planner", "default"), ("asr", "default"),
            ("recorder", "recorder"), ("ui", "ui")} <= names
    asr = next(s for s in health["services"] if s["service"] == "asr")
    # no Vosk model here: Whisper (installed from the requirements) runs, else PocketSphinx's bundled
    # model, and the status says how to get Vosk's
    from services.asr.models import whisper_model_state

    engine = "whisper" if whisper_model_state(None)[0].ready else "pocketsphinx"
    assert asr["state"] == "ready" and asr["detail"].startswith(engine) and "W2W_VOSK_MODEL" in asr["detail"]


def test_choose_translator_by_name(stack):
    for name in ("alpha", "beta"):
        code, body = stack.call("POST", "/api/translate", {"text": TEXT, "translator": name})
        assert code == 200 and body["translator"] == name and body["tokens"] == EXPECTED


def test_a_transcript_comes_back_with_the_values_recognisers_mishear_marked(stack):
    said = "start at 38.7969 N, 75.1538 W, move south forty meters, end at 38.7966 N, 75.1538 W"
    code, typed = stack.call("POST", "/api/translate", {"text": said})
    assert code == 200 and typed["uncertain"] == []
    code, heard = stack.call("POST", "/api/translate", {"text": said, "from_speech": True})
    assert code == 200 and heard["tokens"] == typed["tokens"] == "[S: 38.7969, -75.1538] [Mv: 180, 40, 1, n, n] " \
        "[E: 38.7966, -75.1538]"
    assert [d["index"] for d in heard["uncertain"]] == [1] and "'forty' and 'fourteen'" in heard["uncertain"][0]["reason"]


def test_malformed_messages_are_dropped_and_nobody_dies(stack):
    bus = ZenohBus.open(stack.stack.vessel, [stack.stack.endpoint])
    try:
        k = bus.keys
        for key in (k.draft, k.status("x", "y"), k.transcript("s"), k.audio("s"), k.upload_status, "w2w/itest/any/thing"):
            bus.publish_raw(key, b"{definitely not json", "application/json;w2w/plan/v1/Draft")
            bus.publish_raw(key, b'{"vessel": 3}', "application/json;w2w/plan/v1/Draft")
        for key in (k.translate("alpha"), k.plan, k.approve, k.draft_query):
            bus.publish_raw(key, b"junk", "text/plain")
            for payload, enc in ((b"junk", "text/plain"), (b"{}", "application/json;w2w/plan/v1/Draft")):
                replies = bus.query_raw(key, payload, enc, 5.0)
                assert replies and all(not ok for *_, ok in replies), replies
                assert b"expected" in replies[0][1]
    finally:
        bus.close()
    for key, proc in stack.launcher.children:
        assert proc.poll() is None, f"{key} died"
    code, _ = stack.call("POST", "/api/translate", {"text": TEXT})
    assert code == 200


def test_killed_translator_is_reported_gone_and_comes_back(stack):
    """The launcher restarts it (tests/test_supervision_live.py times that); here: the UI hears
    of its death, never sends a 5xx other than 503 for it, and lists it again with its restart."""
    bus = ZenohBus.open(stack.stack.vessel, [stack.stack.endpoint])
    gone, back = threading.Event(), threading.Event()
    bus.watch_alive(bus.keys.alive("translator", "alpha"),
                    lambda key, up: (back.set() if gone.is_set() else None) if up else gone.set())
    proc = stack.process("translator/alpha")
    try:
        os.kill(proc.pid, signal.SIGKILL)
        proc.wait()
        # the router drops a killed session's token at once when it sees the connection close, or at
        # the latest when its lease (3 s) runs out: on a loaded machine the second can happen
        assert gone.wait(10), "the killed translator's token did not go within 10 s"
        t0 = time.monotonic()
        while not back.is_set():
            code, body = stack.call("POST", "/api/translate", {"text": TEXT, "translator": "alpha"})
            assert code in (200, 503), (code, body)
            assert time.monotonic() - t0 < 30, "the launcher did not restart the translator"
    finally:
        bus.close()
    t2 = time.monotonic()
    while "alpha" not in stack.call("GET", "/api/translators")[1]:
        assert time.monotonic() - t2 < 15.0, "the UI does not list the restarted translator after 15 s"
        time.sleep(0.05)  # the UI's own session sees the token a moment after this test's
    code, body = stack.call("POST", "/api/translate", {"text": TEXT, "translator": "alpha"})
    assert code == 200 and body["translator"] == "alpha"
    alpha = next(s for s in stack.call("GET", "/api/health")[1]["services"] if s["name"] == "alpha")
    assert (alpha["restarts"], alpha["last_exit"]) == (1, -9)
    assert stack.process("translator/alpha").pid != proc.pid


def test_session_is_in_the_recording_and_replays(tmp_path):
    with RunningStack(tmp_path, translators=("default",), vessel="rec") as s:
        code, body = s.call("POST", "/api/translate", {"text": TEXT, "author": "ana"})
        assert code == 200
        code, body = s.call("POST", "/api/approve", {"version": body["draft"]["version"], "author": "bo"})
        assert code == 200
        path = s.recording()
    result = read_recording(path)  # the recorder was stopped cleanly: a complete file
    assert result.complete and result.damage is None
    topics = {m.topic for m in result.messages}
    base = "w2w/rec"
    assert {f"{base}/planner/draft/current", f"{base}/trace/translate/default/request",
            f"{base}/trace/translate/default/reply", f"{base}/trace/planner/plan/request",
            f"{base}/trace/planner/plan/reply", f"{base}/trace/planner/approve/reply",
            f"{base}/status/translator/default", f"{base}/status/planner/default"} <= topics
    for m in result.messages:
        decode_any(m.data, m.encoding)  # every message decodes as its own schema
    assert set(result.schemas) >= {"w2w/plan/v1/Draft", "w2w/translate/v1/TranslateResult"}
    recorded = [m.data for m in result.messages if m.topic == f"{base}/planner/draft/current"]
    assert len(recorded) == 2  # the new draft, then the approved one
    maps = [m for m in result.messages if m.topic == f"{base}/planner/draft/map"]
    assert len(maps) == 2 and {m.schema for m in maps} == {"foxglove.GeoJSON"}  # the plan, for Foxglove's map

    # replay onto a fresh router: the same plan messages come out
    import zenoh

    from shared.bus import zenoh_config
    from tests.stack import free_port

    ep = f"tcp/127.0.0.1:{free_port()}"
    router = zenoh.open(zenoh_config("router", listen=[ep]))
    listener, player = ZenohBus.open("rec", [ep]), ZenohBus.open("rec", [ep])
    got = []
    both = threading.Event()

    def on_draft(_key, d):
        got.append(d)
        if len(got) == 2:
            both.set()

    listener.subscribe(listener.keys.draft, Draft, on_draft)
    try:
        done = replay(player, path, speed=0)
        assert done.complete
        assert both.wait(5), f"replay delivered {len(got)} of 2 drafts"
    finally:
        player.close()
        listener.close()
        router.close()
    assert [encode(d)[0] for d in got] == recorded


def processes_with_env(entry: str) -> list[int]:
    found = []
    for d in os.listdir("/proc"):
        if d.isdigit():
            try:
                with open(f"/proc/{d}/environ", "rb") as f:
                    if entry.encode() in f.read().split(b"\0"):
                        found.append(int(d))
            except OSError:
                continue
    return found


def test_launcher_stops_everything_on_sigint(tmp_path):
    from tests.stack import free_port

    env = {**os.environ, "PYTHONUNBUFFERED": "1"}
    port, ui = free_port(), free_port()
    proc = subprocess.Popen([sys.executable, "-m", "services.cli", "run", "--endpoint", f"tcp/127.0.0.1:{port}",
                             "--port", str(ui), "--recordings", str(tmp_path / "rec"), "--state", str(tmp_path / "st")],
                            cwd=os.path.dirname(os.path.dirname(__file__)), env=env, stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT, text=True)
    try:
        for line in proc.stdout:
            if line.startswith("Word2Wave is up"):
                break
        else:
            pytest.fail("the launcher never said it was up")
        proc.send_signal(signal.SIGINT)
        assert proc.wait(60) == 0
    finally:
        if proc.poll() is None:
            proc.kill()
    assert not processes_with_env(f"W2W_CONNECT=tcp/127.0.0.1:{port}"), "a service outlived the launcher"
    (mcap,) = list((tmp_path / "rec").glob("*.mcap"))
    assert read_recording(mcap).complete
    assert (tmp_path / "st" / "local.sqlite3").is_file()  # the planner was given the state folder
