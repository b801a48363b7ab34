"""A small n-gram language model of what operators say, in ARPA format.

Built from the translator's corpus generator (spoken style), it biases a recogniser towards
mission phrasing: "eighty point six west" is likely, "a teen point sick whist" is not. Absolute
discounting with back-off, the weights computed so each context's probabilities sum to one.
"""

from __future__ import annotations

import math
from collections import Counter, defaultdict
from typing import Iterable

BOS, EOS = "<s>", "</s>"
DISCOUNT = 0.7


def _ngrams(sentences: list[list[str]], order: int) -> list[Counter]:
    counts = [Counter() for _ in range(order)]
    for words in sentences:
        seq = [BOS, *words, EOS]
        for n in range(1, order + 1):
            for i in range(len(seq) - n + 1):
                gram = tuple(seq[i:i + n])
                if n == 1 and gram == (BOS,):
                    continue
                counts[n - 1][gram] += 1
    return counts


def arpa(sentences: Iterable[list[str]], order: int = 3, discount: float = DISCOUNT) -> str:
    """The ARPA text of an ``order``-gram model of ``sentences`` (lists of words)."""
    sents = [s for s in sentences if s]
    if not sents:
        raise ValueError("no sentences to build a language model from")
    counts = _ngrams(sents, order)
    total = sum(counts[0].values())
    prob: list[dict[tuple, float]] = [dict() for _ in range(order)]
    prob[0] = {g: c / total for g, c in counts[0].items()}
    prob[0][(BOS,)] = 0.0  # never predicted; present so it can be a context
    for n in range(2, order + 1):
        ctx_total: dict[tuple, int] = defaultdict(int)
        for g, c in counts[n - 1].items():
            ctx_total[g[:-1]] += c
        prob[n - 1] = {g: max(c - discount, 0.0) / ctx_total[g[:-1]] + 1e-12 for g, c in counts[n - 1].items()}

    backoff: list[dict[tuple, float]] = [dict() for _ in range(order)]
    for n in range(1, order):
        seen: dict[tuple, list[tuple]] = defaultdict(list)
        for g in prob[n]:
            seen[g[:-1]].append(g)
        for ctx, grams in seen.items():
            if len(ctx) != n:
                continue
            left = 1.0 - sum(prob[n][g] for g in grams)
            shorter = 1.0 - sum(_p_backed(prob, backoff, g[1:]) for g in grams)
            backoff[n - 1][ctx] = left / shorter if shorter > 1e-9 else 1.0

    lines = ["\\data\\"] + [f"ngram {n}={len(prob[n - 1])}" for n in range(1, order + 1)] + [""]
    for n in range(1, order + 1):
        lines.append(f"\\{n}-grams:")
        for g in sorted(prob[n - 1]):
            p = prob[n - 1][g]
            lp = -99.0 if p <= 0 else math.log10(p)
            row = f"{lp:.4f}\t{' '.join(g)}"
            if n < order:
                b = backoff[n - 1].get(g)
                if b is not None:
                    row += f"\t{math.log10(max(b, 1e-12)):.4f}"
            lines.append(row)
        lines.append("")
    lines.append("\\end\\")
    return "\n".join(lines) + "\n"


def _p_backed(prob, backoff, g: tuple) -> float:
    """p(last word | context) under the back-off model, for the weights' normalisation."""
    n = len(g)
    if g in prob[n - 1]:
        return prob[n - 1][g]
    if n == 1:
        return 0.0
    return backoff[n - 2].get(g[:-1], 1.0) * _p_backed(prob, backoff, g[1:])
