"""Text in, a validated mission (or a clear refusal) out.

Decoding is trusted only after the language core has parsed and validated it: the n-best list
is walked in score order and the first hypothesis that is well formed and valid wins. Two
guards keep the fallback from inventing a mission: a hypothesis whose values break a range rule
stops the walk (those values are what the operator said), and alternatives must score close
to the best one.
"""

from __future__ import annotations

import difflib
import math
from dataclasses import dataclass, field
from pathlib import Path

from shared.language import Mission, print_command, print_mission, validate_mission

from .backends import Backend, load_backend
from .compact import SYMBOLS, CompactError, decode, target_vocabulary
from .errors import NoStartError, TranslationError
from . import rules
from .evaluate import commands_equal, comparable_commands, missions_match
from .normalize import CoordinateError, Normalized, normalize
from .slips import heard_doubts, repair
from .vocab import MAX_NUMBERS, MAX_PAIRS, MAX_SLOTS

DEFAULT_CHECKPOINT = Path(__file__).with_name("checkpoint")
_TARGETS = frozenset(target_vocabulary(MAX_NUMBERS, MAX_PAIRS, MAX_SLOTS))
MAX_TEXT_CHARS = 4000
NBEST = 5
# Alternatives further than this (in mean log-probability per token) below the best are not
# taken: at that distance the model itself did not believe them.
FALLBACK_MARGIN = 0.25


# A command the model gave less than this probability (its least likely token) is marked uncertain.
LOW_CONFIDENCE = 0.5
# ... and one it gave at least this is one the model is sure of.
SURE = 0.9


@dataclass(frozen=True)
class Doubt:
    """A command the translator is not sure of, and why (0-based command index)."""

    index: int
    reason: str


@dataclass
class Translation:
    tokens: str
    mission: Mission
    confidence: list[float]  # per command, 0..1: the least likely token of the command
    compact: list[str]
    rank: int  # which n-best hypothesis was taken (0 = the best)
    rejected: list[str] = field(default_factory=list)  # why better-scored hypotheses were passed over
    uncertain: list[Doubt] = field(default_factory=list)  # commands an operator must confirm
    reader: str = "model"  # which reading was taken: "model" or "rules"


def check_text(text: object) -> str:
    if not isinstance(text, str):
        raise TranslationError(f"expected text, got {type(text).__name__}")
    stripped = text.strip()
    if not stripped:
        raise TranslationError("the text is empty: describe a mission, e.g. 'start at 38.7969 N, 75.1538 W …'")
    if len(stripped) > MAX_TEXT_CHARS:
        raise TranslationError(f"the text is {len(stripped)} characters long; at most {MAX_TEXT_CHARS} are accepted")
    return stripped


def prepare(text: object) -> Normalized:
    """Normalise and refuse what cannot be a mission before any model runs."""
    stripped = check_text(text)
    try:
        norm = normalize(stripped)
    except CoordinateError as exc:
        raise TranslationError(f"bad coordinate: {exc}") from None
    if not norm.coords:
        raise TranslationError("no start position found: a mission starts at a coordinate, "
                               "e.g. 'start at 38.7969 N, 75.1538 W'")
    if len(norm.numbers) > MAX_NUMBERS or len(norm.coords) > MAX_PAIRS or len(norm.slots) > MAX_SLOTS:
        raise TranslationError(f"too many values in one mission ({len(norm.numbers)} numbers, {len(norm.coords)} "
                               f"positions, {len(norm.slots)} directions; at most {MAX_NUMBERS}, {MAX_PAIRS} and "
                               f"{MAX_SLOTS}): split it into shorter missions")
    return norm


_RETURN_WORDS = {"return", "returning", "back", "started", "home"}
_FILLER_SLOTS = {"left", "right"}


def unaccounted(compact: list[str], mission: Mission, norm: Normalized) -> str | None:
    """Why a reading does not account for what the operator said, or None.

    Every number said must be used, except a count ("three circles of 10, 20 and 30 m": 3
    commands of one kind) or a one ("do one circle"); so must every compass point and turn
    direction; and the end may reuse the start's position only when the text says so ("return
    to the start"). A reading that drops a value or invents an end is a guess, whatever its score."""
    used = {int(t[2:-1]) for t in compact if t.startswith("<n")}
    kinds = [c.kind for c in mission.commands]
    for k, v in enumerate(norm.numbers):
        if k in used:
            continue
        if v == 1 or (v == int(v) and 2 <= v <= 14 and max(kinds.count(x) for x in set(kinds)) >= v):
            continue
        return f"the text says {v:g} but no command uses it"
    used_w = {int(t[2:-1]) for t in compact if t.startswith("<w")}
    for k, w in enumerate(norm.slots):
        # "right" is filler as often as a side ("right, start at …"); a compass point or a turn
        # direction left over means a leg or a circle was dropped
        if k not in used_w and w not in _FILLER_SLOTS:
            return f"the text says {w} but no command uses it"
    pairs = [t for t in compact if t.startswith("<p")]
    if len(pairs) >= 2 and pairs[-1] == pairs[0]:
        words = set(norm.words)
        said = words & _RETURN_WORDS or any(a == "the" and b.startswith("start")
                                            for a, b in zip(norm.words, norm.words[1:]))
        if not said:
            return "the end reuses the start position, but the text does not say to return there"
    return None


