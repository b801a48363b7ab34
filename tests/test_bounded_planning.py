"""Planning is bounded: the size of a mission is known before a waypoint is made, and every
input, however extreme, is answered (a plan or a clear LIMIT_* check) in under a second."""

from __future__ import annotations

import math
import subprocess
import sys
import time

import pytest
from hypothesis import HealthCheck, given, settings, strategies as st

from services.planner.limits import PlanLimits, command_size, mission_size
from services.planner.pipeline import plan_and_check
from shared.language import format_number, parse_mission
from tests.planner_util import machine_scale

S = "[S: 38.7969, -75.1538]"
E = "[E: 38.7968, -75.1535]"
BUDGET_S = 1.0  # on an idle machine; scaled by how loaded this one is (planner_util.machine_scale)


def timed(tokens: str, **kw):
    """The plan and its time, in idle-machine seconds."""
    t = time.perf_counter()
    plan = plan_and_check(tokens, **kw)
    return plan, (time.perf_counter() - t) / machine_scale()


def codes(plan) -> list[str]:
    return [c.code for c in plan.checks]


@pytest.mark.parametrize("middle, code", [
    # the issue's inputs: each froze the planner, raised, or grew it by ~45 MB/s
    ("[Mv: 180, 30, 1, n, n] [Tr: left, 1e-300, 100, n, n]", "LIMIT_WAYPOINTS"),
    ("[Sp: 1, 1e300, cw, n, n]", "LIMIT_RADIUS"),
    ("[Cr: 1, 1e17, cw, n, n]", "LIMIT_RADIUS"),
    ("[Cr: 1e308, 10, cw, n, n]", "LIMIT_TURNS"),
    ("[Mv: 0, 1e300, 1, n, n]", "LIMIT_DISTANCE"),
    ("[Mv: 180, 30, 1, n, n] [Tr: left, 1e300, 1e308, n, n]", "LIMIT_SPACING"),
    ("[Cr: 999, 5000, cw, n, n]", "LIMIT_WAYPOINTS"),
])
def test_the_issues_inputs_get_a_clear_check_at_once(middle, code):
    plan, took = timed(f"{S} {middle} {E}")
    assert took < BUDGET_S
    assert code in codes(plan)
    found = next(c for c in plan.checks if c.code == code)
    assert found.level == "error" and found.command is not None and "limit" in found.message
    assert plan.has_errors


def test_a_mission_too_big_places_nothing_and_says_how_big():
    plan, _ = timed(f"{S} [Mv: 180, 30, 1, n, n] [Tr: left, 1e-300, 100, n, n] {E}")
    assert plan.waypoints == () and plan.stats.waypoint_count == 0
    msg = next(c.message for c in plan.checks if c.code == "LIMIT_WAYPOINTS")
    assert msg.startswith("command 3 [Tr: left, ") and "more than the limit of 20,000" in msg


def test_a_value_beyond_its_limit_keeps_only_its_command_off_the_map():
    plan, _ = timed(f"{S} [Mv: 90, 100, 1, n, n] [Cr: 1, 1e17, cw, n, n] [Mv: 0, 100, 1, n, n] {E}")
    placed = {w.command for w in plan.waypoints}
    assert placed == {0, 1, 3, 4}
    assert [c.command for c in plan.checks if c.code == "LIMIT_RADIUS"] == [2]


def test_the_profile_tightens_the_hard_caps():
    # a circle is entered from its centre: its radius is a leg, so the profile's 5 km holds it
    plan, _ = timed(f"{S} [Cr: 1, 6000, cw, n, n] {E}")
    assert "LIMIT_RADIUS" in codes(plan)
    assert "5000 m" in next(c.message for c in plan.checks if c.code == "LIMIT_RADIUS")


def test_the_waypoint_limit_is_configurable():
    tokens = f"{S} [Cr: 10, 50, cw, n, n] {E}"
    big = plan_and_check(tokens)
    assert "LIMIT_WAYPOINTS" not in codes(big)
    small = plan_and_check(tokens, limits=PlanLimits(max_waypoints=len(big.waypoints) - 1))
    assert "LIMIT_WAYPOINTS" in codes(small) and small.waypoints == ()
    with pytest.raises(ValueError):
        PlanLimits(max_radius_m=1e17)  # above the radius an arc step can still be computed


@pytest.mark.parametrize("middle", [
    "[Cr: 3, 40, cw, n, n]", "[Sp: 4, 80, ccw, d, 5]", "[Mv: 90, 100, 1, n, n] [Tr: left, 10, 100, n, n]",
    "[Mv: 0, 50, 2, n, n] [Cr: 0.5, 5, ccw, n, n] [Sp: 2.5, 30, cw, n, n] [Tr: right, 7, 90, a, 3]",
])
def test_the_closed_form_size_matches_the_plan(middle):
    mission = parse_mission(f"{S} {middle} {E}")
    plan = plan_and_check(mission)
    total, sizes = mission_size(mission)
    for i, c in enumerate(mission.commands):
        placed = sum(1 for w in plan.waypoints if w.command == i)
        if c.kind == "Sp":
            # an upper bound (steps shrink with the radius reached), and a tight one: a mission is
            # not refused for waypoints it would never have had
            assert 0.9 * sizes[i].waypoints <= placed <= sizes[i].waypoints
        else:
            assert placed == sizes[i].waypoints, c
    # path: the closed form counts arcs, the plan chords; neither counts the transit to the end
    from services.planner.geometry import _stats

    before_end = _stats([w for w in plan.waypoints if w.command < len(mission.commands) - 1])
    assert before_end.path_length_m <= total.path_length_m + 1e-6
    if "Sp" not in middle:  # a spiral's closed form is a bound (its radius added), the rest near exact
        assert before_end.path_length_m >= 0.97 * total.path_length_m


