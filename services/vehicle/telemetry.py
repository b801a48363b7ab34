"""What the vehicle's MAVLink messages say about it, kept in one plain record.

`absorb` reads one message into a `Telemetry` record (no link, no bus: a test feeds it messages);
`link_state` and `vehicle_state` turn the record into what the service publishes.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass, field

from services.planner.vehicle.mavlink import mode_name
from shared.messages import LinkState, VehicleState

LOST_AFTER_S = 3.0  # no heartbeat for this long: the link is lost (said at once)
RECONNECT_AFTER_S = 6.0  # still nothing: the link is reopened (a vehicle that restarted, a new TCP connection)
STALE_RANGE_S = 2.0  # a seabed range older than this is no longer known
QUALITY_WINDOW_S = 1.0
MAV_TYPE_GCS = 6
MAV_AUTOPILOT_INVALID = 8
MAV_MODE_FLAG_SAFETY_ARMED = 128
MAV_SENSOR_ROTATION_PITCH_270 = 25  # a rangefinder looking down
UINT16_MAX = 65535


@dataclass
class Telemetry:
    """The vehicle as last heard. Times are monotonic seconds."""

    system_id: int | None = None
    last_heartbeat_s: float | None = None
    armed: bool | None = None
    mode: str | None = None
    lat: float | None = None
    lon: float | None = None
    depth_m: float | None = None
    altitude_m: float | None = None
    altitude_at_s: float | None = None
    heading_deg: float | None = None
    speed_mps: float | None = None
    battery_pct: float | None = None
    battery_v: float | None = None
    mission_current: int | None = None
    mission_reached: int | None = None
    status_text: str | None = None
    status_text_at_s: float | None = None
    received: int = 0  # packets from the vehicle
    missed: int = 0  # packets it sent that never arrived (gaps in MAVLink sequence numbers)
    _last_seq: dict[tuple[int, int], int] = field(default_factory=dict)


def _count(t: Telemetry, msg) -> None:
    """Count the packet, and those missing before it: MAVLink numbers each sender's packets 0–255."""
    src = (msg.get_srcSystem(), msg.get_srcComponent())
    seq = msg.get_seq()
    last = t._last_seq.get(src)
    if last is not None:
        t.missed += (seq - last - 1) % 256
    t._last_seq[src] = seq
    t.received += 1


def absorb(t: Telemetry, msg, now_s: float) -> None:
    """Update ``t`` from one message. Only the vehicle's own system counts: the first autopilot
    heartbeat names it; our own and other ground stations' traffic is ignored."""
    kind = msg.get_type()
    if kind == "BAD_DATA":
        return
    if kind == "HEARTBEAT":
        if msg.type == MAV_TYPE_GCS or msg.autopilot == MAV_AUTOPILOT_INVALID:
            return
        if t.system_id is None:
            t.system_id = msg.get_srcSystem()
    if t.system_id is None or msg.get_srcSystem() != t.system_id:
        return
    _count(t, msg)
    if kind == "HEARTBEAT":
        t.last_heartbeat_s = now_s
        t.armed = bool(msg.base_mode & MAV_MODE_FLAG_SAFETY_ARMED)
        t.mode = mode_name(msg)
    elif kind == "GLOBAL_POSITION_INT":
        t.lat, t.lon = msg.lat / 1e7, msg.lon / 1e7
        t.depth_m = max(0.0, -msg.relative_alt / 1000)
        if msg.hdg != UINT16_MAX:
            t.heading_deg = (msg.hdg / 100) % 360
        t.speed_mps = math.hypot(msg.vx, msg.vy) / 100
    elif kind == "VFR_HUD":
        t.heading_deg = float(msg.heading % 360)
        t.speed_mps = max(0.0, float(msg.groundspeed))
    elif kind == "SYS_STATUS":
        t.battery_pct = float(msg.battery_remaining) if 0 <= msg.battery_remaining <= 100 else None
        t.battery_v = msg.voltage_battery / 1000 if msg.voltage_battery != UINT16_MAX else None
    elif kind == "DISTANCE_SENSOR" and msg.orientation == MAV_SENSOR_ROTATION_PITCH_270:
        # at or beyond the sensor's limits the reading says only "out of range"
        in_range = msg.min_distance < msg.current_distance < msg.max_distance
        t.altitude_m = msg.current_distance / 100 if in_range else None
        t.altitude_at_s = now_s
    elif kind == "RANGEFINDER":
        t.altitude_m, t.altitude_at_s = float(msg.distance), now_s
    elif kind == "MISSION_CURRENT":
        t.mission_current = msg.seq
    elif kind == "MISSION_ITEM_REACHED":
        t.mission_reached = msg.seq
    elif kind == "STATUSTEXT":
        t.status_text, t.status_text_at_s = msg.text.rstrip("\0").strip(), now_s


def link_state(t: Telemetry, now_s: float, configured: bool, open_: bool) -> LinkState:
    if not configured:
        return "none"
    if not open_ or t.last_heartbeat_s is None:
        return "connecting"
    return "lost" if now_s - t.last_heartbeat_s > LOST_AFTER_S else "ok"


class LinkQuality:
    """The share of the vehicle's packets that arrived over the last second, from the counts."""

    def __init__(self, window_s: float = QUALITY_WINDOW_S) -> None:
        self.window_s = window_s
        self._seen: deque[tuple[float, int, int]] = deque()

    def update(self, t: Telemetry, now_s: float) -> float | None:
        self._seen.append((now_s, t.received, t.missed))
        while len(self._seen) > 2 and now_s - self._seen[1][0] >= self.window_s:
            self._seen.popleft()
        _, received0, missed0 = self._seen[0]
        got, lost = t.received - received0, t.missed - missed0
        return got / (got + lost) if got + lost > 0 else None


def vehicle_state(t: Telemetry, now_s: float, url: str, link: LinkState, detail: str,
                  quality: float | None) -> VehicleState:
    altitude = t.altitude_m if t.altitude_at_s is not None and now_s - t.altitude_at_s <= STALE_RANGE_S else None
    age = now_s - t.last_heartbeat_s if t.last_heartbeat_s is not None else None
    return VehicleState(url=url, link=link, link_detail=detail, heartbeat_age_s=age,
                        link_quality=0.0 if link == "lost" else quality, system_id=t.system_id, lat=t.lat,
                        lon=t.lon, depth_m=t.depth_m, altitude_m=altitude, heading_deg=t.heading_deg,
                        speed_mps=t.speed_mps, armed=t.armed, mode=t.mode, battery_pct=t.battery_pct,
                        battery_v=t.battery_v, status_text=t.status_text)
