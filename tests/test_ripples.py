"""Rings said as a set (``services/translator/ripples.py``): the radii first, then what every ring,
the rings of a clause or a ring picked out does — and the descriptions the set reader leaves to
the clause-by-clause reading."""

import pytest

from services.translator import rules
from services.translator.normalize import normalize
from services.translator.ripples import read_rings
from shared.language import print_mission

S, E = "[S: 38.7969, -75.1538]", "[E: 38.7968, -75.1535]"
START, END = "Start at 38.7969 N, 75.1538 W, go north 40 m.", "End at 38.7968 N, 75.1535 W."
LEG = "[Mv: 0, 40, 1, n, n]"


def rings(text: str) -> str:
    mission = print_mission(rules.read(normalize(f"{START} {text} {END}")).mission)
    assert mission.startswith(f"{S} {LEG} ") and mission.endswith(f" {E}"), mission
    return mission[len(S) + len(LEG) + 2:-len(E) - 1]


@pytest.mark.parametrize("text, expected", [
    # picked out: "the first two …, the last one …"; "each" gives what is not picked
    ("Then orbit three rings with radii of 15 m, 30 m and 45 m, the first two rings clockwise, the last one "
     "anticlockwise, one lap each.",
     "[Cr: 1, 15, cw, n, n] [Cr: 1, 30, cw, n, n] [Cr: 1, 45, ccw, n, n]"),
    # a list of directions in that order, and turns for all
    ("Then loop rings of 10 m, 20 m and 30 m, anticlockwise, clockwise and anticlockwise, in that order, "
     "three times each.",
     "[Cr: 3, 10, ccw, n, n] [Cr: 3, 20, cw, n, n] [Cr: 3, 30, ccw, n, n]"),
    # alternating directions; a depth for all of them
    ("Then four rings with radii of 5, 10, 15 and 20 m, one turn each, alternating direction starting with "
     "counter-clockwise, all of them at 9 m depth.",
     "[Cr: 1, 5, ccw, d, 9] [Cr: 1, 10, cw, n, n] [Cr: 1, 15, ccw, n, n] [Cr: 1, 20, cw, n, n]"),
    # the inner ones and the outer ones, in a sentence of their own
    ("Then do four rings with radii of 12, 24, 36 and 48 m, all clockwise. The inner two get one lap each and "
     "the outer two get three laps each.",
     "[Cr: 1, 12, cw, n, n] [Cr: 1, 24, cw, n, n] [Cr: 3, 36, cw, n, n] [Cr: 3, 48, cw, n, n]"),
    # a ring said after the list with its own values, and a sentence for all three
    ("Then rings of 20 and 40 m radius, two clockwise turns each, and a final 60 m ring with just one turn but "
     "counter-clockwise. All three rings at 4 m altitude.",
     "[Cr: 2, 20, cw, a, 4] [Cr: 2, 40, cw, n, n] [Cr: 1, 60, ccw, n, n]"),
    # rings said by their ordinals, with what each is
    ("Then two rings: the first ring clockwise with a 15 m radius, the second anticlockwise with a 30 m radius, "
     "two turns each.",
     "[Cr: 2, 15, cw, n, n] [Cr: 2, 30, ccw, n, n]"),
    # one radius for a counted set, each with its own height
    ("Then each of the three loops goes round that spot, two turns clockwise at a 15 m radius: the first at the "
     "current depth, the second 2 m above the bottom, and the third at 6 m depth.",
     "[Cr: 2, 15, cw, n, n] [Cr: 2, 15, cw, a, 2] [Cr: 2, 15, cw, d, 6]"),
    # radii that grow: by a step from a first one, or from one radius out to another
    ("Then five rings, one clockwise turn each: the first 8 m in radius and each one 8 m wider than the last.",
     "[Cr: 1, 8, cw, n, n] [Cr: 1, 16, cw, n, n] [Cr: 1, 24, cw, n, n] [Cr: 1, 32, cw, n, n] [Cr: 1, 40, cw, n, n]"),
    ("Then put rings around it growing by 10 m, from a 10 m radius out to 40 m, one lap on each ring, all "
     "anticlockwise.",
     "[Cr: 1, 10, ccw, n, n] [Cr: 1, 20, ccw, n, n] [Cr: 1, 30, ccw, n, n] [Cr: 1, 40, ccw, n, n]"),
    # a count said in total; a depth said just before the rings is the first ring's
    ("Then circle it three times in total, one circle each at 10, 20 and 30 m radius, all clockwise.",
     "[Cr: 1, 10, cw, n, n] [Cr: 1, 20, cw, n, n] [Cr: 1, 30, cw, n, n]"),
    # items told one after the other: each ring its own depth; what comes after "then" is the next ring's
    ("Then circle 3 times clockwise, radius 25 m, at 5 m depth, then 3 times clockwise, radius 50 m, at 10 m depth.",
     "[Cr: 3, 25, cw, d, 5] [Cr: 3, 50, cw, d, 10]"),
    ("Then circle twice clockwise at a 25 m radius, and after that three times, still clockwise, at 50 m.",
     "[Cr: 2, 25, cw, n, n] [Cr: 3, 50, cw, n, n]"),
    # an item said without its turns and direction is as the one before it
    ("Then orbit counter-clockwise, once at 20 m radius, then at 40 m, then at 60 m radius, 7 m deep.",
     "[Cr: 1, 20, ccw, d, 7] [Cr: 1, 40, ccw, n, n] [Cr: 1, 60, ccw, n, n]"),
    # rings picked out one by one, each clause going on about the one it picked; "the middle one"
    ("Then the rings, all clockwise and once round each: the inner one at 10 m radius, 2 m off the bottom; the "
     "middle one at 20 m radius, 3 m off the bottom; the outer one at 30 m radius, 4 m off the bottom.",
     "[Cr: 1, 10, cw, a, 2] [Cr: 1, 20, cw, a, 3] [Cr: 1, 30, cw, a, 4]"),
    # a length said of one ring, beside the others' altitudes, when every ring has its radius: its altitude
    ("Then three rings, all clockwise, twice round each, with radii of 20, 40 and 60 m: the inner one at 3 m "
     "altitude, the middle one at 5 m and the outer one at 7 m altitude.",
     "[Cr: 2, 20, cw, a, 3] [Cr: 2, 40, cw, a, 5] [Cr: 2, 60, cw, a, 7]"),
    # depths that step from ring to ring, from the first ring's or one said for them all
    ("Then three clockwise rings around it, once each, radii 20, 40 and 60 m, the inner ring at 20 m depth and "
     "each of the next ones 5 m deeper than the one before.",
     "[Cr: 1, 20, cw, d, 20] [Cr: 1, 40, cw, d, 25] [Cr: 1, 60, cw, d, 30]"),
    ("Then circle on three rings, radii 15, 30 and 45 m, once around each, clockwise, with each ring 2 m deeper "
     "than the one before, starting at 10 m depth.",
     "[Cr: 1, 15, cw, d, 10] [Cr: 1, 30, cw, d, 12] [Cr: 1, 45, cw, d, 14]"),
    # radii as multiples of the first; a count before the picking word; a list that says what a step says
    ("Then go round on three rings: the first with a 25 m radius, the second twice that, and the third three "
     "times it, once around each and alternating clockwise, counter-clockwise, clockwise.",
     "[Cr: 1, 25, cw, n, n] [Cr: 1, 50, ccw, n, n] [Cr: 1, 75, cw, n, n]"),
    ("Then three rings with radii of 30, 60 and 90 m, the two inner ones once counter-clockwise and the outer one "
     "twice clockwise.",
     "[Cr: 1, 30, ccw, n, n] [Cr: 1, 60, ccw, n, n] [Cr: 2, 90, cw, n, n]"),
    ("Then four rings, starting at a 10 m radius and stepping out 10 m each time, so 10, 20, 30 and 40 m, one "
     "clockwise lap each.",
     "[Cr: 1, 10, cw, n, n] [Cr: 1, 20, cw, n, n] [Cr: 1, 30, cw, n, n] [Cr: 1, 40, cw, n, n]"),
    # a transcript: no punctuation, a cue said before the next number, directions one per ring
    ("then three rings one turn each at six meters depth ten meters radius clockwise twenty meters counter "
     "clockwise thirty meters clockwise",
     "[Cr: 1, 10, cw, d, 6] [Cr: 1, 20, ccw, n, n] [Cr: 1, 30, cw, n, n]"),
])
def test_a_set_of_rings_gives_a_circle_each_with_what_was_said_of_it(text, expected):
    assert rings(text) == expected