def test_a_spiral_is_sized_within_a_few_waypoints_of_its_plan():
    mission = parse_mission(f"{S} [Sp: 100, 90000, cw, n, n] {E}")
    plan = plan_and_check(mission, limits=PlanLimits(max_waypoints=10**6, max_radius_m=1e5))
    placed = sum(1 for w in plan.waypoints if w.command == 1)
    _, sizes = mission_size(mission)
    assert placed <= sizes[1].waypoints <= placed + 3


def test_1200_small_circles_in_a_19_kb_request_are_answered_within_the_budget():
    tokens = f"{S} " + " ".join(["[Cr: 1, 9, cw, n, n]"] * 1200) + f" {E}"
    assert 19_000 < len(tokens) < 30_000
    plan, took = timed(tokens)
    assert took < BUDGET_S
    assert len(plan.waypoints) <= 20_000
    assert len(plan.model_dump_json()) < 5_000_000  # was 53 MB


def test_size_of_each_kind_is_cheap_even_for_absurd_values():
    c = parse_mission("[S: 0, 0] [Mv: 0, 1, 1, n, n] [Tr: left, 1e-300, 1e308, n, n] [E: 0, 0]").commands[2]
    size = command_size(c, 1.0)
    assert size.waypoints >= 1e300 and math.isfinite(size.waypoints)


def test_w2w_plan_of_an_extreme_mission_exits_1_with_the_check_and_no_traceback():
    out = subprocess.run([sys.executable, "-m", "services.cli", "plan", "--tokens",
                          f"{S} [Cr: 1e308, 10, cw, n, n] {E}"], capture_output=True, text=True, timeout=60)
    assert out.returncode == 1
    assert "Traceback" not in out.stderr and "LIMIT_TURNS" in out.stdout


@pytest.mark.parametrize("number", ["1e999", "-1e400"])
def test_non_finite_numbers_are_refused_at_parse_with_exit_2(number):
    out = subprocess.run([sys.executable, "-m", "services.cli", "plan", "--tokens",
                          f"{S} [Cr: 1, {number}, cw, n, n] {E}"], capture_output=True, text=True, timeout=60)
    assert out.returncode == 2
    assert "out of range" in out.stderr and len(out.stderr.strip().splitlines()) == 1


# ---------------------------------------------------------------- property test
# Numbers a parser accepts, from the tiny to the astronomical, both signs, plus the ordinary.
MAGNITUDES = st.one_of(
    st.floats(min_value=-1e308, max_value=1e308, allow_nan=False, allow_infinity=False),
    st.sampled_from([0.0, 1e-300, 5e-324, 1e-9, 0.5, 1.0, 3.0, 10.0, 99.9, 1e3, 5e3, 1e5, 1e16, 1e17, 1e300,
                     1.7976931348623157e308]),
    st.floats(min_value=0.01, max_value=500, allow_nan=False),
)
Z = st.one_of(st.just("n, n"), st.builds(lambda m, v: f"{m}, {format_number(v)}", st.sampled_from("da"),
                                         st.floats(min_value=0, max_value=400, allow_nan=False)))


def _cmd(kind: str, a: float, b: float, c: float, word: str, z: str) -> str:
    n = format_number
    if kind == "Mv":
        return f"[Mv: {n(abs(a) % 360)}, {n(b)}, {n(c)}, {z}]"
    if kind == "Tr":
        return f"[Tr: {'left' if word == 'cw' else 'right'}, {n(a)}, {n(b)}, {z}]"
    if kind == "Az":
        return f"[Az: d, {n(abs(a))}]"
    return f"[{kind}: {n(a)}, {n(b)}, {word}, {z}]"


COMMANDS = st.builds(_cmd, st.sampled_from(["Mv", "Tr", "Cr", "Sp", "Az"]), MAGNITUDES, MAGNITUDES, MAGNITUDES,
                     st.sampled_from(["cw", "ccw"]), Z)


@settings(max_examples=2000, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.lists(COMMANDS, min_size=1, max_size=8))
def test_any_parseable_mission_is_answered_within_the_budget(middle):
    tokens = f"{S} [Mv: 90, 50, 1, n, n] {' '.join(middle)} {E}"
    parse_mission(tokens)  # every generated mission is W2W: only the planner is on trial here
    plan, took = timed(tokens)
    assert took < BUDGET_S, f"{took:.2f} s for {tokens}"
    assert len(plan.waypoints) <= 20_000
    assert all(math.isfinite(w.lat) and math.isfinite(w.lon) for w in plan.waypoints)
    if not plan.waypoints:
        assert any(c.code in ("LIMIT_WAYPOINTS",) for c in plan.checks)
    for c in plan.checks:
        assert c.message and c.code.isupper()
