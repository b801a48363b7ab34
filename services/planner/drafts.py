"""The mission draft of one vessel: versions, who changed what, approval. Plain state, no bus."""

from __future__ import annotations

import threading
import time

from shared.language import parse_mission
from shared.messages import ApproveReply, Draft

from .geofence import Geofence
from .pipeline import plan_and_check
from .profile import VehicleProfile


class DraftStore:
    """Every version is kept, so any operator can step back (undo by re-proposing an old one)."""

    def __init__(self, vessel: str, profile: VehicleProfile, geofence: Geofence | None = None) -> None:
        self.vessel = vessel
        self.profile = profile
        self.geofence = geofence
        self.versions: list[Draft] = []
        self._lock = threading.Lock()

    @property
    def current(self) -> Draft | None:
        return self.versions[-1] if self.versions else None

    def propose(self, tokens: str, author: str, text: str | None = None) -> Draft:
        """Plan the tokens and make them the current draft. Raises ParseError on bad tokens."""
        mission = parse_mission(tokens)
        plan = plan_and_check(mission, self.profile, self.geofence)
        with self._lock:
            draft = Draft(vessel=self.vessel, version=len(self.versions) + 1, tokens=plan.tokens, text=text,
                          author=author, changed_at_s=time.time(), plan=plan)
            self.versions.append(draft)
        return draft

    def get(self, version: int | None = None) -> Draft | None:
        if version is None:
            return self.current
        if 1 <= version <= len(self.versions):
            return self.versions[version - 1]
        return None

    def approve(self, version: int, author: str) -> tuple[ApproveReply, Draft | None]:
        """Approve the current version if it has no error. Returns the reply and, when approved,
        the updated draft to publish."""
        with self._lock:
            cur = self.current
            if cur is None:
                return ApproveReply(approved=False, version=version, error="there is no draft to approve"), None
            if version != cur.version:
                return ApproveReply(approved=False, version=version,
                                    error=f"version {version} is not the current draft (version {cur.version})"), None
            blocking = [c for c in cur.plan.checks if c.level == "error"] if cur.plan else []
            if blocking:
                return ApproveReply(approved=False, version=version, blocking=blocking,
                                    error=f"{len(blocking)} error check(s) block approval: {blocking[0].message}"), None
            approved = cur.model_copy(update={"approved": True, "approved_by": author, "changed_at_s": time.time()})
            self.versions[-1] = approved
        return ApproveReply(approved=True, version=version), approved
