"""What any vehicle link offers, and the results it reports."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable, Protocol

from shared.language import W2WError

from ..mission_items import MissionItem


class VehicleError(W2WError):
    """The vehicle could not be reached or refused a request; the message says which and why."""


@dataclass(frozen=True)
class UploadProgress:
    stage: str  # "uploading" | "verifying"
    done: int
    total: int


@dataclass
class UploadResult:
    ok: bool
    result: str  # a MAV_MISSION_RESULT name, or TIMEOUT / BAD_SEQUENCE / MISMATCH / NO_VEHICLE
    message: str
    items: int = 0
    mismatches: list[str] = field(default_factory=list)


@dataclass
class VehicleStatus:
    connected: bool
    system_id: int | None = None
    vehicle_type: int | None = None
    armed: bool | None = None
    lat: float | None = None
    lon: float | None = None
    depth_m: float | None = None
    last_heartbeat_s: float | None = None


Progress = Callable[[UploadProgress], None]


class Vehicle(Protocol):
    def connect(self, timeout_s: float = 10.0) -> VehicleStatus: ...

    def upload(self, items: list[MissionItem], progress: Progress | None = None) -> UploadResult: ...

    def download(self) -> list[MissionItem]: ...

    def clear(self) -> None: ...

    def start(self) -> None: ...

    def status(self) -> VehicleStatus: ...

    def close(self) -> None: ...
