"""Trustworthy decoding, with a scripted backend standing in for the model."""

import pytest

from services.translator.backends import Hypothesis
from services.translator.errors import TranslationError
from services.translator.translate import Translator, command_confidence

TEXT = "start at 38.7969 N, 75.1538 W move south 30 m then circle cw 2 times at 10 m end at 38.7968 N, 75.1535 W"
GOOD = "S <p0> Mv <n0> dist <w0> Cr <n1> turns <n2> radius <w1> E <p1>"


class ScriptedBackend:
    name, device = "scripted", "cpu"
    vocabulary = ["<pad>", "</s>", "<unk>", "S", "Mv", "E", "dist", "<n0>", "<n1>", "<n2>", "<n3>", "<n9>", "<p0>",
                  "<p1>", "<p2>", "<w0>", "<w1>", "<w2>", "move", "south"]

    def __init__(self, *hyps: tuple[str, float]) -> None:
        self.hyps = [Hypothesis(t.split(), s) for t, s in hyps]
        self.calls = 0
        self.banned = None

    def nbest(self, words, n, max_len, banned=()):
        self.calls += 1
        self.banned = set(banned)
        return self.hyps[:n]

    def token_logprobs(self, words, target):
        return [-0.01] * len(target) + [-0.02]


def translate(*hyps, text=TEXT):
    """The model's reading alone (the rule reader is tested with the combination, below)."""
    return Translator(backend=ScriptedBackend(*hyps), rules=False).translate(text)


def test_best_valid_hypothesis():
    t = translate((GOOD, -0.01))
    assert t.tokens == ("[S: 38.7969, -75.1538] [Mv: 180, 30, 1, n, n] [Cr: 2, 10, cw, n, n] "
                        "[E: 38.7968, -75.1535]")
    assert t.rank == 0 and len(t.confidence) == 4 and all(0.97 < c <= 1 for c in t.confidence)


def test_falls_back_past_malformed_and_structurally_invalid_hypotheses():
    t = translate(("S <p0> Mv <w0>", -0.05), ("S <p0> S <p1> Mv <n0> dist <w0> Cr <n1> turns <n2> radius <w1> E <p1>", -0.06), (GOOD, -0.07))
    assert t.rank == 2 and t.tokens.startswith("[S: 38.7969")
    assert "lacks its dist" in t.rejected[0] and "exactly one start" in t.rejected[1]


def test_range_errors_are_final_no_other_reading_is_guessed():
    # hypothesis 1 says 0 turns (what the operator might have said); hypothesis 2 would "fix" it
    text = TEXT.replace("2 times", "0 times")
    with pytest.raises(TranslationError, match="turns 0 must be greater than 0"):
        translate((GOOD, -0.01), ("S <p0> Mv <n0> dist <w0> Cr single <n2> radius <w1> E <p1>", -0.02), text=text)


def test_unlikely_alternatives_are_not_taken():
    with pytest.raises(TranslationError, match="lacks its dist"):
        translate(("S <p0> Mv <w0>", -0.05), (GOOD, -1.5))


def test_reject_token_is_a_refusal():
    with pytest.raises(TranslationError, match="describes no mission"):
        translate(("REJECT", -0.01))


@pytest.mark.parametrize("text, message", [
    ("Hello, can you hear me?", "no start position"),
    ("@@@@ [[[ Tr: Sp: ]]] 42", "no start position"),
    ("", "empty"),
    ("   ", "empty"),
    (None, "expected text"),
    ("x" * 5000, "characters long"),
    ("start at N 38° 61.0', W 75° 09.2'", "bad coordinate"),
])
def test_refused_before_the_model(text, message):
    backend = ScriptedBackend((GOOD, -0.01))
    with pytest.raises(TranslationError, match=message):
        Translator(backend=backend).translate(text)
    assert backend.calls == 0


def test_confidence_takes_the_weakest_token_of_each_command():
    conf = command_confidence("S <p0> Mv <n0> dist south E <p1>".split(),
                              [-0.1, -0.2, -0.0, -2.0, -0.1, -0.1, -0.0, -0.05, -0.3])
    assert conf == pytest.approx([0.8187, 0.1353, 0.7408], abs=1e-4)


def test_impossible_outputs_are_banned_from_the_search():
    backend = ScriptedBackend((GOOD, -0.01))
    Translator(backend=backend).translate(TEXT)
    # the text holds 3 numbers, 2 positions and 2 direction words: <n3>, <n9>, <p2>, <w2> cannot
    # be right; words are left to validation (banning them all upset the beam search)
    assert backend.banned == {"<n3>", "<n9>", "<p2>", "<w2>"}


def test_a_reading_that_drops_a_value_is_not_taken():
    # 3 numbers said; the best reading uses only two of them
    with pytest.raises(TranslationError, match="the text says 30 but no command uses it"):
        translate(("S <p0> Cr <n1> turns <n2> radius <w1> E <p1>", -0.01))


