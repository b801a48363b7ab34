"""A MAVLink vehicle for the tests: ArduSub's mission protocol as the vehicle side sees it.

Faithful where an uploader can go wrong: it may ask with the old MISSION_REQUEST, replaces item
0 with its home position, stores what it receives with MAVLink's own rounding (int32 degrees
x 1e7, float32 parameters and altitude), and answers read-back requests. It injects the
failures QGroundControl's MockLink tests: no answer to the count, a wrong sequence, an error
ack, a dropped item (asked for again), a slow vehicle, and a corrupted store.
"""

from __future__ import annotations

import os
import struct
import threading
import time

os.environ.setdefault("MAVLINK20", "1")
from pymavlink import mavutil  # noqa: E402
from pymavlink.dialects.v20 import ardupilotmega as mav  # noqa: E402


def f32(x: float) -> float:
    return struct.unpack("<f", struct.pack("<f", x))[0]


class SimVehicle(threading.Thread):
    def __init__(self, port: int, failure: str | None = None, legacy_requests: bool = False,
                 home: tuple[float, float] = (38.8, -75.1), slow_s: float = 0.0) -> None:
        super().__init__(daemon=True)
        self.port, self.failure, self.legacy, self.home, self.slow_s = port, failure, legacy_requests, home, slow_s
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
        last_beat = 0.0
        while not self._halt.is_set():
            now = time.monotonic()
            if now - last_beat > 0.5:
                try:
                    self.conn.mav.heartbeat_send(mav.MAV_TYPE_SUBMARINE, mav.MAV_AUTOPILOT_ARDUPILOTMEGA, 0, 0, 0)
                    self.conn.mav.global_position_int_send(0, int(self.home[0] * 1e7), int(self.home[1] * 1e7),
                                                           0, -2000, 0, 0, 0, 0)
                except OSError:
                    pass  # no GCS connected yet
                last_beat = now
            msg = self.conn.recv_match(blocking=True, timeout=0.05)
            if msg is not None:
                self.handle(msg)
        self.conn.close()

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
                self.stored = items
                self._reply(lambda m: m.mission_ack_send(255, 190, mav.MAV_MISSION_ACCEPTED, mav.MAV_MISSION_TYPE_MISSION))
        elif kind == "MISSION_REQUEST_LIST":
            self._reply(lambda m: m.mission_count_send(255, 190, len(self.stored), mav.MAV_MISSION_TYPE_MISSION))
        elif kind in ("MISSION_REQUEST_INT", "MISSION_REQUEST"):
            if 0 <= msg.seq < len(self.stored):
                c, fr, p1, p2, p3, p4, x, y, z = self.stored[msg.seq]
                self._reply(lambda m: m.mission_item_int_send(255, 190, msg.seq, fr, c, 0, 1, p1, p2, p3, p4, x, y, z,
                                                              mav.MAV_MISSION_TYPE_MISSION))
        elif kind == "MISSION_CLEAR_ALL":
            self.stored = [self._home_item()]
            self._reply(lambda m: m.mission_ack_send(255, 190, mav.MAV_MISSION_ACCEPTED, mav.MAV_MISSION_TYPE_MISSION))
        elif kind == "COMMAND_LONG" and msg.command == mav.MAV_CMD_MISSION_START:
            self._reply(lambda m: m.command_ack_send(mav.MAV_CMD_MISSION_START, mav.MAV_RESULT_ACCEPTED))