def command_confidence(compact: list[str], logprobs: list[float]) -> list[float]:
    """Per command, the probability of its least likely token (EOS counts towards the last)."""
    spans: list[list[float]] = []
    for tok, lp in zip(compact, logprobs):
        if tok in SYMBOLS or not spans:
            spans.append([])
        spans[-1].append(lp)
    if len(logprobs) > len(compact) and spans:
        spans[-1].extend(logprobs[len(compact):])
    return [round(math.exp(min(s)), 4) for s in spans]


class Translator:
    def __init__(self, backend: Backend | str = "ctranslate2", checkpoint: Path = DEFAULT_CHECKPOINT,
                 device: str = "auto", nbest: int = NBEST, rules: bool = True) -> None:
        self.backend = load_backend(backend, checkpoint, device) if isinstance(backend, str) else backend
        self.nbest = nbest
        self.rules = rules  # compare with the rule reading (off: the model alone, as in the paper)

    def _banned(self, norm: Normalized) -> list[str]:
        """Placeholders beyond the numbers, positions and direction words the text holds: they
        cannot be right. Only those: suppressing the ~500 input-only words as well (which the
        model never writes anyway) made both engines' beam searches lose the best hypothesis at
        beam widths 4–6 (measured: "move west 200 m at a depth of 8 m" came out with a bearing)."""
        allowed = set(target_vocabulary(len(norm.numbers), len(norm.coords), len(norm.slots)))
        return [t for t in self.backend.vocabulary if t in _TARGETS and t not in allowed]

    def translate(self, text: object, from_speech: bool = False) -> Translation:
        """The mission in ``text``; ``from_speech``: the text is a speech recogniser's transcript, and
        every command with a value recognisers mishear is marked for the speaker to confirm."""
        t = self._read(text)
        if from_speech:
            t.uncertain = _merge_doubts(t.uncertain, [Doubt(i, why) for i, why in heard_doubts(t.mission, repair(str(text)))])
        return t

    def _read(self, text: object) -> Translation:
        """Both readings of the text, compared. Where they agree the mission is taken, with the rule
        reader's guesses marked unless the model is sure too; where they differ, the rule reading
        is taken (it wins on text unlike the generator's, measured on the independent sets) unless
        it guessed and the model is sure, and every command that differs is marked uncertain.
        Refused only when neither reading is a mission."""
        norm = prepare(text)
        try:
            model = self.read_model(norm)
        except TranslationError as exc:
            model, model_error = None, str(exc)
        if not self.rules:
            if model is None:
                raise TranslationError(model_error)
            model.uncertain = _low_confidence(model)
            return model
        try:
            reading = rules.read(norm)
        except NoStartError:
            raise  # where it ends is said and where it starts is not: no reading may invent the start
        except TranslationError as exc:
            reading, rules_error = None, str(exc)
        if reading is not None:
            errors = [i for i in validate_mission(reading.mission) if i.level == "error"]
            if errors:
                if model is None or any(e.code.startswith("RANGE_") for e in errors):
                    # the operator said these values: no other reading may stand in for them
                    raise TranslationError(f"no valid mission in this text: {errors[0].message}")
                reading, rules_error = None, errors[0].message
        if model is None and reading is None:
            raise TranslationError(model_error)
        if reading is None:
            model.uncertain = _merge_doubts(_low_confidence(model),
                                            [Doubt(i, f"only the model found this reading ({rules_error})")
                                             for i in range(1, len(model.mission.commands) - 1)])
            return model
        doubts = [Doubt(i, why) for i, why in sorted(reading.doubts.items())]
        # a transcript says every number in words and its unit with it: a length without its unit
        # there is how a slip looks ("a fifty foot radius" heard "fifty four radius"), however sure
        # both readings are; in typed text ("r20", "spacing 20") it is normal
        heard = [Doubt(i, why) for i, why in sorted(reading.unitless.items())] if not any(
            ch.isdigit() for ch in str(text)) else []
        if model is None:
            doubts = _merge_doubts(doubts, [Doubt(i, "the model found no reading of this text")
                                            for i in range(1, len(reading.mission.commands) - 1)])
            return Translation(tokens=print_mission(reading.mission), mission=reading.mission, confidence=[],
                               compact=[], rank=-1, rejected=[model_error], uncertain=doubts, reader="rules")
        if missions_match(reading.mission, model.mission):
            sure = min(model.confidence, default=0) >= SURE
            model.uncertain = _merge_doubts([] if sure else doubts, _low_confidence(model), heard)
            return model
        # They differ. A rule reading with no doubt of its own is right far more often than the model
        # on text unlike the generator's; one that had to guess loses to a model that is sure.
        if reading.guessed() and min(model.confidence, default=0) >= SURE:
            model.uncertain = _merge_doubts(_differences(model.mission, reading.mission, "the rule reader"),
                                            _low_confidence(model))
            return model
        doubts = _merge_doubts(doubts, _differences(reading.mission, model.mission, "the model"), heard)
        return Translation(tokens=print_mission(reading.mission), mission=reading.mission, confidence=[],
                           compact=model.compact, rank=model.rank, rejected=model.rejected, uncertain=doubts,
                           reader="rules")

    def read_model(self, norm: Normalized) -> Translation:
        """The model's reading: the best n-best hypothesis that decodes, accounts for the text and
        validates (see the module doc)."""
        max_len = min(512, 8 + 3 * len(norm.words))
        hyps = self.backend.nbest(norm.words, self.nbest, max_len, self._banned(norm))
        rejected: list[str] = []
        best = hyps[0].score if hyps else -math.inf
        for rank, hyp in enumerate(hyps):
            if rank and hyp.score < best - FALLBACK_MARGIN:
                break
            try:
                mission = decode(hyp.tokens, norm)
            except CompactError as exc:
                rejected.append(f"hypothesis {rank + 1}: {exc}")
                continue
            gap = unaccounted(hyp.tokens, mission, norm)
            if gap is not None:
                rejected.append(f"hypothesis {rank + 1}: {gap}")
                continue
            errors = [i for i in validate_mission(mission) if i.level == "error"]
            if errors:
                rejected.append(f"hypothesis {rank + 1}: {errors[0].message}")
                if any(e.code.startswith("RANGE_") for e in errors):
                    break  # the operator said these values; another reading would be a guess
                continue
            logprobs = self.backend.token_logprobs(norm.words, hyp.tokens)
            return Translation(tokens=print_mission(mission), mission=mission,
                               confidence=command_confidence(hyp.tokens, logprobs),
                               compact=hyp.tokens, rank=rank, rejected=rejected)
        reason = rejected[0].split(": ", 1)[1] if rejected else "the model produced no output"
        raise TranslationError(f"no valid mission in this text: {reason}")


