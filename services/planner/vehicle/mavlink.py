"""ArduSub over MAVLink 2 (pymavlink): heartbeat, the mission protocol, verification.

Upload follows the MAVLink mission protocol: MISSION_COUNT, then answer each MISSION_REQUEST_INT
or older MISSION_REQUEST with MISSION_ITEM_INT, whatever order the vehicle asks in, until its
MISSION_ACK. A silent vehicle gets the last message again (up to 5 times: 1.5 s for the count
and the acknowledgement, 250 ms per item when reading back, doubling on each retry). Success is reported only after
the mission has been read back and matches item by item.
"""

from __future__ import annotations

import threading
import time

from pymavlink import mavutil
from pymavlink.dialects.v20 import ardupilotmega as mav

from ..mavlink2 import speak_mavlink2
from ..mission_items import MissionItem
from .base import Progress, UploadProgress, UploadResult, VehicleError, VehicleStatus
from .verify import compare_items

GCS_SYSTEM_ID = 255
GCS_COMPONENT_ID = mav.MAV_COMP_ID_MISSIONPLANNER
ACK_TIMEOUT_S = 1.5
ITEM_TIMEOUT_S = 0.25
RETRIES = 5
MISSION = mav.MAV_MISSION_TYPE_MISSION


def result_name(value: int) -> str:
    entry = mav.enums["MAV_MISSION_RESULT"].get(value)
    return entry.name if entry is not None else f"MAV_MISSION_RESULT {value}"


def mode_name(heartbeat) -> str:
    """A heartbeat's flight mode by name (ArduSub's MANUAL, AUTO, POSHOLD, SURFACE …)."""
    return mavutil.mode_string_v10(heartbeat)


def check_url(url: str) -> str:
    if not isinstance(url, str) or not url.startswith(("tcp:", "udp:", "udpin:", "udpout:", "tcpin:", "serial:", "/dev/")):
        raise VehicleError(f"{url!r} is not a vehicle address such as tcp:127.0.0.1:5760, udp:0.0.0.0:14550 "
                           f"or serial:/dev/ttyUSB0:57600")
    return url


