"""Scoring translations the way the evaluation cases' format defines (the cases in ``tests/data``),
plus the paper's measures, and the wrong missions that came back with no command marked uncertain.

A mission is correct when its commands equal an expected one field by field: coordinates within
1.5e-4°, bearings within 0.6°, other numbers within max(0.011, 0.6 %); a depth or altitude equal
to the one already in force counts as no change, and an ``Az`` followed by a move that says no z is
that move at the new z — the contract's two encodings of one plan (§1: ``[Az: a, 2] [Mv: 180, 60,
1, n, n]`` and ``[Mv: 180, 60, 1, a, 2]`` are both correct).
"""

from __future__ import annotations

import difflib
from collections import Counter, defaultdict
from dataclasses import dataclass, field

from shared.language import COMMANDS, Mission, parse_mission

COORD_TOL_DEG = 1.5e-4
BEARING_TOL_DEG = 0.6


def _close(a, b, field_name: str) -> bool:
    if a is None or b is None or isinstance(a, str) or isinstance(b, str):
        return a == b
    if field_name in ("lat_deg", "lon_deg"):
        return abs(a - b) <= COORD_TOL_DEG
    if field_name == "bearing_deg":
        return abs((a - b + 180) % 360 - 180) <= BEARING_TOL_DEG
    return abs(a - b) <= max(0.011, 0.006 * abs(b))


def comparable_commands(m: Mission) -> list[dict]:
    """Commands as dicts, with z that repeats the z in force replaced by no change, and an ``Az``
    folded into the move after it when that move says no z of its own."""
    folded: list[dict] = []
    for c in m.commands:
        d = c.model_dump()
        if folded and folded[-1]["kind"] == "Az" and d["kind"] == "Mv" and d["z_mode"] == "n":
            adjust = folded.pop()
            d["z_mode"], d["z_m"] = adjust["z_mode"], adjust["z_m"]
        folded.append(d)
    z = ("d", 0.0)
    out = []
    for d in folded:
        if d["kind"] == "Az":
            z = (d["z_mode"], d["z_m"])
        elif d.get("z_mode", "n") != "n":
            if d["z_mode"] == z[0] and _close(d["z_m"], z[1], "z_m"):
                d["z_mode"], d["z_m"] = "n", None
            else:
                z = (d["z_mode"], d["z_m"])
        out.append(d)
    return out


def commands_equal(a: dict, b: dict) -> bool:
    return a.keys() == b.keys() and all(_close(a[k], b[k], k) for k in a)


def missions_match(pred: Mission, expected: Mission) -> bool:
    p, e = comparable_commands(pred), comparable_commands(expected)
    return len(p) == len(e) and all(commands_equal(x, y) for x, y in zip(p, e))


@dataclass
class Report:
    total: Counter = field(default_factory=Counter)
    correct: Counter = field(default_factory=Counter)
    invalid_outputs: int = 0  # neither a valid mission nor an error: must stay 0
    per_command: dict = field(default_factory=lambda: defaultdict(Counter))
    hyps: list[str] = field(default_factory=list)
    refs: list[str] = field(default_factory=list)
    failures: list[dict] = field(default_factory=list)
    wrong: Counter = field(default_factory=Counter)  # a mission came back that is not an answer
    silent: Counter = field(default_factory=Counter)  # ... with no command marked uncertain
    flagged_right: int = 0  # right missions with a command marked uncertain (operator's extra work)

    def add(self, case: dict, tokens: str | None, error: str | None, uncertain: list | None = None) -> None:
        group = "reject" if case["kind"] == "reject" else case["style"]
        self.total[group] += 1
        expects = [parse_mission(e) for e in case["expect"]]
        if tokens is None:
            ok = not expects
        else:
            try:
                pred = parse_mission(tokens)
            except ValueError:
                self.invalid_outputs += 1
                pred = None
            ok = pred is not None and any(missions_match(pred, e) for e in expects)
            if expects and pred is not None:
                self._command_classes(pred, expects[0])
                self.hyps.append(tokens)
                self.refs.append(case["expect"][0])
        if tokens is None and expects:
            for c in expects[0].commands:
                self.per_command[c.kind]["missed"] += 1
                self.per_command[c.kind]["total"] += 1
            self.hyps.append("")
            self.refs.append(case["expect"][0])
        if ok:
            self.correct[group] += 1
            self.flagged_right += bool(tokens is not None and uncertain)
        else:
            if tokens is not None:
                self.wrong[group] += 1
                self.silent[group] += not uncertain
            self.failures.append({"id": case.get("id"), "text": case["text"], "got": tokens or f"error: {error}",
                                  "expect": case["expect"], "uncertain": uncertain or []})

    def _command_classes(self, pred: Mission, exp: Mission) -> None:
        p, e = comparable_commands(pred), comparable_commands(exp)
        sm = difflib.SequenceMatcher(a=[c["kind"] for c in e], b=[c["kind"] for c in p], autojunk=False)
        for op, i1, i2, j1, j2 in sm.get_opcodes():
            if op == "equal":
                for x, y in zip(e[i1:i2], p[j1:j2]):
                    self.per_command[x["kind"]]["total"] += 1
                    self.per_command[x["kind"]]["correct" if commands_equal(y, x) else "erroneous"] += 1
            else:
                pairs = min(i2 - i1, j2 - j1) if op == "replace" else 0
                for x in e[i1:i2]:
                    self.per_command[x["kind"]]["total"] += 1
                for k, x in enumerate(e[i1:i2]):
                    self.per_command[x["kind"]]["erroneous" if k < pairs else "missed"] += 1
                for y in p[j1 + pairs:j2]:
                    self.per_command[y["kind"]]["hallucinated"] += 1

    def bleu(self) -> float | None:
        if not self.refs:
            return None
        import sacrebleu

        return sacrebleu.corpus_bleu(self.hyps, [self.refs]).score / 100

    def table(self) -> str:
        lines = ["group      cases  exact  wrong  silent", "---------- ----- ------ ------ -------"]
        known = ("typed", "spoken", "shorthand", "narrative", "list", "reject")
        for g in [*known, *sorted(set(self.total) - set(known))]:
            if self.total[g]:
                lines.append(f"{g:<10} {self.total[g]:>5} {100 * self.correct[g] / self.total[g]:5.1f}% "
                             f"{self.wrong[g]:>6} {self.silent[g]:>7}")
        n, c = sum(self.total.values()), sum(self.correct.values())
        lines.append(f"{'all':<10} {n:>5} {100 * c / max(1, n):5.1f}% {sum(self.wrong.values()):>6} "
                     f"{sum(self.silent.values()):>7}")
        lines.append(f"right missions with a command marked uncertain: {self.flagged_right}")
        lines += ["", "command  total correct erroneous missed hallucinated", "------- ------ ------- --------- ------ ------------"]
        for kind in COMMANDS:
            s = self.per_command.get(kind)
            if s:
                lines.append(f"{kind:<7} {s['total']:>6} {s['correct']:>7} {s['erroneous']:>9} {s['missed']:>6} {s['hallucinated']:>12}")
        bleu = self.bleu()
        lines += ["", f"BLEU (sacrebleu, canonical tokens): {bleu:.3f}" if bleu is not None else "BLEU: no mission cases",
                  "METEOR: not computed (it needs WordNet data, which cannot be downloaded here)",
                  f"outputs neither valid nor an error: {self.invalid_outputs}"]
        return "\n".join(lines)
