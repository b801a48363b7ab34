import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from shared.language import (Adjust, Circle, End, Mission, Move, ParseError, Spiral, Start, Track,
                             format_number, parse_mission, print_mission, validate_mission)
from tests.conftest import PAPER_1, PAPER_2


@pytest.mark.parametrize("tokens", [PAPER_1, PAPER_2])
def test_paper_missions_round_trip(tokens):
    mission = parse_mission(tokens)
    assert print_mission(mission) == tokens
    assert validate_mission(mission) == []


def test_parsed_fields_are_typed():
    m = parse_mission(PAPER_1)
    assert isinstance(m.commands[0], Start) and m.commands[0].lon_deg == -75.1538
    cr = m.commands[1]
    assert isinstance(cr, Circle) and (cr.turns, cr.radius_m, cr.direction, cr.z_mode, cr.z_m) == (1, 10, "cw", "a", 1)
    tr = m.commands[5]
    assert isinstance(tr, Track) and (tr.side, tr.spacing_m, tr.extent_m, tr.z_mode, tr.z_m) == ("left", 14, 100, "n", None)


def test_paper_spelling_sp_is_accepted_and_printed_canonically():
    m = parse_mission("[S: 1, 2] [SP: 4, 40, cw, a, 3] [E: 1, 2]")
    assert isinstance(m.commands[1], Spiral)
    assert print_mission(m) == "[S: 1, 2] [Sp: 4, 40, cw, a, 3] [E: 1, 2]"


@pytest.mark.parametrize("value, text", [(30.0, "30"), (7.5, "7.5"), (-75.1538, "-75.1538"), (1.028889, "1.028889"),
                                         (-0.0, "0"), (1e-7, "0.0000001"), (1e21, "1000000000000000000000"),
                                         (500 * 0.3048, "152.4")])
def test_canonical_numbers(value, text):
    if value == 500 * 0.3048:
        from shared.language import round_converted
        value = round_converted(value)
    assert format_number(value) == text


def test_non_canonical_numbers_print_canonically():
    assert print_mission(parse_mission("[Az:d,7.50]  [Mv: 090.0, 3E1, 1.0, n, n]")) == "[Az: d, 7.5] [Mv: 90, 30, 1, n, n]"


@pytest.mark.parametrize("text, column, expected", [
    ("", 1, "'[' to open a command"),
    ("[X: 1, 2]", 2, "a command symbol"),
    ("[S: 1 2]", 7, "',' before lon_deg of S"),
    ("[Mv: 180, 30, 1, n, 5]", 21, "'n' for z_m of Mv"),
    ("[Az: n, 5]", 6, "'d' or 'a' for z_mode of Az"),
    ("[Tr: up, 1, 2, n, n]", 6, "'left' or 'right'"),
    ("[Cr: 1, 2, left, n, n]", 12, "'cw' or 'ccw'"),
    ("[S: 1, 2] junk", 11, "'[' to open the next command"),
    ("[S: nan, 2]", 5, "a number for lat_deg of S"),
    ("[S: 1e999, 2]", 5, "out of range"),
    ("[E: 1, 2", 9, "']' to close E"),
])
def test_parse_errors_name_position_and_expectation(text, column, expected):
    with pytest.raises(ParseError) as info:
        parse_mission(text)
    assert info.value.position + 1 == column
    assert expected in str(info.value)
    assert str(info.value).startswith(f"at column {column}:")


# ---- property tests ----------------------------------------------------------------------

finite = st.floats(min_value=-1e6, max_value=1e6, allow_nan=False, allow_infinity=False).map(lambda v: round(v, 6))
z_pair = st.one_of(st.just(("n", None)), st.tuples(st.sampled_from(["d", "a"]), finite))


def _with_z(cls, **kw):
    return st.builds(lambda z, **f: cls(z_mode=z[0], z_m=z[1], **f), z_pair, **kw)


commands = st.one_of(
    st.builds(Start, lat_deg=finite, lon_deg=finite),
    st.builds(End, lat_deg=finite, lon_deg=finite),
    _with_z(Move, bearing_deg=finite, distance_m=finite, speed_mps=finite),
    _with_z(Track, side=st.sampled_from(["left", "right"]), spacing_m=finite, extent_m=finite),
    st.builds(Adjust, z_mode=st.sampled_from(["d", "a"]), z_m=finite),
    _with_z(Circle, turns=finite, radius_m=finite, direction=st.sampled_from(["cw", "ccw"])),
    _with_z(Spiral, turns=finite, radius_m=finite, direction=st.sampled_from(["cw", "ccw"])),
)
missions = st.lists(commands, min_size=1, max_size=14).map(lambda cs: Mission(commands=tuple(cs)))


@settings(max_examples=300)
@given(missions)
def test_parse_of_print_is_identity(mission):
    assert parse_mission(print_mission(mission)) == mission


@settings(max_examples=300)
@given(missions)
def test_print_of_parse_is_identity_on_canonical_strings(mission):
    canonical = print_mission(mission)
    assert print_mission(parse_mission(canonical)) == canonical


@settings(max_examples=500)
@given(st.text(alphabet=st.characters(), max_size=60))
def test_arbitrary_text_raises_only_parse_error(text):
    try:
        parse_mission(text)
    except ParseError:
        pass


@settings(max_examples=300)
@given(st.text(alphabet="[]SEMvTrAzCpP:, .-0123456789nadlefrightcw", max_size=50))
def test_near_miss_token_text_raises_only_parse_error(text):
    try:
        parse_mission(text)
    except ParseError:
        pass


def test_models_refuse_inconsistent_z():
    with pytest.raises(ValueError):
        Move(bearing_deg=0, distance_m=1, z_mode="n", z_m=3)
    with pytest.raises(ValueError):
        Move(bearing_deg=0, distance_m=1, z_mode="d")
    with pytest.raises(ValueError):
        Start(lat_deg=math.nan, lon_deg=0)
