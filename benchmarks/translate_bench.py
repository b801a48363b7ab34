"""Translation latency: the CTranslate2 int8 fast path against transformers generate.

Same checkpoint, same inputs (generated 6-command missions, typed and spoken), same n-best
decoding and validation; transformers on 2 threads, CTranslate2 on 1. Prints p50/p95 per path
and last a line ``speedup X.X`` (transformers p50 / fast-path p50).
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from services.translator.corpus import generate  # noqa: E402
from services.translator.errors import TranslationError  # noqa: E402
from services.translator.translate import Translator  # noqa: E402


def inputs(n: int, commands: int = 6) -> list[str]:
    out = []
    for ex in generate(20 * n, seed=777, reject_rate=0.0):
        if ex.mission is not None and len(ex.mission.commands) == commands:
            out.append(ex.text)
            if len(out) == n:
                break
    return out


def measure(translator: Translator, texts: list[str], repeat: int) -> tuple[list[float], int]:
    for t in texts[:3]:  # warm-up: first calls allocate
        try:
            translator.translate(t)
        except TranslationError:
            pass
    times, ok = [], 0
    for _ in range(repeat):
        for t in texts:
            start = time.perf_counter()
            try:
                translator.translate(t)
                ok += 1
            except TranslationError:
                pass
            times.append(time.perf_counter() - start)
    return times, ok


def pct(values: list[float], q: float) -> float:
    s = sorted(values)
    return s[min(len(s) - 1, int(q * len(s)))]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--n", type=int, default=40, help="number of missions")
    ap.add_argument("--repeat", type=int, default=2)
    args = ap.parse_args()
    texts = inputs(args.n)
    print(f"inputs: {len(texts)} generated 6-command missions, {args.repeat} passes")
    results = {}
    for name, threads in (("transformers", "2"), ("ctranslate2", "1")):
        import os

        os.environ["W2W_TRANSLATOR_THREADS"] = threads
        tr = Translator(backend=name, device="cpu")
        times, ok = measure(tr, texts, args.repeat)
        p50, p95 = statistics.median(times) * 1000, pct(times, 0.95) * 1000
        results[name] = p50
        print(f"{name:<13} threads {threads}  p50 {p50:6.1f} ms  p95 {p95:6.1f} ms  valid {ok}/{len(times)}")
    print(f"speedup {results['transformers'] / results['ctranslate2']:.1f}")


if __name__ == "__main__":
    main()
