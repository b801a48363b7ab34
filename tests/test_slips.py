"""Recogniser slips repaired before normalisation (services/translator/slips.py): each slip
the recognisers were seen to make, and typed text that looks like one but is not."""

from __future__ import annotations

import pytest

from services.translator.normalize import normalize
from services.translator.slips import repair


@pytest.mark.parametrize("heard, meant", [
    # "end at" heard as "and at", at the mission's last position
    ("start at ten point one north twenty point two west go north 50 m and at ten point two north twenty point two west",
     "start at ten point one north twenty point two west go north 50 m end at ten point two north twenty point two west"),
    ("circle twice and at 38.7968 N, 75.1535 W", "circle twice end at 38.7968 N, 75.1535 W"),
    # digit homophones inside a decimal said digit by digit, and before a unit
    ("start at thirty eight point seven nine for north", "start at thirty eight point seven nine four north"),
    ("start at forty point won to six north", "start at forty point one two six north"),
    ("dive to for meters", "dive to four meters"),
    ("climb to too meters altitude", "climb to two meters altitude"),
    ("circle with a radius of won meter", "circle with a radius of one meter"),
    # Whisper's writing: pauses as commas inside a decimal, a second point, separators, a final stop
    ("start at thirty six point eight, zero two one north", "start at thirty six point eight zero two one north"),
    ("Start at 36.8.021 north, 121.9047 west.", "Start at 36.8021 north, 121.9047 west."),
    ("go north 1,000 m", "go north 1000 m"),
    # number words glued together or split apart
    ("move east forty-five meters", "move east forty five meters"),
    ("move east fortyfive meters", "move east forty five meters"),
    ("move east six ty meters then fif teen meters north", "move east sixty meters then fifteen meters north"),
    # counts heard as words before a count noun, "extend" for "extent"
    ("ripple at three meters altitude for circles counterclockwise to turn each",
     "ripple at three meters altitude four circles counterclockwise two turns each"),
    ("spacing, and a hundred meter, extend", "spacing, and a hundred meter, extent"),
    ("circle clockwise to turn at twenty five meters radius", "circle clockwise two turns at twenty five meters radius"),
    ("move north east for six to meter at one point five", "move north east for sixty meter at one point five"),
    # "then" heard as "end": an "end" a command or a compass word follows, before the real end
    ("start at ten point one north twenty point two west, dive to eight meters, end at west for ninety meters, "
     "end at ten point two north twenty point two west",
     "start at ten point one north twenty point two west, dive to eight meters, then west for ninety meters, "
     "end at ten point two north twenty point two west"),
    ("go south for forty meters, end, spiral out four turns end at ten point two north twenty point two west",
     "go south for forty meters, then, spiral out four turns end at ten point two north twenty point two west"),
    # … and "end at" heard as "then at" at the last position
    ("go west one hundred meters, and then at seventeen point nine five two north sixty seven point zero four six west",
     "go west one hundred meters, end at seventeen point nine five two north sixty seven point zero four six west"),
    # "for" heard as "four" between a heading and its distance
    ("bearing zero seven two four eighty meters", "bearing zero seven two for eighty meters"),
    ("head three fifty four two hundred meters", "head three fifty for two hundred meters"),
    ("proceed on heading at zero four five four one hundred and twenty meters",
     "proceed on heading at zero four five for one hundred and twenty meters"),
    # Whisper's pauses and near words
    ("head east, south east for one hundred meters", "head east south east for one hundred meters"),
    ("circle clockwise and encounter clockwise twice", "circle clockwise and then counterclockwise twice"),
    ("folding four meters above the bottom", "holding four meters above the bottom"),
    ("move along to the left with ten meters, pacing over eighty meters",
     "mow the lawn to the left with ten meters spacing over eighty meters"),
    ("start at forty two point nine five one six out one hundred and forty seven point three five two two east",
     "start at forty two point nine five one six south one hundred and forty seven point three five two two east"),
])
def test_slips_are_repaired(heard, meant):
    assert repair(heard) == meant


@pytest.mark.parametrize("typed", [
    "head west for ninety meters",  # "for" before a number is the word
    "dive to 5 m then go north 100 m",
    "at one point five for ninety meters",  # "for" then a tens word: the word
    "radii of 10, 20 and 30 m",  # commas between numbers outside a decimal: a list
    "start at 38.7969 N, 75.1538 W, move south 30 m, end at 38.7968 N, 75.1535 W",
    "start at 1.5 N, 2.5 E and at the end circle twice",  # "and at" not before a position
    "start at 10 N 20 W, survey, and at 11 N 20 W finish",  # something else ends it: left alone
    "ten to meters",  # a number stands before "to"
    "Start at N 60.3921, E 5.3105. Move 120 m heading 315.",  # a full stop after a number ends a sentence
    "st -33.8480,151.2650 | hdg 270 150m",  # a pair written without a space is not 1,000
    "1. Start 38.7969 N, 75.1538 W\n2. Move south  30 m",  # lines and spacing kept
    "turn to the left to extend the survey",  # "to" before no count noun; "extend" a verb, not after a length
    # compass words in a list are not one compass word with a pause in it
    "Three legs, each 300 m: north, north-east and east, in that order",
    "keep turning right after each 100 m leg, through north-east, east, south-east, south, south-west",
    # an "end" that is a place, and one that nothing ends at later
    "run to the north end, turn east 50 m and end at 10.2 N 20.2 W",
    "go to the end of the pier, then end at 10.2 N, 20.2 W",
    "circle twice and end south of the buoy",
    "heading 045 for 400 m",  # digits: no "four" to mistake
    "heading zero four five, four hundred meters",  # a pause after the heading, and a "four" that is the distance
])
def test_typed_text_is_left_as_it_was(typed):
    assert repair(typed) == typed