@pytest.mark.parametrize("text", [
    "Then circle clockwise twice at 10 m radius and then circle anticlockwise once at 20 m radius.",  # two commands
    "Then rings of 10 and 20 m, each 5 m shallower than the one before.",  # no depth to step from
    "Then rings of 10, 20 and 30 m radius, clockwise and anticlockwise, in that order.",  # two directions, three rings
    "Then rings of 10 and 20 m radius at 1.5 m/s.",  # a speed: not a ring's
])
def test_descriptions_the_set_reader_does_not_account_for_are_left_to_the_clause_reader(text):
    norm = normalize(f"{START} {text} {END}")
    first = norm.words.index("then")
    last = max(i for i, w in enumerate(norm.words) if w.startswith("<p"))
    assert read_rings(norm, first, last - 2) is None


def test_turns_as_many_as_the_rings_said_before_them_count_the_rings_and_say_so():
    r = rules.read(normalize(f"{START} Then loop it three times, with radii of 6, 12 and 18 m, all clockwise. {END}"))
    assert print_mission(r.mission) == (f"{S} {LEG} [Cr: 1, 6, cw, n, n] [Cr: 1, 12, cw, n, n] "
                                        f"[Cr: 1, 18, cw, n, n] {E}")
    assert all("number of rings" in r.doubts[i] for i in (2, 3, 4))
    # with the turns said after the rings there is nothing to doubt
    r = rules.read(normalize(f"{START} Then loop it three times: first at 6 m, then 12 m, then 18 m radius, "
                             f"two turns each, all clockwise. {END}"))
    assert print_mission(r.mission) == (f"{S} {LEG} [Cr: 2, 6, cw, n, n] [Cr: 2, 12, cw, n, n] "
                                        f"[Cr: 2, 18, cw, n, n] {E}")
    assert not r.doubts


