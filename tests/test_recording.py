"""MCAP recordings: round trip in memory and on disk, JSON Schema per channel that Foxglove's rules
decode (a fresh recording of a planner session), truncation read up to the damage by this
project's reader and by @mcap/core's stream reader (npm)."""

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
from tests.foxglove_rules import FoxgloveSchemaError, decode, parse_json_schema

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


def record_planner_session(path, state_dir):
    """A fresh recording of a session on an in-memory bus: the real planner wiring, a draft
    planned and approved, and one message of every other type on its own key."""
    import base64

    from services.planner.node import PlannerSettings, open_store, wire
    from shared.bus import MemoryBus, MemoryHub
    from shared.messages import (ApproveReply, ApproveRequest, AudioChunk, Doubt, DraftQuery, ExportFormats,
                                 ExportFormatsQuery, ExportReply, ExportRequest, HistoryQuery,
                                 HistoryReply, PlanReply, PlanRequest, RecordingGap, StatusQuery, StepRequest, Transcript,
                                 TranslateResult, UploadRequest, UploadStatus, VehiclePosition, VehicleState,
                                 MissionProgress, VehicleCommand, VehicleCommandReply)
    from services.planner.upload import mission_load

    rec = Recorder(path)
    hub = MemoryHub()
    planner, client = MemoryBus("v", hub), MemoryBus("v", hub)
    client.subscribe_raw("w2w/**", make_sink(rec, {}))
    settings = PlannerSettings(vessel="v", state_dir=state_dir)
    wire(planner, settings, open_store(settings))
    tokens = "[S: 38.7969, -75.1538] [Mv: 180, 60, 1.5, d, 5] [Cr: 1, 10, cw, a, 2] [Az: d, 3] [E: 38.7968, -75.1535]"
    draft = client.request_one(client.keys.plan, PlanRequest(tokens=tokens, text="a test"), PlanReply).draft
    client.request_one(client.keys.approve, ApproveRequest(version=draft.version, author="sup"), ApproveReply)
    client.request_one(client.keys.draft_query, DraftQuery(), PlanReply)
    client.request_one(client.keys.history, HistoryQuery(limit=5), HistoryReply)
    client.request_one(client.keys.undo, StepRequest(author="sup"), PlanReply)  # nothing to undo: an error reply
    client.request_one(client.keys.export, ExportRequest(format="csv"), ExportReply)
    client.request_one(client.keys.export_formats, ExportFormatsQuery(), ExportFormats)
    k = client.keys
    for key, msg in [
        (k.audio("s1"), AudioChunk(stream_id="s1", seq=0, sample_rate_hz=16000,
                                   pcm_b64=base64.b64encode(b"\0\1" * 160).decode())),
        (k.transcript("s1"), Transcript(stream_id="s1", text="start at", final=False)),
        (k.trace(k.translate("a"), "request"), TranslateRequest(text="start at 38.8 N 75.1 W", request_id="r1")),
        (k.trace(k.translate("a"), "reply"), TranslateResult(request_id="r1", translator="a", model="m",
                                                            error="no end position")),
        (k.trace(k.translate("a"), "reply"), TranslateResult(
            request_id="r2", translator="a", model="m", tokens="[S: 38.8, -75.1] [E: 38.8, -75.1]",
            uncertain=[Doubt(index=1, reason="the model reads it differently")])),
        (k.trace(k.upload, "request"), UploadRequest(version=draft.version)),
        (k.upload_status, UploadStatus(version=draft.version, state="failed", result="NO_VEHICLE")),
        (k.vehicle_position, VehiclePosition.at(38.79685, -75.1537, 4.5)),
        (k.status("planner", "default"), ServiceStatus(service="planner", name="default", state="ready")),
        (k.trace(k.status("*", "*"), "request"), StatusQuery()),
        (k.recording_gap, RecordingGap(previous_file="w2w-1.mcap", from_s=1.0, to_s=2.5)),
        (k.trace(k.vehicle_load, "request"), mission_load(draft.model_copy(update={"approved": True}), "sup", None)),
        (k.vehicle_state, VehicleState(url="tcp:127.0.0.1:5760", link="ok", lat=38.79685, lon=-75.1537, depth_m=4.5,
                                       heading_deg=180.0, speed_mps=1.5, armed=True, mode="AUTO", battery_pct=87.0)),
        (k.vehicle_state, VehicleState(url="tcp:127.0.0.1:5760", link="lost", link_detail="no heartbeat for 3.2 s")),
        (k.mission_progress, MissionProgress(version=draft.version, state="running", mission_item=2, item_count=6,
                                             command=1, command_text="[Mv: 180, 60, 1.5, d, 5]",
                                             distance_to_go_m=120.0, eta_s=80.0)),
        (k.trace(k.vehicle_command, "request"), VehicleCommand(action="start", version=draft.version, author="sup")),
        (k.vehicle_event, VehicleCommandReply(action="start", version=draft.version, author="sup", accepted=True,
                                              message="started")),
    ]:
        client.publish(key, msg)
    planner.close()
    client.close()
    rec.close()
    return draft


