"""A MAVLink vehicle for the tests: ArduSub's mission protocol as the vehicle side sees it, and
a vehicle that flies what it was loaded with.

Faithful where an uploader can go wrong: it may ask with the old MISSION_REQUEST, replaces item
0 with its home position, stores what it receives with MAVLink's own rounding (int32 degrees
x 1e7, float32 parameters and altitude), and answers read-back requests. It injects the
failures QGroundControl's MockLink tests: no answer to the count, a wrong sequence, an error
ack, a dropped item (asked for again), a slow vehicle, and a corrupted store.

It flies as ArduSub does, ``time_scale`` times faster than real time: armed and in AUTO it goes
from item to item at the speed of the last DO_CHANGE_SPEED (1 m/s before any), along the
geodesic, its depth changing evenly along the leg; LOITER_TURNS circles the centre at the item's
radius (positive clockwise) for its turns; it says MISSION_CURRENT and MISSION_ITEM_REACHED.
POSHOLD holds, SURFACE rises at 0.5 m/s. Telemetry at 5 Hz (GLOBAL_POSITION_INT, VFR_HUD,
MISSION_CURRENT, a downward DISTANCE_SENSOR over a flat seabed), heartbeat and SYS_STATUS at 1 Hz.
Commands are refused as ArduSub refuses them: arming with a pre-arm failure (a STATUSTEXT says
which), MISSION_START while disarmed, AUTO without a mission. ``silence(s)`` stops it talking
(a radio fade); ``drop()`` closes the TCP connection (it then accepts a new one).
"""

from __future__ import annotations

import contextlib
import os
import struct
import threading
import time

os.environ.setdefault("MAVLINK20", "1")
import math  # noqa: E402

from pymavlink import mavutil  # noqa: E402
from pymavlink.dialects.v20 import ardupilotmega as mav  # noqa: E402
from pyproj import Geod  # noqa: E402

GEOD = Geod(ellps="WGS84")
MODES = {name: number for number, name in mavutil.mode_mapping_bynumber(mav.MAV_TYPE_SUBMARINE).items()}
SURFACE_RATE_MPS = 0.5


def f32(x: float) -> float:
    return struct.unpack("<f", struct.pack("<f", x))[0]


