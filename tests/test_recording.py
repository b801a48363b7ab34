"""MCAP recordings: round trip in memory and on disk, JSON Schema per channel, truncation read
up to the damage by this project's reader and by @mcap/core's stream reader (npm)."""

import io
import json
import random
import shutil
import subprocess
from pathlib import Path

import pytest

from services.recorder.node import make_sink
from shared.bus import RawSample
from shared.codec import decode_any, encode
from shared.messages import ServiceStatus, TranslateRequest
from shared.recording import Recorder, RecordingError, iter_recording, read_recording, ReadResult, summarise

JS = Path(__file__).parent / "js"


def write_session(target, n=400):
    rec = Recorder(target)
    sink = make_sink(rec, counters := {})
    for i in range(n):
        msg = (ServiceStatus(service="planner", name="default", state="ready", detail=f"#{i}") if i % 3 else
               TranslateRequest(text=f"start at {i} N 2 E", request_id=str(i)))
        key = "w2w/v/status/planner/default" if i % 3 else "w2w/v/trace/translate/a/request"
        data, enc = encode(msg)
        sink(RawSample(key, data, enc, 1_000_000_000 + i * 1_000_000))
    sink(RawSample("w2w/v/x", b"{broken", "application/json;w2w/plan/v1/Draft", 2_000_000_000))
    sink(RawSample("w2w/v/x", b"{}", "text/plain", 2_000_000_000))
    rec.close()
    return counters


def test_in_memory_round_trip():
    buf = io.BytesIO()
    counters = write_session(buf, 50)
    assert counters["dropped"] == 2  # malformed messages are not recorded
    buf.seek(0)
    result = ReadResult()
    msgs = list(iter_recording(buf, result))
    assert result.complete and len(msgs) == 50
    assert msgs[0].topic == "w2w/v/trace/translate/a/request" and msgs[0].schema == "w2w/translate/v1/TranslateRequest"
    assert [m.log_time_ns for m in msgs] == sorted(m.log_time_ns for m in msgs)
    for m in msgs:
        assert decode_any(m.data, m.encoding)
    assert result.schemas["w2w/service/v1/ServiceStatus"]["properties"]["state"]["enum"][0] == "starting"


def test_info_and_bad_files(tmp_path):
    p = tmp_path / "s.mcap"
    write_session(p, 30)
    text = summarise(p)
    assert "messages: 30" in text and "complete: yes" in text and "[w2w/service/v1/ServiceStatus]" in text
    junk = tmp_path / "junk.mcap"
    junk.write_bytes(b"hello world, not mcap")
    with pytest.raises(RecordingError, match="not an MCAP file"):
        read_recording(junk)


def test_flushes_while_running(tmp_path):
    """What a kill -9 leaves: everything up to the last flush is readable."""
    p = tmp_path / "live.mcap"
    rec = Recorder(p, flush_interval_s=60)
    data, enc = encode(ServiceStatus(service="a", name="b", state="ready"))
    for i in range(20):
        rec.write("w2w/v/status/a/b", "w2w/service/v1/ServiceStatus", data)
    rec.flush()  # the periodic flush, made explicit
    r = read_recording(p)
    assert len(r.messages) == 20 and not r.complete
    rec.close()
    assert read_recording(p).complete


def _node_reader_ready() -> bool:
    if shutil.which("node") is None or shutil.which("npm") is None:
        return False
    if not (JS / "node_modules" / "@mcap" / "core").exists():
        r = subprocess.run(["npm", "ci", "--no-audit", "--no-fund"], cwd=JS, capture_output=True, text=True, timeout=300)
        if r.returncode != 0:
            pytest.fail(f"npm ci failed in {JS}: {r.stderr[-500:]}")
    return True


def test_truncated_recordings_read_up_to_the_damage(tmp_path):
    p = tmp_path / "full.mcap"
    write_session(p, 600)
    data = p.read_bytes()
    full = read_recording(p).messages
    have_node = _node_reader_ready()
    rng = random.Random(7)
    for cut in sorted(rng.sample(range(9, len(data) - 1), 12)):
        t = tmp_path / f"cut{cut}.mcap"
        t.write_bytes(data[:cut])
        ours = read_recording(t)
        assert not ours.complete and "near byte" in (ours.damage or "") or len(ours.messages) == len(full)
        # what was read is a prefix of the session, unchanged
        assert [m.data for m in ours.messages] == [m.data for m in full[:len(ours.messages)]]
        if have_node:
            out = subprocess.run(["node", str(JS / "read_mcap.mjs"), str(t)], capture_output=True, text=True, timeout=60)
            assert out.returncode == 0, out.stderr
            js = json.loads(out.stdout)
            assert js["messages"] == len(ours.messages), (cut, js, len(ours.messages))
            assert js["footer"] is False
    if not have_node:
        pytest.skip("node/npm not installed: @mcap/core half of the check not run")
