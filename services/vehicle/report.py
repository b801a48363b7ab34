"""The vehicle in one line of text (``w2w vehicle status``): link, position, attitude, mode and
battery, then the mission's progress."""

from __future__ import annotations

import time

from shared.messages import MissionProgress, VehicleState


def _num(x: float | None, digits: int, unit: str) -> str:
    return "—" if x is None else f"{x:.{digits}f}{unit}"


def duration(s: float | None) -> str:
    if s is None:
        return "—"
    h, m, sec = int(s // 3600), int(s % 3600 // 60), round(s % 60)
    return f"{h} h {m} min" if h else f"{m} min {sec} s" if m else f"{sec} s"


def status_line(state: VehicleState | None, progress: MissionProgress | None, now_s: float | None = None) -> str:
    when = time.strftime("%H:%M:%S", time.localtime(time.time() if now_s is None else now_s))
    if state is None:
        return f"{when} nothing heard from a vehicle yet"
    quality = f" {state.link_quality * 100:.0f} %" if state.link_quality is not None and state.link == "ok" else ""
    parts = [f"{when} link {state.link}{quality}" + (f" ({state.link_detail})" if state.link != "ok" else "")]
    if state.lat is not None and state.lon is not None:
        parts.append(f"{state.lat:.5f}, {state.lon:.5f}")
    parts += [f"depth {_num(state.depth_m, 1, ' m')}", f"altitude {_num(state.altitude_m, 1, ' m')}",
              f"heading {_num(state.heading_deg, 0, '°')}", _num(state.speed_mps, 1, " m/s")]
    if state.mode:
        parts.append(state.mode + (" armed" if state.armed else " disarmed"))
    if state.battery_pct is not None:
        parts.append(f"battery {state.battery_pct:.0f} %")
    if progress is not None and progress.version is not None:
        p = progress
        item = f" item {p.mission_item}/{p.item_count - 1}" if p.mission_item is not None else ""
        command = f" command {p.command + 1} {p.command_text}" if p.command is not None else ""
        parts.append(f"v{p.version} {p.state}{item}{command}, {_num(p.distance_to_go_m, 0, ' m')} to go, "
                     f"ETA {duration(p.eta_s)}")
    return " · ".join(parts)
