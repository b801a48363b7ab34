"""Speech recognition speed: real-time factor and end-of-speech-to-final latency.

espeak-ng speaks the spoken cases of tests/data/dev.jsonl; each is streamed in 100 ms chunks
through a StreamRecognizer, followed by silence, as a microphone would send it. The baseline is
the same engine with its general model, measured in the same run.

    .venv/bin/python benchmarks/asr_bench.py [--cases N]
"""

from __future__ import annotations

import argparse
import json
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

import numpy as np  # noqa: E402

from services.asr.audio import RATE_HZ, read_wav, resample  # noqa: E402
from services.asr.endpoint import EndpointConfig  # noqa: E402
from services.asr.engines import PocketSphinxEngine  # noqa: E402
from services.asr.recognize import StreamRecognizer  # noqa: E402
from services.asr.vocabulary import LM_FILE  # noqa: E402


def speak_all(n: int, folder: Path) -> list[np.ndarray]:
    rows = [json.loads(ln) for ln in (ROOT / "tests" / "data" / "dev.jsonl").read_text().splitlines() if ln]
    out = []
    for i, r in enumerate([r for r in rows if r["style"] == "spoken"][:n]):
        wav = folder / f"{i}.wav"
        subprocess.run(["espeak-ng", "-v", "en-us", "-s", "150", "-w", str(wav), r["text"]], check=True)
        x, rate = read_wav(wav)
        out.append(resample(x, rate))
    return out


def run(engine, clips: list[np.ndarray], silence_s: float) -> dict:
    rtfs, latencies = [], []
    chunk = RATE_HZ // 10
    for k, x in enumerate(clips):
        rec = StreamRecognizer(f"b{k}", engine, EndpointConfig(silence_s=silence_s))
        audio = np.concatenate([x, np.zeros(int(2 * silence_s * RATE_HZ), np.float32)])
        speech_end = len(x) / RATE_HZ
        for i in range(0, len(audio), chunk):
            t0 = time.perf_counter()
            out = rec.push(audio[i:i + chunk])
            if any(t.final for t in out):
                # the final needs silence_s of audio after the speech, then this chunk's compute
                fed_s = (i + chunk) / RATE_HZ
                latencies.append((fed_s - speech_end) + (time.perf_counter() - t0))
                break
        rtfs.append(rec.timing.rtf)
        rec.close()
    return {"rtf_p50": statistics.median(rtfs), "latency_p50_s": statistics.median(latencies) if latencies else None,
            "latency_max_s": max(latencies) if latencies else None, "finals": len(latencies), "clips": len(clips)}


def stream_open_ms(engine, pooled: bool, n: int = 5) -> float:
    """How long a new stream waits for its decoder: a warm one from the pool, or a fresh one."""
    times = []
    for _ in range(n):
        t0 = time.perf_counter()
        stream = engine.open_stream() if pooled else engine._new_decoder()
        times.append((time.perf_counter() - t0) * 1000)
        if pooled:
            stream.close()
    return statistics.median(times)


def main() -> int:
    p = argparse.ArgumentParser()
    p.add_argument("--cases", type=int, default=8)
    p.add_argument("--silence-s", type=float, default=0.8)
    args = p.parse_args()
    if shutil.which("espeak-ng") is None:
        print("espeak-ng is needed to make the speech: apt install espeak-ng", file=sys.stderr)
        return 2
    with tempfile.TemporaryDirectory() as tmp:
        clips = speak_all(args.cases, Path(tmp))
    total_s = sum(len(c) for c in clips) / RATE_HZ
    print(f"{len(clips)} utterances, {total_s:.1f} s of speech, silence to end an utterance {args.silence_s} s")
    base = run(PocketSphinxEngine(), clips, args.silence_s)
    vocab = run(PocketSphinxEngine(LM_FILE), clips, args.silence_s)
    for name, r in (("pocketsphinx general English (baseline)", base), ("pocketsphinx mission vocabulary", vocab)):
        print(f"{name:<42} RTF p50 {r['rtf_p50']:.3f}   end of speech to final p50 {r['latency_p50_s']:.2f} s"
              f" (max {r['latency_max_s']:.2f} s, {r['finals']}/{r['clips']} finals)")
    print(f"rtf ratio (vocabulary / baseline) {vocab['rtf_p50'] / base['rtf_p50']:.2f}")
    engine = PocketSphinxEngine(LM_FILE)
    fresh, pooled = stream_open_ms(engine, pooled=False), stream_open_ms(engine, pooled=True)
    print(f"new stream ready: fresh decoder (baseline) p50 {fresh:.0f} ms, from the pool p50 {pooled * 1000:.0f} µs"
          f"  ratio {pooled / fresh:.2e}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
