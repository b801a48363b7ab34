"""Text in, a validated mission (or a clear refusal) out.

Decoding is trusted only after the language core has parsed and validated it: the n-best list
is walked in score order and the first hypothesis that is well formed and valid wins. Two
guards keep the fallback from inventing a mission: a hypothesis whose values break a range rule
stops the walk (those values are what the operator said), and alternatives must score close
to the best one.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

from shared.language import Mission, print_command, print_mission, validate_mission

from .backends import Backend, load_backend
from .compact import SYMBOLS, CompactError, decode, target_vocabulary
from .errors import TranslationError
from .normalize import CoordinateError, Normalized, normalize
from .vocab import MAX_NUMBERS, MAX_PAIRS, MAX_SLOTS

DEFAULT_CHECKPOINT = Path(__file__).with_name("checkpoint")
_TARGETS = frozenset(target_vocabulary(MAX_NUMBERS, MAX_PAIRS, MAX_SLOTS))
MAX_TEXT_CHARS = 4000
NBEST = 5
# Alternatives further than this (in mean log-probability per token) below the best are not
# taken: at that distance the model itself did not believe them.
FALLBACK_MARGIN = 0.25


@dataclass
class Translation:
    tokens: str
    mission: Mission
    confidence: list[float]  # per command, 0..1: the least likely token of the command
    compact: list[str]
    rank: int  # which n-best hypothesis was taken (0 = the best)
    rejected: list[str] = field(default_factory=list)  # why better-scored hypotheses were passed over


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
                 device: str = "auto", nbest: int = NBEST) -> None:
        self.backend = load_backend(backend, checkpoint, device) if isinstance(backend, str) else backend
        self.nbest = nbest

    def _banned(self, norm: Normalized) -> list[str]:
        """Placeholders beyond the numbers, positions and direction words the text holds: they
        cannot be right. Only those: suppressing the ~500 input-only words as well (which the
        model never writes anyway) made both engines' beam searches lose the best hypothesis at
        beam widths 4–6 (measured: "move west 200 m at a depth of 8 m" came out with a bearing)."""
        allowed = set(target_vocabulary(len(norm.numbers), len(norm.coords), len(norm.slots)))
        return [t for t in self.backend.vocabulary if t in _TARGETS and t not in allowed]

    def translate(self, text: object) -> Translation:
        norm = prepare(text)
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


def describe_confidence(t: Translation) -> list[str]:
    return [f"{c:.2f} {print_command(cmd)}" for c, cmd in zip(t.confidence, t.mission.commands)]
