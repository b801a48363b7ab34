import pytest

from services.translator.compact import REJECT, CompactError, decode, encode
from services.translator.corpus import generate
from services.translator.dataset import pairs, to_pair
from services.translator.normalize import normalize
from shared.language import parse_mission


def test_generated_corpus_round_trips_through_placeholders():
    examples = list(generate(400, seed=3))
    errors = []
    got = list(pairs(examples, errors))
    assert len(errors) <= 4, errors[:3]  # spoken lists like "seventy one hundred" are ambiguous: dropped
    assert len(got) == len(examples) - len(errors)
    for words, target in got:
        if target != [REJECT]:  # garbage such as "y75" keeps its digits, as <unk>
            assert not any(ch.isdigit() for w in words if not w.startswith("<") for ch in w)
        assert all(not t[0].isdigit() for t in target)


def test_generator_is_seeded():
    assert [e.text for e in generate(30, seed=9)] == [e.text for e in generate(30, seed=9)]
    assert [e.text for e in generate(30, seed=9)] != [e.text for e in generate(30, seed=10)]


def test_generator_covers_its_categories():
    examples = list(generate(3000, seed=4))
    kinds = {e.kind for e in examples}
    assert kinds >= {"lawnmower", "polygon", "ripple", "spiral", "mixed", "short", "bad", "reject"}
    assert {e.style for e in examples} == {"typed", "spoken"}
    lengths = {len(e.mission.commands) for e in examples if e.mission}
    assert min(lengths) == 3 and max(lengths) == 14
    spoken = [e.text for e in examples if e.style == "spoken" and e.mission]
    assert all(not any(ch.isdigit() for ch in t) for t in spoken)


def test_decode_resolves_placeholders():
    norm = normalize("start at 38.7969 N, 75.1538 W circle once cw radius 10 m at 1 m altitude move south 30 m "
                     "end at 38.7968 N, 75.1535 W")
    tokens = "S <p0> Cr <n0> turns <n1> radius <n2> alt <w0> Mv <n3> dist <w1> E <p1>".split()
    m = decode(tokens, norm)
    assert str(m) == ("[S: 38.7969, -75.1538] [Cr: 1, 10, cw, a, 1] [Mv: 180, 30, 1, n, n] "
                      "[E: 38.7968, -75.1535]")
    meta = [{}, {}, {"bearing_word": "south"}, {}]
    assert encode(m, meta, norm) == tokens


def test_an_unsaid_circle_direction_is_the_literal_default():
    norm = normalize("start at 1.5 N, 2.5 E, circle once with a radius of 20 m, end at 1.6 N, 2.5 E")
    m = decode("S <p0> Cr <n0> turns <n1> radius cw E <p1>".split(), norm)
    assert m.commands[1].direction == "cw"
    assert encode(m, [{}, {"direction_implicit": True}, {}], norm)[7] == "cw"


@pytest.mark.parametrize("tokens, message", [
    ([], "empty output"),
    ([REJECT], "describes no mission"),
    (["S", "<p5>"], "no position in the text"),
    (["S"], "one position"),
    (["S", "<p0>", "Mv", "<n9>", "dist", "<w0>"], "refers to no number"),
    (["S", "<p0>", "Mv", "<n0>", "dist", "<w7>"], "refers to no word"),
    (["S", "<p0>", "Mv", "<w0>"], "lacks its dist"),
    (["S", "<p0>", "Mv", "<n0>", "dist"], "lacks its bear"),
    (["S", "<p0>", "Mv", "<n0>", "dist", "<w0>", "<w1>"], "more than one compass point"),
    (["S", "<p0>", "Mv", "<n0>"], "no role after it"),
    (["S", "<p0>", "Mv", "<n0>", "radius", "<w0>"], "Mv has no radius"),
    (["S", "<p0>", "Mv", "<n0>", "dist", "south"], "Mv does not take south"),  # only a slot says a direction
    (["S", "<p0>", "Mv", "<n0>", "dist", "<w2>"], "Mv does not take left"),
    (["S", "<p0>", "Cr", "single", "<n0>", "radius", "<w2>"], "Cr does not take left"),
    (["S", "<p0>", "Cr", "single", "<n0>", "radius"], "lacks its direction"),
    (["S", "<p0>", "Cr", "<n0>", "radius", "<n0>", "radius", "cw", "single"], "two values for radius"),
    (["S", "<p0>", "Az", "<n0>", "depth", "<n0>", "alt"], "both a depth and an altitude"),
    (["south"], "not a command"),
])
def test_decode_errors(tokens, message):
    norm = normalize("start at 38.7969 N, 75.1538 W and go 30 m south then north and track left")
    with pytest.raises(CompactError, match=message):
        decode(tokens, norm)