class MAVLinkVehicle:
    def __init__(self, url: str, ack_timeout_s: float = ACK_TIMEOUT_S, item_timeout_s: float = ITEM_TIMEOUT_S,
                 retries: int = RETRIES) -> None:
        self.url = check_url(url)
        self.ack_timeout_s, self.item_timeout_s, self.retries = ack_timeout_s, item_timeout_s, retries
        self._conn = None
        self._send_lock = threading.Lock()
        self._stop = threading.Event()
        self._beat: threading.Thread | None = None
        self._status = VehicleStatus(connected=False)
        self.target_system = 1
        self.target_component = 1
        # every message from the link, as it arrives (the vehicle service's telemetry); on the
        # thread that reads the link
        self.on_message = None
        self.peer_closed = False  # a TCP vehicle closed the connection: a new one is needed

    # ---- link ---------------------------------------------------------------------------
    def connect(self, timeout_s: float = 10.0) -> VehicleStatus:
        url = self.url[len("serial:"):] if self.url.startswith("serial:") else self.url
        if url.startswith("/dev/") and ":" in url:
            device, baud = url.rsplit(":", 1)
            kwargs = {"baud": int(baud)}
            url = device
        else:
            kwargs = {}
        speak_mavlink2()
        try:
            self._conn = mavutil.mavlink_connection(url, source_system=GCS_SYSTEM_ID,
                                                    source_component=GCS_COMPONENT_ID, autoreconnect=False, **kwargs)
        except OSError as exc:
            raise VehicleError(f"cannot open {self.url}: {exc.strerror or exc}") from None
        if hasattr(self._conn, "handle_eof"):
            # pymavlink's TCP link prints and retries on end of file; a closed vehicle link is said
            # once and left to whoever owns the link to reopen
            self._conn.handle_eof = self._conn.handle_disconnect = self._closed_by_peer
        self._beat = threading.Thread(target=self._heartbeats, daemon=True, name="gcs-heartbeat")
        self._beat.start()
        hb = self._recv(["HEARTBEAT"], timeout_s, vehicle_only=True)
        if hb is None:
            self.close()
            raise VehicleError(f"no heartbeat from a vehicle on {self.url} within {timeout_s:g} s")
        self.target_system, self.target_component = hb.get_srcSystem(), hb.get_srcComponent()
        self._status = VehicleStatus(connected=True, system_id=self.target_system, vehicle_type=hb.type,
                                     armed=bool(hb.base_mode & mav.MAV_MODE_FLAG_SAFETY_ARMED),
                                     last_heartbeat_s=time.time())
        return self._status

    def _closed_by_peer(self) -> None:
        self.peer_closed = True

    def request_streams(self, rate_hz: int) -> None:
        """Ask the autopilot for its telemetry at ``rate_hz`` (ArduPilot's SRx streams)."""
        self._send(lambda m: m.request_data_stream_send(self.target_system, self.target_component,
                                                        mav.MAV_DATA_STREAM_ALL, rate_hz, 1))

    def poll(self, timeout_s: float) -> None:
        """Read the link for ``timeout_s``: every message goes to the status and ``on_message``."""
        self._recv([], timeout_s)

    def _heartbeats(self) -> None:
        # ArduSub's GCS failsafe disarms a vehicle that stops hearing us, so this runs throughout.
        while not self._stop.is_set():
            self._send(lambda m: m.heartbeat_send(mav.MAV_TYPE_GCS, mav.MAV_AUTOPILOT_INVALID, 0, 0, 0))
            self._stop.wait(1.0)

    def _send(self, fn) -> None:
        with self._send_lock:
            if self._conn is not None:
                try:
                    fn(self._conn.mav)
                except OSError as exc:
                    raise VehicleError(f"the link to {self.url} failed: {exc.strerror or exc}") from None

    def _recv(self, types: list[str], timeout_s: float, vehicle_only: bool = False):
        """The next message of one of ``types`` from the vehicle, or None at the deadline. Other
        traffic (position, status) is absorbed into the vehicle status on the way."""
        deadline = time.monotonic() + timeout_s
        while True:
            left = deadline - time.monotonic()
            if left <= 0 or self._conn is None or self.peer_closed:
                return None
            msg = self._conn.recv_match(blocking=True, timeout=min(left, 0.1))
            if msg is None:
                continue
            kind = msg.get_type()
            if kind == "BAD_DATA":
                continue
            if self.on_message is not None:
                self.on_message(msg)
            if kind == "HEARTBEAT" and msg.type != mav.MAV_TYPE_GCS:
                self._status.last_heartbeat_s = time.time()
            elif kind == "GLOBAL_POSITION_INT":
                self._status.lat, self._status.lon = msg.lat / 1e7, msg.lon / 1e7
                self._status.depth_m = -msg.relative_alt / 1000
            if kind in types:
                if vehicle_only and kind == "HEARTBEAT" and msg.type == mav.MAV_TYPE_GCS:
                    continue
                target = getattr(msg, "target_system", GCS_SYSTEM_ID)
                if target not in (0, GCS_SYSTEM_ID):
                    continue
                return msg

    def status(self) -> VehicleStatus:
        return self._status

    def close(self) -> None:
        self._stop.set()
        if self._beat is not None:
            self._beat.join(timeout=2)
        with self._send_lock:
            if self._conn is not None:
                self._conn.close()
                self._conn = None
        self._status.connected = False

    # ---- mission protocol -------------------------------------------------------------------
    def _send_item(self, seq: int, it: MissionItem) -> None:
        self._send(lambda m: m.mission_item_int_send(
            self.target_system, self.target_component, seq, it.frame, it.command, 0, 1,
            *it.params, int(round(it.lat * 1e7)), int(round(it.lon * 1e7)), it.alt, MISSION))

    def upload(self, items: list[MissionItem], progress: Progress | None = None) -> UploadResult:
        """Send the items (item 0 is home) and read them back. Never reports success unless the
        vehicle acknowledged them and holds them intact."""
        if self._conn is None:
            return UploadResult(False, "NO_VEHICLE", "not connected to a vehicle")
        count = len(items)
        send_count = lambda: self._send(lambda m: m.mission_count_send(self.target_system, self.target_component,
                                                                       count, MISSION))
        send_count()
        resend, last_sent = send_count, "MISSION_COUNT"
        tries, sent = 0, set()
        while True:
            msg = self._recv(["MISSION_REQUEST_INT", "MISSION_REQUEST", "MISSION_ACK"], self.ack_timeout_s)
            if msg is None:
                tries += 1
                if tries > self.retries:
                    return UploadResult(False, "TIMEOUT", f"no answer to {last_sent} after {self.retries} retries "
                                        f"({self.ack_timeout_s:g} s each)", len(sent))
                resend()
                continue
            if getattr(msg, "mission_type", MISSION) != MISSION:
                continue
            if msg.get_type() == "MISSION_ACK":
                if msg.type != mav.MAV_MISSION_ACCEPTED:
                    return UploadResult(False, result_name(msg.type),
                                        f"the vehicle refused the mission: {result_name(msg.type)}", len(sent))
                if len(sent) < count:
                    return UploadResult(False, "INCOMPLETE", f"the vehicle accepted after only {len(sent)} of "
                                        f"{count} items", len(sent))
                break
            seq = msg.seq
            if not 0 <= seq < count:
                self._send(lambda m: m.mission_ack_send(self.target_system, self.target_component,
                                                        mav.MAV_MISSION_INVALID_SEQUENCE, MISSION))
                return UploadResult(False, "BAD_SEQUENCE", f"the vehicle asked for item {seq}; the mission has "
                                    f"items 0..{count - 1}", len(sent))
            tries = 0
            self._send_item(seq, items[seq])
            sent.add(seq)
            resend = lambda seq=seq: self._send_item(seq, items[seq])
            last_sent = f"MISSION_ITEM_INT {seq}"
            if progress:
                progress(UploadProgress("uploading", len(sent), count))
        if progress:
            progress(UploadProgress("verifying", 0, count))
        try:
            stored = self.download(progress)
        except VehicleError as exc:
            return UploadResult(False, "VERIFY_FAILED", f"uploaded, but reading it back failed: {exc}", count)
        problems = compare_items(items, stored)
        if problems:
            return UploadResult(False, "MISMATCH", f"the vehicle holds a different mission: {problems[0]}", count,
                                problems)
        return UploadResult(True, result_name(mav.MAV_MISSION_ACCEPTED),
                            f"{count} items uploaded and verified", count)

    def _request_with_retries(self, send, types: list[str], timeout_s: float, what: str, match=None):
        """Send, wait, resend. Each wait doubles (up to 2 s), so a slow vehicle is not buried under
        duplicate requests that it then answers one by one, later and later."""
        for attempt in range(self.retries + 1):
            send()
            deadline = time.monotonic() + min(2.0, timeout_s * 2 ** attempt)
            while True:
                msg = self._recv(types, max(0.0, deadline - time.monotonic()))
                if msg is None:
                    break
                if match is None or match(msg):
                    return msg
        raise VehicleError(f"no answer to {what} after {self.retries} retries")

    def download(self, progress: Progress | None = None) -> list[MissionItem]:
        if self._conn is None:
            raise VehicleError("not connected to a vehicle")
        count_msg = self._request_with_retries(
            lambda: self._send(lambda m: m.mission_request_list_send(self.target_system, self.target_component,
                                                                     MISSION)),
            ["MISSION_COUNT"], self.ack_timeout_s, "MISSION_REQUEST_LIST")
        items = []
        for seq in range(count_msg.count):
            msg = self._request_with_retries(
                lambda seq=seq: self._send(lambda m: m.mission_request_int_send(
                    self.target_system, self.target_component, seq, MISSION)),
                ["MISSION_ITEM_INT", "MISSION_ITEM"], self.item_timeout_s, f"MISSION_REQUEST_INT {seq}",
                match=lambda msg, seq=seq: msg.seq == seq)
            scale = 1e7 if msg.get_type() == "MISSION_ITEM_INT" else 1.0
            items.append(MissionItem(msg.command, msg.frame, (msg.param1, msg.param2, msg.param3, msg.param4),
                                     msg.x / scale, msg.y / scale, msg.z))
            if progress:
                progress(UploadProgress("verifying", seq + 1, count_msg.count))
        self._send(lambda m: m.mission_ack_send(self.target_system, self.target_component, mav.MAV_MISSION_ACCEPTED,
                                                MISSION))
        return items

    def clear(self) -> None:
        ack = self._request_with_retries(
            lambda: self._send(lambda m: m.mission_clear_all_send(self.target_system, self.target_component, MISSION)),
            ["MISSION_ACK"], self.ack_timeout_s, "MISSION_CLEAR_ALL")
        if ack.type != mav.MAV_MISSION_ACCEPTED:
            raise VehicleError(f"the vehicle refused to clear its mission: {result_name(ack.type)}")

    def command(self, command: int, params: tuple[float, ...] = (), what: str = "") -> None:
        """COMMAND_LONG, resent until acknowledged; a refusal raises VehicleError naming the
        MAV_RESULT (the vehicle's STATUSTEXT, which says why, reaches ``on_message``)."""
        name = what or (mav.enums["MAV_CMD"][command].name if command in mav.enums["MAV_CMD"] else f"MAV_CMD {command}")
        p = (*params, 0, 0, 0, 0, 0, 0, 0)[:7]
        ack = self._request_with_retries(
            lambda: self._send(lambda m: m.command_long_send(self.target_system, self.target_component,
                                                             command, 0, *p)),
            ["COMMAND_ACK"], self.ack_timeout_s, name, match=lambda msg: msg.command == command)
        if ack.result != mav.MAV_RESULT_ACCEPTED:
            result = mav.enums["MAV_RESULT"][ack.result].name if ack.result in mav.enums["MAV_RESULT"] else ack.result
            raise VehicleError(f"the vehicle refused {name}: {result}")

    def start(self) -> None:
        self.command(mav.MAV_CMD_MISSION_START)

    def arm(self) -> None:
        self.command(mav.MAV_CMD_COMPONENT_ARM_DISARM, (1,))

    def set_mode(self, mode: str) -> None:
        """An ArduSub flight mode by name (AUTO, POSHOLD, SURFACE …)."""
        number = mavutil.mode_mapping_bynumber(mav.MAV_TYPE_SUBMARINE)
        by_name = {v: k for k, v in number.items()}
        if mode not in by_name:
            raise VehicleError(f"ArduSub has no mode {mode!r}; it has {', '.join(sorted(by_name))}")
        self.command(mav.MAV_CMD_DO_SET_MODE, (mav.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED, by_name[mode]),
                     what=f"MAV_CMD_DO_SET_MODE {mode}")