def test_repaired_transcripts_normalise_to_the_right_values():
    heard = ("Start at thirty six point eight, zero two one north, one twenty one point nine for seven west. "
             "Move north east for sixty meters and at thirty six point eight zero two five north, "
             "one twenty one point nine zero four west.")
    assert "eight, zero" in heard and "eight zero" in repair(heard)  # the comma had split the latitude
    norm = normalize(heard)  # the normaliser repairs first
    assert norm.coords == [(36.8021, -121.947), (36.8025, -121.904)]
    assert norm.text == "start at <p0> move <w0> for <n0> m end at <p1>"


def test_the_repair_changes_no_reading_of_the_hand_written_sets():
    """Wired into the normaliser it must not move typed text: on every hand-written case the
    normalised form is the same with and without it."""
    import json
    from pathlib import Path

    data = Path(__file__).with_name("data")
    texts = [json.loads(ln)["text"] for f in ("independent_a.jsonl", "independent_b.jsonl", "session_cases.jsonl")
             for ln in (data / f).read_text().splitlines() if ln.strip()]
    assert len(texts) > 700
    moved = [t for t in texts if normalize(repair(t)) != normalize(t)]
    assert moved == []


def test_typed_text_of_the_hand_written_sets_is_left_as_it_was():
    """Every case of the studied sets not in the spoken style comes back from the repair as it was,
    but for the thousands separators it is meant to take out ("1,200 yd")."""
    import json
    import re
    from pathlib import Path

    rows = [json.loads(ln) for f in sorted(Path(__file__).with_name("data").glob("independent_[a-m].jsonl"))
            for ln in f.read_text().splitlines() if ln.strip()]
    typed = [r["text"] for r in rows if r["style"] != "spoken"]
    assert len(typed) > 3000
    moved = [t for t in typed if repair(t) != t and re.sub(r"(\d),(\d{3})", r"\1\2", t) != repair(t)]
    assert moved == []


def test_values_recognisers_mishear_are_marked_in_a_transcript():
    from services.translator.slips import heard_doubts
    from shared.language import parse_mission

    m = parse_mission("[S: 29.054, -89.421] [Mv: 270, 50, 1, n, n] [Cr: 2, 15, ccw, a, 3] [Mv: 0, 20, 1, n, n] "
                      "[Mv: 90, 6, 1, n, n] [Tr: left, 10, 100, n, n] [E: 29.055, -89.421]")
    said = ("start at twenty nine point zero five four north eighty nine point four two one west move west for "
            "fifty meters circle twice counter clockwise with a fifteen meter radius at three meters altitude then "
            "north for twenty meters then east six meters then a lawnmower to the left ten meter spacing one "
            "hundred meter extent and end at twenty nine point zero five five north eighty nine point four two one west")
    doubts = dict(heard_doubts(m, said))
    assert sorted(doubts) == [1, 2, 4]  # fifty/fifteen, fifteen/fifty, six/sixty: not twenty, ten, a hundred
    assert "'fifty' and 'fifteen' sound alike" in doubts[1] and "bearing" not in doubts[1]  # west said, not 270
    assert "radius 15: 'fifteen' and 'fifty'" in doubts[2]
    assert "distance 6: 'six' may be 'sixty'" in doubts[4]
    # depths are not lengths a lost "-ty" makes implausible; the altitude 3 is not marked
    assert all("altitude" not in d for d in doubts.values())
    # Whisper writes some numbers as digits: "a 15 m radius" is as mishearable
    assert [i for i, _ in heard_doubts(m, said.replace("fifteen meter", "15 meter"))] == [1, 2, 4]


def test_the_translator_marks_them_only_for_a_transcript():
    from services.translator.translate import Translator

    said = ("start at twenty nine point zero five four north eighty nine point four two one west move north for "
            "forty meters and end at twenty nine point zero five five north eighty nine point four two one west")
    t = Translator()
    assert t.translate(said).uncertain == []
    heard = t.translate(said, from_speech=True)
    assert heard.tokens == t.translate(said).tokens  # the same mission, only marked
    assert [d.index for d in heard.uncertain] == [1] and "'forty' and 'fourteen'" in heard.uncertain[0].reason