class SimVehicle(threading.Thread):
    def __init__(self, port: int, failure: str | None = None, legacy_requests: bool = False,
                 home: tuple[float, float] = (38.8, -75.1), slow_s: float = 0.0, time_scale: float = 1.0,
                 prearm_failure: str | None = None, seabed_depth_m: float = 60.0) -> None:
        super().__init__(daemon=True)
        self.port, self.failure, self.legacy, self.home, self.slow_s = port, failure, legacy_requests, home, slow_s
        self.time_scale, self.prearm_failure, self.seabed_depth_m = time_scale, prearm_failure, seabed_depth_m
        # what it is doing
        self.armed, self.mode = False, "MANUAL"
        self.lat, self.lon, self.depth_m, self.heading_deg, self.speed_mps = home[0], home[1], 2.0, 0.0, 0.0
        self.cruise_mps = 1.0  # ArduSub's waypoint speed until a DO_CHANGE_SPEED says otherwise
        self.current = 0  # MISSION_CURRENT
        self.reached: list[int] = []  # every MISSION_ITEM_REACHED said
        self.loiter_done_rad: float | None = None
        self.loiter_from_deg = 0.0
        self.commands_seen: list[tuple[int, tuple]] = []
        self._silent_until = 0.0
        self._drop = threading.Event()
        self.stored: list[tuple] = [self._home_item()]
        self.incoming: dict[int, tuple] = {}
        self.expected = 0
        self.requests_seen: list[int] = []
        self.dropped_once = False
        self.heartbeats_from_gcs = 0
        self._halt = threading.Event()
        self.ready = threading.Event()

    def _home_item(self) -> tuple:
        return (mav.MAV_CMD_NAV_WAYPOINT, mav.MAV_FRAME_GLOBAL, 0.0, 0.0, 0.0, 0.0,
                int(self.home[0] * 1e7), int(self.home[1] * 1e7), 0.0)

    def stop(self) -> None:
        self._halt.set()

    def silence(self, seconds: float) -> None:
        """Say nothing and hear nothing for that long (it flies on)."""
        self._silent_until = time.monotonic() + seconds

    def drop(self) -> None:
        """Close the ground station's TCP connection, as a vehicle that reboots does."""
        self._drop.set()

    def _reply(self, fn) -> None:
        if self.slow_s:
            time.sleep(self.slow_s)  # the point of this mode: a vehicle that answers late
        fn(self.conn.mav)

    def _request(self, seq: int) -> None:
        self.requests_seen.append(seq)
        if self.legacy:
            self._reply(lambda m: m.mission_request_send(255, 190, seq, mav.MAV_MISSION_TYPE_MISSION))
        else:
            self._reply(lambda m: m.mission_request_int_send(255, 190, seq, mav.MAV_MISSION_TYPE_MISSION))

    def run(self) -> None:
        self.conn = mavutil.mavlink_connection(f"tcpin:127.0.0.1:{self.port}", source_system=1, source_component=1)
        self.ready.set()
        last_beat = last_fast = 0.0
        last_step = time.monotonic()
        while not self._halt.is_set():
            now = time.monotonic()
            self._fly((now - last_step) * self.time_scale)
            last_step = now
            if self._drop.is_set():
                self._drop.clear()
                if self.conn.port is not None:
                    self.conn.port.close()
                    self.conn.port, self.conn.fd = None, self.conn.listen.fileno()
            talking = now >= self._silent_until
            try:
                if talking and now - last_beat >= 1.0:
                    self._slow_telemetry()
                    last_beat = now
                if talking and now - last_fast >= 0.2:
                    self._fast_telemetry()
                    last_fast = now
            except OSError:
                pass  # no GCS connected yet
            msg = self.conn.recv_match(blocking=True, timeout=0.05)
            if msg is not None and talking:
                self.handle(msg)
        self.conn.close()

    # -- telemetry ---------------------------------------------------------------------------
    def _slow_telemetry(self) -> None:
        m = self.conn.mav
        base = mav.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED | (mav.MAV_MODE_FLAG_SAFETY_ARMED if self.armed else 0)
        m.heartbeat_send(mav.MAV_TYPE_SUBMARINE, mav.MAV_AUTOPILOT_ARDUPILOTMEGA, base, MODES[self.mode],
                         mav.MAV_STATE_ACTIVE if self.armed else mav.MAV_STATE_STANDBY)
        m.sys_status_send(0, 0, 0, 0, 15800, 250, 87, 0, 0, 0, 0, 0, 0)

    def _fast_telemetry(self) -> None:
        m = self.conn.mav
        az = math.radians(self.heading_deg)
        m.global_position_int_send(0, int(round(self.lat * 1e7)), int(round(self.lon * 1e7)),
                                   int(-self.depth_m * 1000), int(-self.depth_m * 1000),
                                   int(self.speed_mps * math.cos(az) * 100), int(self.speed_mps * math.sin(az) * 100),
                                   0, int(self.heading_deg * 100) % 36000)
        m.vfr_hud_send(0, self.speed_mps, int(self.heading_deg) % 360, 0, -self.depth_m, 0)
        m.mission_current_send(self.current)
        range_cm = int((self.seabed_depth_m - self.depth_m) * 100)
        m.distance_sensor_send(0, 20, 10000, range_cm, mav.MAV_DISTANCE_SENSOR_ULTRASOUND, 0,
                               mav.MAV_SENSOR_ROTATION_PITCH_270, 0)

    # -- flying --------------------------------------------------------------------------------
    def _target_depth(self, item: tuple) -> float:
        frame, z = item[1], item[8]
        if frame in (mav.MAV_FRAME_GLOBAL_TERRAIN_ALT, mav.MAV_FRAME_GLOBAL_TERRAIN_ALT_INT):
            return max(0.0, self.seabed_depth_m - z)
        return max(0.0, -z)

    def _reach(self) -> None:
        self.reached.append(self.current)
        if time.monotonic() >= self._silent_until:
            try:
                self.conn.mav.mission_item_reached_send(self.current)
            except OSError:
                pass
        self.current += 1
        self.loiter_done_rad = None

    def _fly(self, dt: float) -> None:
        if self.mode == "SURFACE":
            self.depth_m = max(0.0, self.depth_m - SURFACE_RATE_MPS * dt)
            self.speed_mps = 0.0
            return
        if not (self.armed and self.mode == "AUTO") or self.current >= len(self.stored):
            self.speed_mps = 0.0
            return
        while dt > 1e-9 and self.current < len(self.stored):
            item = self.stored[self.current]
            command = item[0]
            if command == mav.MAV_CMD_DO_CHANGE_SPEED:
                self.cruise_mps = item[3] if item[3] > 0 else self.cruise_mps
                self.current += 1
                continue
            speed = self.cruise_mps
            self.speed_mps = speed
            lat, lon = item[6] / 1e7, item[7] / 1e7
            if command == mav.MAV_CMD_NAV_WAYPOINT:
                az, _, dist = GEOD.inv(self.lon, self.lat, lon, lat)
                step = speed * dt
                target_depth = self._target_depth(item)
                if step >= dist:
                    self.lat, self.lon, self.depth_m = lat, lon, target_depth
                    dt -= dist / speed
                    self._reach()
                else:
                    self.lon, self.lat, _ = GEOD.fwd(self.lon, self.lat, az, step)
                    self.depth_m += (target_depth - self.depth_m) * step / dist
                    self.heading_deg = az % 360
                    dt = 0
            elif command == mav.MAV_CMD_NAV_LOITER_TURNS:
                radius, turns = abs(item[4]), item[2]
                sign = 1 if item[4] >= 0 else -1  # positive: clockwise, bearing growing
                if self.loiter_done_rad is None:
                    self.loiter_done_rad = 0.0
                    self.loiter_from_deg = GEOD.inv(lon, lat, self.lon, self.lat)[0]
                total = 2 * math.pi * turns
                step = speed * dt / radius
                if self.loiter_done_rad + step >= total:
                    dt -= (total - self.loiter_done_rad) * radius / speed
                    self.loiter_done_rad = total
                else:
                    self.loiter_done_rad += step
                    dt = 0
                bearing = self.loiter_from_deg + sign * math.degrees(self.loiter_done_rad)
                self.lon, self.lat, _ = GEOD.fwd(lon, lat, bearing, radius)
                self.heading_deg = (bearing + sign * 90) % 360
                if self.loiter_done_rad >= total:
                    self._reach()
            else:
                self.current += 1  # nothing this vehicle does: on to the next
        if self.current >= len(self.stored):
            self.speed_mps = 0.0

    def _ack(self, command: int, result: int, text: str | None = None) -> None:
        if text:
            self._reply(lambda m: m.statustext_send(mav.MAV_SEVERITY_CRITICAL, text.encode()))
        self._reply(lambda m: m.command_ack_send(command, result))

    def _command(self, msg) -> None:
        c = msg.command
        self.commands_seen.append((c, (msg.param1, msg.param2)))
        if c == mav.MAV_CMD_COMPONENT_ARM_DISARM:
            if msg.param1 == 1 and self.prearm_failure:
                self._ack(c, mav.MAV_RESULT_FAILED, f"PreArm: {self.prearm_failure}")
                return
            self.armed = msg.param1 == 1
            self._ack(c, mav.MAV_RESULT_ACCEPTED)
        elif c == mav.MAV_CMD_DO_SET_MODE:
            number = int(msg.param2)
            name = mavutil.mode_mapping_bynumber(mav.MAV_TYPE_SUBMARINE).get(number)
            if name is None:
                self._ack(c, mav.MAV_RESULT_UNSUPPORTED)
            elif name == "AUTO" and len(self.stored) < 2:
                self._ack(c, mav.MAV_RESULT_FAILED, "Flight mode change failed")  # ModeAuto::init needs a mission
            else:
                self._set_mode(name)
                self._ack(c, mav.MAV_RESULT_ACCEPTED)
        elif c == mav.MAV_CMD_MISSION_START:
            if not self.armed:  # ArduSub starts a mission only when armed
                self._ack(c, mav.MAV_RESULT_FAILED)
                return
            self._set_mode("AUTO")
            self._ack(c, mav.MAV_RESULT_ACCEPTED)
        else:
            self._ack(c, mav.MAV_RESULT_UNSUPPORTED)

    def _set_mode(self, name: str) -> None:
        self.mode = name
        if name == "AUTO" and self.current == 0:
            self.current = 1  # item 0 is home: a mission starts at 1, and resumes where it was

    def handle(self, msg) -> None:
        kind = msg.get_type()
        if kind == "HEARTBEAT":
            self.heartbeats_from_gcs += 1
        elif kind == "MISSION_COUNT":
            if self.failure == "no_count_reply":
                return
            self.count, self.expected, self.incoming = msg.count, 0, {}
            if self.failure == "wrong_sequence":
                self._request(msg.count + 2)
                return
            self._request(0)
        elif kind in ("MISSION_ITEM_INT", "MISSION_ITEM"):
            if msg.seq != self.expected:
                return  # a duplicate or stray item: ask again for the one we need
            if self.failure == "drop_item" and msg.seq == 2 and not self.dropped_once:
                self.dropped_once = True
                self._request(2)  # it "got lost": ask for it again
                return
            scale = 1 if kind == "MISSION_ITEM_INT" else 1e7
            z = f32(msg.z) + (0.5 if self.failure == "corrupt_store" and msg.seq == 3 else 0.0)
            self.incoming[msg.seq] = (msg.command, msg.frame, f32(msg.param1), f32(msg.param2), f32(msg.param3),
                                      f32(msg.param4), int(round(msg.x * scale)), int(round(msg.y * scale)), z)
            self.expected += 1
            if self.expected < self.count:
                self._request(self.expected)
            elif self.failure == "error_ack":
                self._reply(lambda m: m.mission_ack_send(255, 190, mav.MAV_MISSION_NO_SPACE, mav.MAV_MISSION_TYPE_MISSION))
            else:
                items = [self.incoming[i] for i in range(self.count)]
                items[0] = self._home_item()  # ArduPilot keeps its own home as item 0
                self.stored, self.current, self.reached = items, 0, []
                self._reply(lambda m: m.mission_ack_send(255, 190, mav.MAV_MISSION_ACCEPTED, mav.MAV_MISSION_TYPE_MISSION))
        elif kind == "MISSION_REQUEST_LIST":
            self._reply(lambda m: m.mission_count_send(255, 190, len(self.stored), mav.MAV_MISSION_TYPE_MISSION))
        elif kind in ("MISSION_REQUEST_INT", "MISSION_REQUEST"):
            if 0 <= msg.seq < len(self.stored):
                c, fr, p1, p2, p3, p4, x, y, z = self.stored[msg.seq]
                self._reply(lambda m: m.mission_item_int_send(255, 190, msg.seq, fr, c, 0, 1, p1, p2, p3, p4, x, y, z,
                                                              mav.MAV_MISSION_TYPE_MISSION))
        elif kind == "MISSION_CLEAR_ALL":
            self.stored, self.current = [self._home_item()], 0
            self._reply(lambda m: m.mission_ack_send(255, 190, mav.MAV_MISSION_ACCEPTED, mav.MAV_MISSION_TYPE_MISSION))
        elif kind == "COMMAND_LONG":
            self._command(msg)


@contextlib.contextmanager
def simulated_vehicle(**opts):
    """A simulator on a free local port, started and listening; yields it and its MAVLink URL
    (``W2W_VEHICLE_URL``), and stops it afterwards."""
    from tests.stack import free_port

    port = free_port()
    sim = SimVehicle(port, **opts)
    sim.start()
    sim.ready.wait(5)
    try:
        yield sim, f"tcp:127.0.0.1:{port}"
    finally:
        sim.stop()
        sim.join(5)