def test_unspoken_single_turn_and_return_to_start():
    norm = normalize("start at 1.5 N, 2.5 E and circle cw with a radius of 20 m then return to the start")
    m = decode("S <p0> Cr single <n0> radius <w0> E <p0>".split(), norm)
    assert m == parse_mission("[S: 1.5, 2.5] [Cr: 1, 20, cw, n, n] [E: 1.5, 2.5]")


def test_to_pair_for_reject():
    ex = next(e for e in generate(200, seed=5) if e.mission is None)
    assert to_pair(ex)[1] == [REJECT]


def test_a_number_said_with_a_unit_keeps_to_roles_of_that_unit():
    norm = normalize("start at 31.4 N, 81.2 W travel at a bearing of 60 degrees for 300 m at 1.5 m/s "
                     "change altitude to 3 m end at 31.4025 N, 81.1965 W")
    assert norm.units == ["deg", "m", "mps", "m"]
    good = "S <p0> Mv <n0> bear <n1> dist <n2> speed Az <n3> alt E <p1>".split()
    assert str(decode(good, norm)).startswith("[S: 31.4, -81.2] [Mv: 60, 300, 1.5, n, n] [Az: a, 3]")
    for bad, why in [("S <p0> Az <n0> alt Mv <n1> bear <n2> dist <n3> speed E <p1>", "<n0> is said in deg"),
                     ("S <p0> Mv <n1> bear <n0> dist E <p1>", "<n1> is said in m, so it cannot be the bear"),
                     ("S <p0> Mv <n0> bear <n1> dist <n3> speed E <p1>", "cannot be the speed")]:
        with pytest.raises(CompactError, match=why):
            decode(bad.split(), norm)


def test_equal_values_go_to_the_placeholder_whose_unit_fits():
    text = "start at 1.5 N, 2.5 E then move 165 metres bearing 165 deg end at 1.6 N, 2.5 E"
    ex_norm = normalize(text)
    m = decode("S <p0> Mv <n1> bear <n0> dist E <p1>".split(), ex_norm)
    assert encode(m, [{}, {}, {}], ex_norm) == "S <p0> Mv <n0> dist <n1> bear E <p1>".split()


_ATTRIBUTE_SLOTS = {
    "MOVE_COMPASS_ATTR": {"b"}, "MOVE_BEARING_ATTR": {"b"}, "MOVE_DISTANCE_ATTR": {"d"}, "CIRCLE_COUNTED": {"k"},
    "TURNS_ATTR": {"n"}, "ONE_TURN_ATTR": set(), "CIRCLE_RADIUS_ATTR": {"r"}, "SPIRAL_RADIUS_ATTR": {"r"},
    "DIRECTION_ATTR": {"dir"}, "TRACK_SIDE_ATTR": {"side"}, "TRACK_SPACING_ATTR": {"sp"},
    "TRACK_EXTENT_ATTR": {"ext"}, "DEPTH_CLAUSE": {"zv"}, "ALTITUDE_CLAUSE": {"zv"}, "SPEED_CLAUSE": {"s"},
}


@pytest.mark.parametrize("name", sorted(_ATTRIBUTE_SLOTS))
def test_every_attribute_phrase_holds_exactly_its_slot(name):
    """A phrasing added with a typo in its slot would silently teach the model a wrong reading."""
    import string

    from services.translator import phrases

    for phrase in getattr(phrases, name):
        assert {f for _, f, _, _ in string.Formatter().parse(phrase) if f} == _ATTRIBUTE_SLOTS[name], phrase


def test_attributes_are_said_in_more_than_one_order():
    import random

    from services.translator.corpus import _Generator, _Say

    orders = set()
    for seed in range(40):
        rng = random.Random(seed)
        text = _Generator(rng).compose(_Say(rng, spoken=False), "track", ["left", "20 m apart", "over 100 m"])
        assert text.startswith("track ")
        positions = [text.index(a) for a in ("left", "20 m apart", "over 100 m")]
        orders.add(tuple(sorted(range(3), key=positions.__getitem__)))
    assert len(orders) >= 4

