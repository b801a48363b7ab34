"""Mission progress from the items the vehicle was loaded with and what it reports flying:
the item in progress, the W2W command it belongs to, the distance left and the time to the end
at the planned speeds. Plain functions over plain records."""

from __future__ import annotations

import math
from dataclasses import dataclass

from pyproj import Geod

from shared.language import DEFAULT_SPEED_MPS
from shared.messages import MissionItemSpec, MissionLoad, MissionProgress

from .telemetry import Telemetry

GEOD = Geod(ellps="WGS84")
NAV_WAYPOINT = 16
NAV_LOITER_TURNS = 18
DO_CHANGE_SPEED = 178
NAV_COMMANDS = (NAV_WAYPOINT, NAV_LOITER_TURNS)
Phase = str  # "loaded" | "running" | "paused" | "aborted": what this service last told the vehicle


@dataclass(frozen=True)
class Leg:
    """Reaching one navigation item (from the one before it) and flying it."""

    seq: int
    lat: float
    lon: float
    length_m: float  # from the previous navigation item, plus a loiter's circles
    extra_m: float  # the loiter's circles alone (0 for a waypoint)
    speed_mps: float
    radius_m: float = 0.0  # a loiter's


@dataclass(frozen=True)
class LoadedMission:
    version: int
    author: str
    items: tuple[MissionItemSpec, ...]  # as sent: item 0 is home
    commands: tuple[str, ...]
    legs: tuple[Leg, ...]

    @classmethod
    def of(cls, load: MissionLoad) -> "LoadedMission":
        return cls(load.version, load.author, tuple(load.items), tuple(load.commands), tuple(legs_of(load.items)))

    @property
    def last_seq(self) -> int:
        return self.legs[-1].seq if self.legs else len(self.items) - 1


def _distance_m(lat1: float, lon1: float, lat2: float, lon2: float) -> float:
    return GEOD.inv(lon1, lat1, lon2, lat2)[2]


def legs_of(items) -> list[Leg]:
    """The navigation items after home, each with the path to it and the speed it is flown at
    (the last DO_CHANGE_SPEED before it)."""
    legs: list[Leg] = []
    speed = DEFAULT_SPEED_MPS
    prev = (items[0].lat, items[0].lon)
    for seq, it in enumerate(items):
        if seq == 0:
            continue
        if it.command == DO_CHANGE_SPEED and it.params[1] > 0:
            speed = it.params[1]
        if it.command not in NAV_COMMANDS:
            continue
        if it.command == NAV_LOITER_TURNS:
            radius = abs(it.params[2])
            extra = 2 * math.pi * radius * max(it.params[0], 0)
            approach = _approach_m(*prev, it.lat, it.lon, radius)
            # whole turns end where they began: the point of the circle nearest the way in
            az = GEOD.inv(it.lon, it.lat, prev[1], prev[0])[0]
            lon, lat, _ = GEOD.fwd(it.lon, it.lat, az, radius)
            legs.append(Leg(seq, it.lat, it.lon, approach + extra, extra, speed, radius))
            prev = (lat, lon)
        else:
            legs.append(Leg(seq, it.lat, it.lon, _distance_m(*prev, it.lat, it.lon), 0.0, speed))
            prev = (it.lat, it.lon)
    return legs


def _approach_m(lat: float, lon: float, centre_lat: float, centre_lon: float, radius_m: float) -> float:
    """From a point to a circle it is to fly around (ArduPilot joins the circle, not its centre)."""
    return abs(_distance_m(lat, lon, centre_lat, centre_lon) - radius_m)


def remaining(mission: LoadedMission, current_seq: int, lat: float | None, lon: float | None) -> tuple[float, float]:
    """(metres, seconds) left from the vehicle's position while it flies ``current_seq``. A loiter
    in progress counts its circles in full (the vehicle does not report how many it has flown)."""
    ahead = [leg for leg in mission.legs if leg.seq >= current_seq]
    if not ahead:
        return 0.0, 0.0
    first, rest = ahead[0], ahead[1:]
    if lat is not None and lon is not None:
        to_first = _approach_m(lat, lon, first.lat, first.lon, first.radius_m) + first.extra_m
    else:
        to_first = first.length_m
    dist = to_first + sum(leg.length_m for leg in rest)
    eta = to_first / first.speed_mps + sum(leg.length_m / leg.speed_mps for leg in rest)
    return dist, eta


def mission_state(mission: LoadedMission | None, t: Telemetry, phase: Phase | None) -> str:
    if mission is None:
        return "none"
    if t.mission_reached is not None and t.mission_reached >= mission.last_seq:
        return "done"
    if phase == "aborted":
        return "aborted"
    if t.armed and t.mode == "AUTO":
        return "running"
    if phase in ("running", "paused"):
        return "paused"  # started, and now out of AUTO: holding, or taken over by a pilot
    return "loaded"


def mission_progress(mission: LoadedMission | None, t: Telemetry, phase: Phase | None) -> MissionProgress:
    state = mission_state(mission, t, phase)
    if mission is None:
        return MissionProgress(state=state, mission_item=t.mission_current, reached=t.mission_reached)
    current = t.mission_current
    if state == "done":
        current = mission.last_seq
    command = mission.items[current].w2w_command if current is not None and 0 <= current < len(mission.items) else None
    dist = eta = None
    if state == "done":
        dist = eta = 0.0
    elif current is not None and current >= 1:
        dist, eta = remaining(mission, current, t.lat, t.lon)
    elif state == "loaded":
        dist, eta = remaining(mission, 1, None, None)
    return MissionProgress(version=mission.version, state=state, mission_item=current, item_count=len(mission.items),
                           reached=t.mission_reached, command=command,
                           command_text=mission.commands[command] if command is not None and
                           command < len(mission.commands) else None,
                           distance_to_go_m=dist, eta_s=eta)
