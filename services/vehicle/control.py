"""Start, pause and abort: when each is refused (and why, in words), and what the vehicle is
told for each. Plain functions: the link runs the steps."""

from __future__ import annotations

from typing import Literal

from shared.messages import LinkState, VehicleCommand

from .progress import LoadedMission, mission_state
from .telemetry import Telemetry

AbortAction = Literal["surface", "hold"]
HOLD_MODE = "POSHOLD"  # ArduSub: hold position and depth
ABORT_MODES = {"surface": "SURFACE", "hold": HOLD_MODE}
# what this service tells the vehicle: ("arm",) or ("mode", NAME)
Step = tuple[str, ...]


def refusal(cmd: VehicleCommand, mission: LoadedMission | None, t: Telemetry, link: LinkState, detail: str,
            phase: str | None) -> str | None:
    """Why ``cmd`` must not be sent to the vehicle now, or None."""
    if link != "ok":
        return {"none": "no vehicle is configured (set W2W_VEHICLE_URL)",
                "connecting": f"the vehicle link is not up yet ({detail})",
                "lost": f"the link to the vehicle is lost ({detail})"}[link]
    if mission is None:
        # Holding and aborting stay possible for a mission this service did not load (it was
        # restarted, or someone else uploaded): they make the vehicle safer, whatever it flies.
        if cmd.action == "start":
            return "no mission has been loaded onto the vehicle through this service: upload one first"
    elif cmd.version != mission.version:
        return (f"version {cmd.version} is not the mission on the vehicle (version {mission.version} is): "
                "check the mission and confirm again")
    state = mission_state(mission, t, phase)
    if cmd.action == "start":
        if state == "running":
            return f"the mission is already running (item {t.mission_current})"
        if state == "done":
            return "the mission has been flown to its end: upload it again to fly it again"
    elif cmd.action == "pause":
        if not t.armed:
            return "the vehicle is not armed: there is nothing to pause"
        if t.mode != "AUTO":
            return f"the vehicle is in {t.mode} mode, not running a mission (AUTO): there is nothing to pause"
    return None


def steps(cmd: VehicleCommand, t: Telemetry, abort: AbortAction) -> list[Step]:
    """Start: arm (unless armed) and AUTO, which starts the mission or resumes it where it was
    paused. Pause: hold position. Abort: what the vehicle profile says, surface or hold."""
    if cmd.action == "start":
        return ([] if t.armed else [("arm",)]) + [("mode", "AUTO")]
    if cmd.action == "pause":
        return [("mode", HOLD_MODE)]
    return [("mode", ABORT_MODES[abort])]


DONE = {"start": "started: armed, AUTO", "pause": f"paused: holding position ({HOLD_MODE})"}


def done_message(cmd: VehicleCommand, abort: AbortAction, known: bool = True) -> str:
    """What was done; ``known``: the mission on the vehicle is one this service loaded."""
    if cmd.action == "abort":
        done = f"aborted: {'surfacing' if abort == 'surface' else 'holding position'} ({ABORT_MODES[abort]})"
    else:
        done = DONE[cmd.action] + (f" (version {cmd.version})" if known else "")
    return done if known else f"{done}; the mission on the vehicle was not loaded through this service"


PHASE_AFTER = {"start": "running", "pause": "paused", "abort": "aborted"}
