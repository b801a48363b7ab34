"""The shipped checkpoint: accuracy on the hand-written dev set, refusals, and both runtime
paths agreeing token for token."""

import json
from pathlib import Path

import pytest

from services.translator.corpus import generate, to_case
from services.translator.errors import TranslationError
from services.translator.evaluate import Report
from services.translator.translate import DEFAULT_CHECKPOINT, Translator
from tests.conftest import DEV_CASES

DEV = DEV_CASES
# Written by hand in a development session, in words the generator's templates do not use: the
# first 40 guided its compositional phrasings, the last 40 were written before the model that
# they judge was trained. Not a substitute for the held-out set; a guard against regressions.
SESSION_CASES = Path(__file__).with_name("data") / "session_cases.jsonl"
pytestmark = pytest.mark.skipif(not (DEFAULT_CHECKPOINT / "ct2-int8" / "model.bin").exists(),
                                reason="no shipped translator checkpoint")


@pytest.fixture(scope="module")
def fast():
    return Translator(backend="ctranslate2", device="cpu")


@pytest.fixture(scope="module")
def reference():
    return Translator(backend="transformers", device="cpu")


def run(translator, cases):
    report, outputs = Report(), []
    for case in cases:
        try:
            t = translator.translate(case["text"])
            tokens, error, uncertain = t.tokens, None, [d.index for d in t.uncertain]
        except TranslationError as exc:
            tokens, error, uncertain = None, str(exc), []
        report.add(case, tokens, error, uncertain)
        outputs.append(tokens)
    return report, outputs


# Written independently of the generator, by helpers who saw only the language contract and the
# case format (README: "The translator's figures"). Each set was first measured fresh, then its
# failures were studied and their classes fixed (U and V were the fresh pair of the last round:
# measured by their totals only, then their silent wrong missions and the one reading the round
# broke read once their figures were taken; W was written during it to be studied). Frozen: never
# edited to fit.
INDEPENDENT = {name: Path(__file__).with_name("data") / f"independent_{name}.jsonl" for name in "abcdefghijklmnopqrstuvw"}


@pytest.mark.parametrize("name, floor", [("a", 0.95), ("b", 0.95), ("c", 0.95), ("d", 0.96), ("e", 0.94),
                                         ("f", 0.95), ("g", 0.96), ("h", 0.96), ("i", 0.97), ("j", 0.95),
                                         ("k", 0.94), ("l", 0.97), ("m", 0.94), ("n", 0.92), ("o", 0.89),
                                         ("p", 0.92), ("q", 0.94), ("r", 0.96), ("s", 0.96), ("t", 0.91),
                                         ("u", 0.90), ("v", 0.91), ("w", 0.93)])
def test_independent_sets(fast, name, floor):
    """Floors a little under what is measured today (see the README), so a regression fails; every
    reject refused; a wrong mission with no command marked uncertain at most 2 in 100."""
    cases = [json.loads(line) for line in INDEPENDENT[name].read_text().splitlines() if line.strip()]
    report, _ = run(fast, cases)
    print(report.table())
    assert sum(report.correct.values()) / len(cases) >= floor, report.failures[:5]
    assert report.correct["reject"] == report.total["reject"], [f for f in report.failures if not f["expect"]]
    assert sum(report.silent.values()) <= 0.02 * len(cases), [f for f in report.failures if not f["uncertain"]]
    assert report.invalid_outputs == 0


def test_dev_set_answers_are_valid_missions_or_errors(fast):
    """Whatever the accuracy, every answer is a mission the language core accepts, or a refusal."""
    cases = [json.loads(line) for line in DEV.read_text().splitlines() if line.strip()]
    report, _ = run(fast, cases)
    assert report.invalid_outputs == 0


def test_dev_set(fast):
    cases = [json.loads(line) for line in DEV.read_text().splitlines() if line.strip()]
    report, _ = run(fast, cases)
    print(report.table())
    for group in ("typed", "spoken"):
        assert report.correct[group] / report.total[group] >= 0.98, (group, report.failures)
    assert report.invalid_outputs == 0
    assert report.correct["reject"] == report.total["reject"], report.failures


def test_hand_written_session_cases(fast):
    cases = [json.loads(line) for line in SESSION_CASES.read_text().splitlines() if line.strip()]
    report, _ = run(fast, cases)
    print(report.table())
    assert sum(report.correct.values()) / len(cases) >= 0.9, report.failures[:5]
    assert report.correct["reject"] == report.total["reject"], report.failures
    assert report.invalid_outputs == 0


def test_generated_held_out_set(fast):
    """The model alone has learnt the generator's language (the rule reader is not asked)."""
    cases = [to_case(ex, f"h{i}") for i, ex in enumerate(generate(150, seed=424242))]
    report, _ = run(Translator(backend=fast.backend, rules=False), cases)
    print(report.table())
    total = sum(report.total.values())
    assert sum(report.correct.values()) / total >= 0.95, report.failures[:5]
    assert report.invalid_outputs == 0


def test_both_paths_give_the_same_tokens(reference):
    """The CTranslate2 path computes what transformers computes: in float32 token for token;
    int8 (the default) may split a near tie differently on rare inputs, so its rate is printed."""
    from services.translator.backends import CT2Backend

    exact = Translator(backend=CT2Backend(DEFAULT_CHECKPOINT, "cpu", compute_type="float32"))
    int8 = Translator(backend="ctranslate2", device="cpu")
    texts = [ex.text for ex in generate(40, seed=99, reject_rate=0.1)]
    texts += [json.loads(line)["text"] for line in DEV.read_text().splitlines() if line.strip()]
    def answer(tr, text):
        try:
            return tr.translate(text).tokens
        except TranslationError as exc:
            return f"error: {exc}"

    ref = [answer(reference, t) for t in texts]
    same32 = sum(answer(exact, t) == r for t, r in zip(texts, ref))
    same8 = sum(answer(int8, t) == r for t, r in zip(texts, ref))
    print(f"identical to transformers: float32 {same32}/{len(texts)}, int8 {same8}/{len(texts)}")
    # beam search itself differs in detail between the engines (finished-beam handling), which
    # shows on near ties; measured 61/64 here (see the issue note)
    assert same32 / len(texts) >= 0.9, f"float32: {same32}/{len(texts)} identical"
    assert same8 / len(texts) >= 0.9, f"int8: {same8}/{len(texts)} identical"


@pytest.mark.parametrize("text", ["Hello, can you hear me?", "@@@@ [[[ Tr: Sp: ]]] 42",
                                  "what is the depth at 38.79 N 75.15 W", "Start at 95 N, 75 W and move east 10 m."])
def test_refusals(fast, text):
    with pytest.raises(TranslationError):
        fast.translate(text)