def test_a_ring_named_after_the_set_is_no_new_ring():
    assert rings("Then it flies circles of 12, 24 and 36 m radius, three laps each, clockwise. After it has finished "
                 "the outer ring, bring it up to 2 m.") == (
        "[Cr: 3, 12, cw, n, n] [Cr: 3, 24, cw, n, n] [Cr: 3, 36, cw, n, n] [Az: d, 2]")
    # "orbit a 120 ft diameter circle three times": one circle, the verb's
    assert rings("At 15 ft depth, orbit a 120 ft diameter circle three times clockwise.") == (
        "[Cr: 3, 18.288, cw, d, 4.572]")


def test_a_count_of_circles_with_one_radius_is_their_turns():
    # "two anticlockwise circles of 12 m radius" is one circle flown twice (no ring is picked out)
    assert rings("Then two anticlockwise circles of 12 m radius at 3 m altitude.") == "[Cr: 2, 12, ccw, a, 3]"


def test_radii_said_without_their_unit_are_read_and_said_to_be():
    r = rules.read(normalize(f"{START} then circle counter clockwise once at ten then once at twenty then once at "
                             f"thirty all at three meters altitude {END}"))
    assert print_mission(r.mission) == (f"{S} {LEG} [Cr: 1, 10, ccw, a, 3] [Cr: 1, 20, ccw, n, n] "
                                        f"[Cr: 1, 30, ccw, n, n] {E}")
    assert all("no unit" in r.doubts[i] for i in (2, 3, 4))