def _low_confidence(t: Translation) -> list[Doubt]:
    return [Doubt(i, f"the model is unsure ({c:.0%})") for i, c in enumerate(t.confidence) if c < LOW_CONFIDENCE]


def _merge_doubts(*lists: list[Doubt]) -> list[Doubt]:
    """One doubt per command, reasons joined, in command order."""
    by: dict[int, list[str]] = {}
    for d in [d for ds in lists for d in ds]:
        by.setdefault(d.index, [])
        if d.reason not in by[d.index]:
            by[d.index].append(d.reason)
    return [Doubt(i, "; ".join(r)) for i, r in sorted(by.items())]


def _differences(taken: Mission, other: Mission, who: str) -> list[Doubt]:
    """The commands of ``taken`` that ``other`` reads differently, aligned command by command."""
    a, b = comparable_commands(taken), comparable_commands(other)
    sm = difflib.SequenceMatcher(a=[c["kind"] for c in a], b=[c["kind"] for c in b], autojunk=False)
    out = []
    for op, i1, i2, j1, j2 in sm.get_opcodes():
        theirs = " ".join(print_command(c) for c in other.commands[j1:j2])
        if op == "equal":
            out += [Doubt(k, f"{who} reads it as {print_command(other.commands[j1 + k - i1])}")
                    for k in range(i1, i2) if not commands_equal(a[k], b[j1 + k - i1])]
        elif op == "replace":
            out += [Doubt(k, f"{who} reads {theirs} here") for k in range(i1, i2)]
        elif op == "delete":
            out += [Doubt(k, f"{who} does not read this command") for k in range(i1, i2)]
        else:  # the model reads a command more, between two of ours: both neighbours are in doubt
            out += [Doubt(k, f"{who} reads {theirs} next to it") for k in {max(0, i1 - 1), min(i1, len(a) - 1)}]
    return out


def describe_confidence(t: Translation) -> list[str]:
    return [f"{c:.2f} {print_command(cmd)}" for c, cmd in zip(t.confidence, t.mission.commands)]