def test_a_fresh_recording_decodes_in_foxglove_and_shows_the_mission_on_its_map(tmp_path):
    from jsonschema import Draft202012Validator

    from shared.messages import MESSAGE_TYPES, Draft

    path = tmp_path / "session.mcap"
    record_planner_session(path, tmp_path / "state")
    result = read_recording(path)
    assert result.complete
    assert set(result.schemas) == set(MESSAGE_TYPES)  # every message type, each with its schema
    by_schema: dict[str, list] = {}
    for m in result.messages:
        by_schema.setdefault(m.schema, []).append(m)
    for name, schema in result.schemas.items():
        try:
            datatypes = parse_json_schema(schema, name)
        except FoxgloveSchemaError as exc:
            pytest.fail(f"Foxglove cannot decode channels of {name}: {exc}")
        validator = Draft202012Validator(schema)
        for m in by_schema[name]:
            decode(datatypes, name, m.data)  # what the app does to each message
            problems = [e.message for e in validator.iter_errors(json.loads(m.data))]
            assert not problems, (name, problems)  # and the schema says what the messages hold
    # the draft's fields, as Raw Messages lists them
    draft_type = parse_json_schema(result.schemas[Draft.SCHEMA], Draft.SCHEMA)
    assert {"plan", "tokens", "version", "approved"} <= {f["name"] for f in draft_type[Draft.SCHEMA]}
    assert {"waypoints", "checks", "stats"} <= {f["name"] for f in draft_type[f"{Draft.SCHEMA}.plan"]}
    # the Map panel: the plan as foxglove.GeoJSON with every draft, the vehicle as foxglove.LocationFix
    drafts = [Draft.model_validate_json(m.data) for m in by_schema[Draft.SCHEMA] if m.topic == "w2w/v/planner/draft/current"]
    maps = by_schema["foxglove.GeoJSON"]
    assert len(drafts) == 2 and len(maps) == 2 and {m.topic for m in maps} == {"w2w/v/planner/draft/map"}
    for d, m in zip(drafts, maps):
        collection = json.loads(json.loads(m.data)["geojson"])
        path_feature = collection["features"][-1]
        assert path_feature["properties"]["tokens"] == d.tokens
        assert path_feature["geometry"]["coordinates"] == [[w.lon, w.lat] for w in d.plan.waypoints]
    (fix,) = [json.loads(m.data) for m in by_schema["foxglove.LocationFix"]]
    assert (fix["latitude"], fix["longitude"], fix["altitude"]) == (38.79685, -75.1537, -4.5)
    assert set(fix["timestamp"]) == {"sec", "nsec"} and len(fix["position_covariance"]) == 9


def test_a_message_shape_foxglove_cannot_read_is_caught_where_it_is_defined():
    from pydantic import Field

    from shared.codec import SchemaShapeError, json_schema
    from shared.messages import Message

    class Both(Message):
        SCHEMA = "w2w/test/v1/Both"
        value: int | str = 0

    class Grid(Message):
        SCHEMA = "w2w/test/v1/Grid"
        rows: list[list[float]] = Field(default_factory=list)

    for cls in (Both, Grid):
        with pytest.raises(SchemaShapeError, match=cls.SCHEMA):
            json_schema(cls)


def test_flushes_while_running(tmp_path):
    """What a kill -9 leaves: everything up to the last flush is readable."""
    p = tmp_path / "live.mcap"
    rec = Recorder(p, flush_interval_s=60)
    data, enc = encode(ServiceStatus(service="a", name="b", state="ready"))
    for _ in range(20):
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
