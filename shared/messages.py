"""Every message on the bus, defined once: a pydantic model with a versioned schema name.

The bus codec, the MCAP recorder (JSON Schema per channel), the HTTP API and the UI all derive
from these classes; no service defines its own wire format. Key expressions live in `keys.py`.
"""

from __future__ import annotations

import time
from typing import Annotated, ClassVar, Literal

from pydantic import BaseModel, ConfigDict, Field

from shared.language.validate import Issue
from shared.plan import Plan


def now_s() -> float:
    return time.time()


class Message(BaseModel):
    """Base of every bus message. ``SCHEMA`` names the type and its version on the wire."""

    model_config = ConfigDict(extra="forbid", frozen=True)
    SCHEMA: ClassVar[str]


class AudioChunk(Message):
    SCHEMA: ClassVar[str] = "w2w/asr/v1/AudioChunk"
    stream_id: str = Field(min_length=1, max_length=100)
    seq: int = Field(ge=0)
    sample_rate_hz: int = Field(gt=0, le=192_000)
    channels: int = Field(default=1, ge=1, le=8)
    pcm_b64: str = Field(description="signed 16-bit little-endian PCM, base64",
                         json_schema_extra={"contentEncoding": "base64"})
    final: bool = Field(default=False, description="the operator stopped talking: flush a final transcript")


class Transcript(Message):
    SCHEMA: ClassVar[str] = "w2w/asr/v1/Transcript"
    stream_id: str
    text: str
    final: bool
    start_s: float = 0.0
    end_s: float = 0.0
    engine: str = ""


class TranslateRequest(Message):
    SCHEMA: ClassVar[str] = "w2w/translate/v1/TranslateRequest"
    text: str = Field(max_length=4000)
    request_id: str = ""
    # a speech recogniser's transcript: values recognisers mishear are marked for the speaker to confirm
    from_speech: bool = False


class Doubt(BaseModel):
    """A command of a translation the translator is not sure of: an operator confirms it before approval."""

    model_config = ConfigDict(extra="forbid", frozen=True)
    index: int = Field(ge=0, description="0-based index of the command in the tokens")
    reason: str = Field(max_length=2000)


class TranslateResult(Message):
    SCHEMA: ClassVar[str] = "w2w/translate/v1/TranslateResult"
    request_id: str = ""
    translator: str
    model: str
    tokens: str | None = None
    error: str | None = None
    confidence: list[float] = Field(default_factory=list)
    uncertain: list[Doubt] = Field(default_factory=list, description="commands to confirm, with why")
    latency_ms: float = 0.0


BASE_VERSION_HELP = ("the version the operator was looking at (0: there was no draft); a change made on any other "
                     "version is refused as a conflict. Absent: last writer wins, and the history says so")


class PlanRequest(Message):
    SCHEMA: ClassVar[str] = "w2w/plan/v1/PlanRequest"
    tokens: str = Field(max_length=20_000)
    author: str = Field(default="operator", max_length=100)
    text: str | None = Field(default=None, description="the operator's words, when the tokens came from a translation")
    base_version: int | None = Field(default=None, ge=0, description=BASE_VERSION_HELP)


class StepRequest(Message):
    """Undo or redo (which one is the key it is sent to): a new version equal to an earlier one."""

    SCHEMA: ClassVar[str] = "w2w/plan/v1/StepRequest"
    author: str = Field(default="operator", max_length=100)
    base_version: int | None = Field(default=None, ge=0, description=BASE_VERSION_HELP)


