"""How translations are scored: the contract's equal encodings of one plan match, nothing else does."""

from services.translator.evaluate import missions_match
from shared.language import parse_mission

S, E = "[S: 10, 20]", "[E: 10.001, 20]"


def match(a: str, b: str) -> bool:
    return missions_match(parse_mission(f"{S} {a} {E}"), parse_mission(f"{S} {b} {E}"))


def test_a_depth_on_the_move_and_an_adjust_before_it_are_one_plan():
    # the contract's own example (§1): both encodings are correct
    assert match("[Az: a, 2] [Mv: 180, 60, 1, n, n]", "[Mv: 180, 60, 1, a, 2]")
    assert match("[Mv: 180, 60, 1, d, 5]", "[Az: d, 5] [Mv: 180, 60, 1, n, n]")


def test_an_adjust_is_not_folded_where_the_plan_differs():
    # the move says a z of its own: the adjust is a waypoint of its own
    assert not match("[Az: a, 2] [Mv: 180, 60, 1, d, 5]", "[Mv: 180, 60, 1, d, 5]")
    # an adjust before a circle is not the circle's z, and a z said after the move is not the move's
    assert not match("[Az: a, 2] [Cr: 1, 10, cw, n, n]", "[Cr: 1, 10, cw, a, 2]")
    assert not match("[Mv: 180, 60, 1, n, n] [Az: a, 2]", "[Mv: 180, 60, 1, a, 2]")
    assert not match("[Az: a, 3] [Mv: 180, 60, 1, n, n]", "[Mv: 180, 60, 1, a, 2]")


def test_a_z_already_in_force_is_no_change():
    assert match("[Mv: 0, 50, 1, d, 5] [Mv: 90, 50, 1, d, 5]", "[Mv: 0, 50, 1, d, 5] [Mv: 90, 50, 1, n, n]")
    assert not match("[Mv: 0, 50, 1, d, 5] [Mv: 90, 50, 1, d, 6]", "[Mv: 0, 50, 1, d, 5] [Mv: 90, 50, 1, n, n]")
