"""Key expressions, namespaced by vessel so several vessels can share one router."""

from __future__ import annotations

import re

ROOT = "w2w"
_NAME = re.compile(r"^[A-Za-z0-9_.-]{1,64}$")


class BadKeyName(ValueError):
    """A vessel, service or stream name that cannot be part of a key expression."""


def check_name(value: str, what: str = "name") -> str:
    if not isinstance(value, str) or not _NAME.match(value):
        raise BadKeyName(f"{what} {value!r} must be 1–64 letters, digits, '.', '_' or '-'")
    return value


class Keys:
    """All keys of one vessel. Services build keys here and nowhere else."""

    def __init__(self, vessel: str) -> None:
        self.vessel = check_name(vessel, "vessel")
        self.base = f"{ROOT}/{self.vessel}"

    # publications
    def audio(self, stream: str = "*") -> str:
        return f"{self.base}/asr/audio/{stream}"

    def transcript(self, stream: str = "*") -> str:
        return f"{self.base}/asr/transcript/{stream}"

    @property
    def draft(self) -> str:
        return f"{self.base}/planner/draft/current"

    @property
    def draft_map(self) -> str:
        return f"{self.base}/planner/draft/map"

    @property
    def upload_status(self) -> str:
        return f"{self.base}/vehicle/upload/status"

    @property
    def vehicle_position(self) -> str:
        return f"{self.base}/vehicle/position"

    @property
    def vehicle_state(self) -> str:
        """The vehicle service's `VehicleState`, 2–5 times a second."""
        return f"{self.base}/vehicle/state"

    @property
    def mission_progress(self) -> str:
        return f"{self.base}/vehicle/progress"

    @property
    def vehicle_event(self) -> str:
        """Each start, pause and abort as it was answered, with its author (so the recording has it)."""
        return f"{self.base}/vehicle/event"

    @property
    def recording_gap(self) -> str:
        """The first record of a file begun after a recorder that did not stop cleanly."""
        return f"{self.base}/recorder/gap"

    def status(self, service: str = "*", name: str = "*") -> str:
        return f"{self.base}/status/{service}/{name}"

    @property
    def status_tree(self) -> str:
        """Every status key and below (what an access rule must allow for a ``status/*/*`` query)."""
        return f"{self.base}/status/**"

    # queries
    def translate(self, name: str = "*") -> str:
        return f"{self.base}/translate/{name}"

    @property
    def plan(self) -> str:
        return f"{self.base}/planner/plan"

    @property
    def approve(self) -> str:
        return f"{self.base}/planner/approve"

    @property
    def upload(self) -> str:
        return f"{self.base}/vehicle/upload/request"

    @property
    def vehicle_load(self) -> str:
        """The planner asks the vehicle service to load an approved mission onto the vehicle."""
        return f"{self.base}/vehicle/mission/load"

    @property
    def vehicle_command(self) -> str:
        """Start, pause or abort, a supervisor's, answered by the vehicle service."""
        return f"{self.base}/vehicle/command"

    @property
    def draft_query(self) -> str:
        return f"{self.base}/planner/draft/get"

    @property
    def undo(self) -> str:
        return f"{self.base}/planner/undo"

    @property
    def redo(self) -> str:
        return f"{self.base}/planner/redo"

    @property
    def history(self) -> str:
        return f"{self.base}/planner/history"

    @property
    def export(self) -> str:
        return f"{self.base}/planner/export/file"

    @property
    def export_formats(self) -> str:
        return f"{self.base}/planner/export/formats"

    @property
    def planner_queries(self) -> tuple[str, ...]:
        """Every query the planner answers (its ACL grants and the UI's are built from these)."""
        return (self.plan, self.approve, self.upload, self.draft_query, self.undo, self.redo, self.history,
                self.export, self.export_formats)

    def trace(self, query_key: str, part: str) -> str:
        """Where a served query and its reply are published, so the recorder sees them."""
        return f"{self.base}/trace/{query_key[len(self.base) + 1:]}/{part}"

    # liveliness
    def alive(self, service: str = "*", name: str = "*") -> str:
        return f"{self.base}/alive/{service}/{name}"

    @property
    def alive_tree(self) -> str:
        return f"{self.base}/alive/**"

    @staticmethod
    def parse_alive(key: str) -> tuple[str, str, str]:
        """(vessel, service, name) of a liveliness key."""
        parts = key.split("/")
        if len(parts) != 5 or parts[0] != ROOT or parts[2] != "alive":
            raise BadKeyName(f"not a liveliness key: {key}")
        return parts[1], parts[3], parts[4]


EVERYTHING = f"{ROOT}/**"