class Draft(Message):
    """The current mission draft of a vessel: what every operator's screen shows."""

    SCHEMA: ClassVar[str] = "w2w/plan/v1/Draft"
    vessel: str
    version: int = Field(ge=0)
    tokens: str
    text: str | None = None
    author: str
    changed_at_s: float = Field(default_factory=now_s)
    plan: Plan | None = None
    approved: bool = False
    approved_by: str | None = None
    # Added after v1 was first recorded; each has a default so older recordings still read.
    approved_at_s: float | None = None
    store_id: str = Field(default="", description="the draft database's identity: a new one means the numbering "
                          "started again, so a lower version is not a late message")
    action: Literal["edit", "translate", "undo", "redo"] = "edit"
    restores: int | None = Field(default=None, description="undo/redo: the version whose content this brings back")
    base_version: int | None = Field(default=None, description="the version its author was looking at; "
                                     "None: sent without one (last writer wins)")
    undo_to: int | None = Field(default=None, description="the version Undo would bring back from this one")
    redo_to: int | None = Field(default=None, description="the version Redo would bring back from this one")
    content_hash: str = Field(default="", description="sha256 of the tokens, vehicle profile and geofence: "
                              "what an approval is bound to")


class Conflict(BaseModel):
    """Why a change was refused: the draft moved on from the version its author was looking at."""

    model_config = ConfigDict(extra="forbid", frozen=True)
    base_version: int
    current_version: int
    changed_by: str = Field(default="", description="the author of the current version")
    authors: list[str] = Field(default_factory=list, description="everyone who changed the draft since base_version")
    current: Draft | None = None


class PlanReply(Message):
    SCHEMA: ClassVar[str] = "w2w/plan/v1/PlanReply"
    draft: Draft | None = None
    error: str | None = None
    conflict: Conflict | None = None


class HistoryQuery(Message):
    SCHEMA: ClassVar[str] = "w2w/plan/v1/HistoryQuery"
    before: int | None = Field(default=None, ge=1, description="only versions older than this; the newest when absent")
    limit: int = Field(default=30, ge=1, le=500)


class HistoryReply(Message):
    """Versions newest first, without their plans (GET one version for its plan)."""

    SCHEMA: ClassVar[str] = "w2w/plan/v1/HistoryReply"
    versions: list[Draft]
    current_version: int | None = None
    store_id: str = ""
    more: bool = Field(default=False, description="older versions remain")


class ApproveRequest(Message):
    SCHEMA: ClassVar[str] = "w2w/plan/v1/ApproveRequest"
    version: int = Field(ge=0)
    author: str = Field(default="operator", max_length=100)


class ApproveReply(Message):
    SCHEMA: ClassVar[str] = "w2w/plan/v1/ApproveReply"
    approved: bool
    version: int
    error: str | None = None
    blocking: list[Issue] = Field(default_factory=list)


class DraftQuery(Message):
    SCHEMA: ClassVar[str] = "w2w/plan/v1/DraftQuery"
    version: int | None = Field(default=None, description="a past version; the current one when absent")


class ExportRequest(Message):
    """A version of the draft as a file in one of the planner's export formats."""

    SCHEMA: ClassVar[str] = "w2w/plan/v1/ExportRequest"
    format: str = Field(min_length=1, max_length=64, description="a format's name, as ExportFormats lists it")
    version: int | None = Field(default=None, ge=1, description="the current version when absent")
    unapproved: bool = Field(default=False, description="an unapproved version too (its file says so)")


class ExportReply(Message):
    SCHEMA: ClassVar[str] = "w2w/plan/v1/ExportReply"
    outcome: Literal["ok", "no_format", "no_draft", "not_approved"]
    detail: str = Field(default="", description="why there is no file")
    text: str | None = None
    media_type: str | None = None
    file_name: str | None = None


class ExportFormat(BaseModel):
    name: str
    label: str = Field(description="as a button names it")
    suffix: str = Field(description="of the file written, with its dot")
    media_type: str
    readable: bool = Field(description="whether `w2w import` reads it back")


class ExportFormatsQuery(Message):
    """Asks the planner which export formats it writes."""

    SCHEMA: ClassVar[str] = "w2w/plan/v1/ExportFormatsQuery"


class ExportFormats(Message):
    SCHEMA: ClassVar[str] = "w2w/plan/v1/ExportFormats"
    formats: list[ExportFormat]


