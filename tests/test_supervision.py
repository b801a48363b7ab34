"""Supervision as plain functions (no processes, no bus): the restart delay and limit, the
settings' validation, what a restarted service is told, and the recorder's note of a gap."""

from __future__ import annotations

import subprocess
import sys

import pytest
from pydantic import ValidationError

from services.launcher import DegradedTracker, RestartPolicy, Supervised, exit_text, restart_delay_s
from services.recorder.node import newest_recording, recording_gap
from shared.codec import encode
from shared.messages import ServiceStatus
from shared.recording import Recorder
from shared.service import supervised
from shared.settings import ServiceSettings

POLICY = RestartPolicy(max_count=3, window_s=60, first_delay_s=0.1, max_delay_s=0.3)


def test_delay_doubles_with_each_death_in_the_window_up_to_its_cap_then_gives_up():
    deaths: list[float] = []
    delays = []
    for now in (1.0, 2.0, 3.0, 4.0):
        delays.append(restart_delay_s(POLICY, deaths, now))
        deaths.append(now)
    assert delays == [0.1, 0.2, 0.3, None]  # 0.4 capped at 0.3; the fourth death in 60 s is one too many


def test_deaths_older_than_the_window_are_forgiven():
    assert restart_delay_s(POLICY, [1.0, 2.0, 3.0], 100.0) == 0.1
    assert restart_delay_s(RestartPolicy(max_count=0), [], 5.0) is None  # 0: supervision off


@pytest.mark.parametrize("bad", [{"max_count": -1}, {"window_s": 0}, {"first_delay_s": -0.1},
                                 {"max_delay_s": 601}, {"first_delay_s": 5, "max_delay_s": 1},
                                 {"max_count": "many"}, {"unknown": 1}])
def test_bad_policies_are_refused(bad):
    with pytest.raises(ValidationError):
        RestartPolicy(**bad)


def test_policy_from_environment(monkeypatch):
    monkeypatch.setenv("W2W_RESTART_MAX_COUNT", "7")
    monkeypatch.setenv("W2W_RESTART_FIRST_DELAY_S", "0.5")
    assert (RestartPolicy().max_count, RestartPolicy().first_delay_s) == (7, 0.5)


def test_bad_restart_flag_is_one_line_and_exit_2():
    out = subprocess.run([sys.executable, "-m", "services.cli", "run", "--restart-window-s", "nan"],
                         capture_output=True, text=True, timeout=60)
    assert out.returncode == 2 and out.stderr.count("\n") == 1
    assert out.stderr.startswith("w2w run: bad restart setting window_s (--restart-window-s, env W2W_RESTART_WINDOW_S)")


def test_a_restarted_service_is_told_its_count_and_last_exit_and_says_so():
    sup = Supervised("planner", "default", ["x"], {"W2W_NAME": "default"}, restarts=2, last_exit=-9)
    env = sup.restart_env()
    assert env == {"W2W_NAME": "default", "W2W_RESTARTS": "2", "W2W_LAST_EXIT": "-9"}
    settings = ServiceSettings(restarts=env["W2W_RESTARTS"], last_exit=env["W2W_LAST_EXIT"])
    st = supervised(ServiceStatus(service="planner", name="default", state="ready"), settings)
    assert (st.restarts, st.last_exit) == (2, -9)
    assert Supervised("router", "router", ["x"], {"A": "1"}, restarts=1).restart_env() == {"A": "1"}
    assert exit_text(-9) == "signal SIGKILL" and exit_text(3) == "code 3"


def _write(path, times_s, close: bool):
    rec = Recorder(path)
    for t in times_s:
        rec.write("w2w/x/status/a/b", ServiceStatus.SCHEMA,
                  encode(ServiceStatus(service="a", name="b", state="ready"))[0], log_time_ns=int(t * 1e9))
    if close:
        rec.close()
    else:  # as a kill -9 leaves it: what was flushed, and no footer
        rec.flush()
        rec._stop.set()
        rec._stream.flush()


def test_a_cut_off_recording_gives_a_gap_from_its_last_message(tmp_path):
    cut = tmp_path / "w2w-1.mcap"
    _write(cut, [100.0, 101.5], close=False)
    gap = recording_gap(cut, to_s=103.0)
    assert gap is not None and gap.previous_file == "w2w-1.mcap"
    assert (gap.from_s, gap.to_s) == (101.5, 103.0) and gap.previous_damage
    clean = tmp_path / "w2w-2.mcap"
    _write(clean, [200.0], close=True)
    assert recording_gap(clean, to_s=300.0) is None  # a clean stop: nothing was lost
    assert newest_recording(tmp_path) == clean
    assert newest_recording(tmp_path / "none") is None


def test_a_service_degraded_past_the_grace_is_overdue_and_a_recovery_clears_it():
    tracker = DegradedTracker(grace_s=2.0)
    assert tracker.wait_s(0.0) is None  # nothing degraded: nothing to wait for
    tracker.seen("planner/default", "degraded", "a query on plan has run 31.0 s", 10.0)
    tracker.seen("planner/default", "degraded", "a query on plan has run 32.0 s", 11.0)  # the first one counts
    tracker.seen("translator/default", "degraded", "stuck too", 11.5)
    assert tracker.wait_s(11.0) == pytest.approx(1.0)
    assert tracker.overdue(12.0) == []  # exactly the grace: not yet past it
    assert tracker.overdue(13.0) == [("planner/default", 3.0, "a query on plan has run 31.0 s")]
    assert [k for k, _, _ in tracker.overdue(14.0)] == ["planner/default", "translator/default"]  # longest first
    tracker.seen("translator/default", "ready", "", 14.0)  # its query finished: it is forgiven
    tracker.forget("planner/default")  # killed: its successor starts afresh
    assert tracker.overdue(100.0) == [] and tracker.wait_s(100.0) is None


def test_a_grace_of_zero_leaves_degraded_services_running():
    tracker = DegradedTracker(grace_s=0.0)
    tracker.seen("planner/default", "degraded", "stuck", 0.0)
    assert tracker.overdue(1e6) == [] and tracker.wait_s(1e6) is None


@pytest.mark.parametrize("bad", ["-1", "nan", "86401", "soon"])
def test_a_bad_degraded_grace_is_refused(monkeypatch, bad):
    monkeypatch.setenv("W2W_RESTART_DEGRADED_S", bad)
    with pytest.raises(ValidationError):
        RestartPolicy()


def test_the_default_grace_is_a_little_over_the_default_query_budget():
    budget_s = ServiceSettings.model_fields["query_budget_s"].default
    assert budget_s < RestartPolicy().degraded_s <= 2 * budget_s