def test_an_invented_return_to_start_is_not_taken():
    text = "start at 38.7969 N, 75.1538 W move south 30 m then circle cw 2 times at 10 m"
    with pytest.raises(TranslationError, match="does not say to return there"):
        translate(("S <p0> Mv <n0> dist <w0> Cr <n1> turns <n2> radius <w1> E <p0>", -0.01), text=text)
    ok = translate(("S <p0> Mv <n0> dist <w0> Cr <n1> turns <n2> radius <w1> E <p0>", -0.01),
                   text=text + " and return to the start")
    assert ok.tokens.endswith("[E: 38.7969, -75.1538]")


def test_a_reading_that_drops_a_compass_point_is_not_taken_but_filler_right_may_go_unused():
    text = "start at 38.7969 N, 75.1538 W move north east south and west 30 m each end at 38.7968 N, 75.1535 W"
    three_legs = "S <p0> Mv <n0> dist <w0> Mv <n0> dist <w2> Mv <n0> dist <w3> E <p1>"
    four_legs = "S <p0> Mv <n0> dist <w0> Mv <n0> dist <w1> Mv <n0> dist <w2> Mv <n0> dist <w3> E <p1>"
    with pytest.raises(TranslationError, match="the text says east but no command uses it"):
        translate((three_legs, -0.01), text=text)
    assert translate((three_legs, -0.01), (four_legs, -0.05), text=text).rank == 1
    said_right = "right " + text.replace(" north east south and west", " north")
    assert translate(("S <p0> Mv <n0> dist <w1> E <p1>", -0.01), text=said_right).tokens.startswith(
        "[S: 38.7969, -75.1538] [Mv: 0, 30")


def combined(*hyps, text=TEXT):
    return Translator(backend=ScriptedBackend(*hyps)).translate(text)


def test_readings_that_agree_are_not_doubted():
    t = combined((GOOD, -0.01))
    assert t.tokens.startswith("[S: 38.7969") and t.uncertain == []


def test_readings_that_differ_mark_the_commands_that_differ():
    # the model reads "5 m depth" as an altitude; the rule reader, sure of its reading, as a depth
    text = TEXT.replace("at 10 m", "at 10 m radius and 5 m depth")
    altitude = "S <p0> Mv <n0> dist <w0> Cr <n1> turns <n2> radius <n3> alt <w1> E <p1>"
    t = combined((altitude, -0.01), text=text)
    assert t.reader == "rules" and "[Cr: 2, 10, cw, d, 5]" in t.tokens
    assert [d.index for d in t.uncertain] == [2] and "[Cr: 2, 10, cw, a, 5]" in t.uncertain[0].reason


def test_a_sure_model_wins_over_a_rule_reading_that_guessed():
    # "at 10" has no unit: the rule reader guesses it is the radius and says so; the model is sure
    text = TEXT.replace("at 10 m", "at 10")
    t = combined((GOOD, -0.001), text=text)
    assert t.reader == "model" and "[Cr: 2, 10, cw, n, n]" in t.tokens


def test_only_one_reading_marks_every_command_between_start_and_end():
    t = combined(("S <p0> Mv <w0>", -0.05), text=TEXT)  # the model gives nothing valid
    assert t.reader == "rules" and [d.index for d in t.uncertain] == [1, 2]
    assert all("model found no reading" in d.reason for d in t.uncertain)


def test_a_length_without_its_unit_is_doubted_in_a_transcript_however_sure_both_readings_are():
    # "a fifty foot radius" heard as "fifty four radius": both readings agree on a radius of 54
    heard = ("start at thirty eight point seven nine six nine north seventy five point one five three eight west "
             "move south thirty meters then circle clockwise twice with a fifty four radius end at thirty eight "
             "point seven nine six eight north seventy five point one five three five west")
    t = combined((GOOD, -0.001), text=heard)
    assert "[Cr: 2, 54, cw, n, n]" in t.tokens and [d.index for d in t.uncertain] == [2]
    assert "54 has no unit" in t.uncertain[0].reason
    # typed with digits, the same reading is a shorthand's normal "radius 54": not doubted
    typed = combined((GOOD, -0.001), text=TEXT.replace("at 10 m", "radius 54"))
    assert "[Cr: 2, 54, cw, n, n]" in typed.tokens and typed.uncertain == []


def test_a_text_that_says_only_where_it_ends_is_refused_however_sure_the_model_is():
    # the model would read the one position as the start too; the rule reader knows it is the end
    text = "Go east 200 m from the pontoon and then come home to 38.7968 N, 75.1535 W."
    with pytest.raises(TranslationError, match="only position given is where the mission ends"):
        combined(("S <p0> Mv <n0> dist <w0> E <p0>", -0.01), text=text)