class UploadRequest(Message):
    SCHEMA: ClassVar[str] = "w2w/vehicle/v1/UploadRequest"
    version: int = Field(ge=1)
    author: str = Field(default="operator", max_length=100)
    to: str | None = Field(default=None, max_length=200, description="vehicle address; the planner's default when absent")


class UploadStatus(Message):
    SCHEMA: ClassVar[str] = "w2w/vehicle/v1/UploadStatus"
    version: int
    state: Literal["pending", "uploading", "verifying", "done", "failed"]
    progress: float = Field(default=0.0, ge=0, le=1)
    message: str = ""
    result: str | None = Field(default=None, description="MAV_MISSION_RESULT name or the failure's code")
    mismatches: list[str] = Field(default_factory=list)
    author: str = ""
    to: str = ""


class Time(BaseModel):
    """A time as Foxglove's schemas write it: whole seconds and nanoseconds since the epoch."""

    model_config = ConfigDict(extra="forbid", frozen=True)
    sec: int = Field(ge=0)
    nsec: int = Field(ge=0, le=999_999_999)

    @classmethod
    def of(cls, t_s: float) -> "Time":
        ns = round(t_s * 1e9)
        return cls(sec=ns // 1_000_000_000, nsec=ns % 1_000_000_000)


class VehiclePosition(Message):
    """Where the vehicle is, as Foxglove's ``foxglove.LocationFix`` (so its Map panel shows it):
    the field names are Foxglove's; latitude and longitude in degrees, altitude in metres above
    the sea surface (minus the depth)."""

    SCHEMA: ClassVar[str] = "foxglove.LocationFix"
    timestamp: Time
    frame_id: str = "vehicle"
    latitude: float
    longitude: float
    altitude: float
    position_covariance: list[float] = Field(default_factory=lambda: [0.0] * 9, min_length=9, max_length=9,
                                             description="m², east-north-up, row-major; unknown here")
    position_covariance_type: int = Field(default=0, ge=0, le=3, description="0: unknown")

    @classmethod
    def at(cls, lat_deg: float, lon_deg: float, depth_m: float, at_s: float | None = None) -> "VehiclePosition":
        return cls(timestamp=Time.of(now_s() if at_s is None else at_s), latitude=lat_deg, longitude=lon_deg,
                   altitude=-depth_m)

    @property
    def depth_m(self) -> float:
        return -self.altitude


class DraftMap(Message):
    """The current draft's plan as GeoJSON (the planner's GeoJSON export), as Foxglove's
    ``foxglove.GeoJSON``: published with every draft so a recording shows the mission on
    Foxglove's Map panel."""

    SCHEMA: ClassVar[str] = "foxglove.GeoJSON"
    geojson: str


class ServiceStatus(Message):
    SCHEMA: ClassVar[str] = "w2w/service/v1/ServiceStatus"
    service: str
    name: str
    state: Literal["starting", "ready", "degraded", "no_model", "stopping"]
    detail: str = ""
    model: str | None = None
    device: str | None = None
    sample_rate_hz: int | None = Field(default=None, description="a recogniser's input rate")
    rtf: float | None = Field(default=None, description="a recogniser's real-time factor (compute / audio time)")
    restarts: int = Field(default=0, ge=0, description="how often its supervisor (w2w run) has restarted it")
    last_exit: int | None = Field(default=None, description="the exit status of the run before this one "
                                  "(negative: killed by that signal); None on a first start")
    at_s: float = Field(default_factory=now_s)


class StatusQuery(Message):
    """Asks services for their current status (a late joiner's view of who is up and how)."""

    SCHEMA: ClassVar[str] = "w2w/service/v1/StatusQuery"


class RecordingGap(Message):
    """The first record of a recording started after a recorder that did not stop cleanly: the
    time in which nothing was recorded, and the file that was cut off, so that a reader of the
    two files knows the hole is real and not a quiet moment."""

    SCHEMA: ClassVar[str] = "w2w/recorder/v1/RecordingGap"
    previous_file: str = Field(description="the cut-off recording's file name (in the same folder)")
    from_s: float = Field(description="time of the last message the previous file holds (Unix seconds)")
    to_s: float = Field(description="when this file started recording (Unix seconds)")
    previous_damage: str | None = Field(default=None, description="where reading the previous file stopped")


class MissionItemSpec(BaseModel):
    """One MAVLink mission item as the vehicle is sent it, and the W2W command it belongs to."""

    model_config = ConfigDict(extra="forbid", frozen=True)
    command: int = Field(ge=0, le=65535, description="MAV_CMD")
    frame: int = Field(ge=0, le=255, description="MAV_FRAME")
    params: list[float] = Field(min_length=4, max_length=4, description="param1–4")
    lat: float = Field(ge=-90, le=90)
    lon: float = Field(ge=-180, le=180)
    alt: float = Field(description="m: negative is depth (relative frame), positive above the seabed (terrain frame)")
    w2w_command: int | None = Field(default=None, ge=0, description="0-based index of the W2W command it flies; "
                                    "None for item 0 (home)")


class MissionLoad(Message):
    """The planner asks the vehicle service to load an approved version onto the vehicle."""

    SCHEMA: ClassVar[str] = "w2w/vehicle/v1/MissionLoad"
    version: int = Field(ge=1)
    author: str = Field(max_length=100)
    to: str | None = Field(default=None, max_length=200, description="the vehicle address the operator meant; "
                           "refused unless it is the vehicle service's own link")
    items: list[MissionItemSpec] = Field(min_length=2, max_length=100_000)
    commands: list[str] = Field(description="each W2W command in canonical form, by index")


LinkState = Literal["none", "connecting", "ok", "lost"]


class VehicleState(Message):
    """The vehicle as its link reports it, 2–5 times a second. Unknown values are absent."""

    SCHEMA: ClassVar[str] = "w2w/vehicle/v1/VehicleState"
    at_s: float = Field(default_factory=now_s)
    url: str = Field(default="", description="the vehicle's MAVLink address")
    link: LinkState = Field(description="none: no vehicle configured; lost: no heartbeat for 3 s")
    link_detail: str = ""
    heartbeat_age_s: float | None = Field(default=None, ge=0, description="since the vehicle's last heartbeat")
    link_quality: float | None = Field(default=None, ge=0, le=1, description="share of the vehicle's packets "
                                       "received over the last second (MAVLink sequence numbers)")
    system_id: int | None = None
    lat: float | None = None
    lon: float | None = None
    depth_m: float | None = None
    altitude_m: float | None = Field(default=None, description="above the seabed, when a rangefinder sees it")
    heading_deg: float | None = Field(default=None, ge=0, lt=360)
    speed_mps: float | None = Field(default=None, ge=0)
    armed: bool | None = None
    mode: str | None = Field(default=None, description="ArduSub flight mode: MANUAL, AUTO, POSHOLD, SURFACE …")
    battery_pct: float | None = Field(default=None, ge=0, le=100)
    battery_v: float | None = Field(default=None, ge=0)
    status_text: str | None = Field(default=None, description="the vehicle's last STATUSTEXT")


class MissionProgress(Message):
    """Where the vehicle is in the mission it was loaded with: the item it flies, the W2W command
    that item belongs to, what is left and when it should be done."""

    SCHEMA: ClassVar[str] = "w2w/vehicle/v1/MissionProgress"
    at_s: float = Field(default_factory=now_s)
    version: int | None = Field(default=None, description="the draft version loaded; None: none loaded "
                                "through this service since it started")
    state: Literal["none", "loaded", "running", "paused", "aborted", "done"]
    mission_item: int | None = Field(default=None, ge=0, description="MISSION_CURRENT: the item being flown")
    item_count: int = Field(default=0, ge=0)
    reached: int | None = Field(default=None, ge=0, description="the last MISSION_ITEM_REACHED")
    command: int | None = Field(default=None, ge=0, description="0-based index of the W2W command being flown")
    command_text: str | None = None
    distance_to_go_m: float | None = Field(default=None, ge=0)
    eta_s: float | None = Field(default=None, ge=0, description="seconds to the end at the planned speeds")


VehicleAction = Literal["start", "pause", "abort"]


class VehicleCommand(Message):
    """A supervisor's start (arm, then AUTO), pause (hold position) or abort (surface or hold, as
    the vehicle profile says) of the mission loaded as ``version``."""

    SCHEMA: ClassVar[str] = "w2w/vehicle/v1/VehicleCommand"
    action: VehicleAction
    version: int = Field(ge=1, description="the mission version the supervisor confirmed; refused unless it is "
                         "the one on the vehicle")
    author: str = Field(max_length=100)


class VehicleCommandReply(Message):
    """How a command was answered; also published on the vehicle event key, so that the recording
    holds every start, pause and abort with who gave it."""

    SCHEMA: ClassVar[str] = "w2w/vehicle/v1/VehicleCommandReply"
    action: VehicleAction
    version: int
    author: str
    accepted: bool
    message: str
    at_s: float = Field(default_factory=now_s)


MESSAGE_TYPES: dict[str, type[Message]] = {
    cls.SCHEMA: cls
    for cls in (AudioChunk, Transcript, TranslateRequest, TranslateResult, PlanRequest, StepRequest, Draft, PlanReply,
                HistoryQuery, HistoryReply, ApproveRequest, ApproveReply, DraftQuery, ExportRequest, ExportReply,
                ExportFormatsQuery, ExportFormats, UploadRequest, UploadStatus,
                VehiclePosition, DraftMap, ServiceStatus, StatusQuery, RecordingGap, MissionLoad, VehicleState,
                MissionProgress, VehicleCommand, VehicleCommandReply)
}


# ---------------------------------------------------------------------------------------
# The UI's WebSocket events (server → browser): not bus messages, but defined here, once, beside
# the messages they carry. Each is ``{"type": …, …}``; `UIEvent` is their discriminated union.
# ---------------------------------------------------------------------------------------


# one live service as the UI lists it (``/api/health``, the ``services`` event)
class ServiceInfo(BaseModel):
    service: str
    name: str
    state: str
    detail: str = ""
    model: str | None = None
    device: str | None = None
    restarts: int = Field(default=0, description="how often its supervisor restarted it")
    last_exit: int | None = Field(default=None, description="exit status of its previous run (negative: the signal)")


class Speaking(BaseModel):
    """Someone else's microphone is on: who, and whether that utterance has ended."""

    operator: str
    final: bool
    stream_id: str


class ServicesEvent(BaseModel):
    type: Literal["services"] = "services"
    data: list[ServiceInfo]


class DraftEvent(BaseModel):
    type: Literal["draft"] = "draft"
    data: Draft | None = Field(description="the current draft; null when the planner has none any more")


class TranscriptEvent(BaseModel):
    type: Literal["transcript"] = "transcript"
    data: Transcript


class SpeakingEvent(BaseModel):
    type: Literal["speaking"] = "speaking"
    data: Speaking


class UploadEvent(BaseModel):
    type: Literal["upload"] = "upload"
    data: UploadStatus


class PositionEvent(BaseModel):
    type: Literal["position"] = "position"
    data: VehiclePosition


class VehicleEvent(BaseModel):
    type: Literal["vehicle"] = "vehicle"
    data: VehicleState


class ProgressEvent(BaseModel):
    type: Literal["progress"] = "progress"
    data: MissionProgress


class VehicleCommandEvent(BaseModel):
    type: Literal["vehicle_event"] = "vehicle_event"
    data: VehicleCommandReply


class ErrorEvent(BaseModel):
    """A browser's message that was refused, and why."""

    type: Literal["error"] = "error"
    detail: str


UIEvent = Annotated[ServicesEvent | DraftEvent | TranscriptEvent | SpeakingEvent | UploadEvent | PositionEvent
                    | VehicleEvent | ProgressEvent | VehicleCommandEvent | ErrorEvent, Field(discriminator="type")]
