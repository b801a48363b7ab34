"""Audio handling, end-of-utterance detection and the mission language model: no engine needed."""

import io
import math
import wave

import numpy as np
import pytest

from services.asr.audio import RATE_HZ, AudioError, Resampler, pcm16_to_mono, read_wav, resample, to_pcm16
from services.asr.endpoint import EndpointConfig, Endpointer
from services.asr.lm import arpa


def tone(freq_hz: float, seconds: float, rate: int, amp: float = 8000.0) -> np.ndarray:
    t = np.arange(int(seconds * rate)) / rate
    return (amp * np.sin(2 * np.pi * freq_hz * t)).astype(np.float32)


def peak_hz(x: np.ndarray, rate: int) -> float:
    spectrum = np.abs(np.fft.rfft(x * np.hanning(len(x))))
    return float(np.fft.rfftfreq(len(x), 1 / rate)[spectrum.argmax()])


@pytest.mark.parametrize("rate", [8000, 22050, 44100, 48000])
def test_resampling_keeps_the_pitch_and_the_length(rate):
    y = resample(tone(440, 1.0, rate), rate)
    assert len(y) == RATE_HZ
    assert abs(peak_hz(y, RATE_HZ) - 440) < 2


def level_db(x: np.ndarray, rate: int, freq_hz: float, amp: float = 8000.0) -> float:
    """Amplitude at one frequency (Blackman-windowed projection), in dB relative to ``amp``; the
    first and last 0.1 s (the filter's run-in) left out."""
    x = x[rate // 10: -rate // 10]
    w, t = np.blackman(len(x)), np.arange(len(x)) / rate
    a = np.abs(np.sum(x * w * np.exp(-2j * np.pi * freq_hz * t))) * 2 / w.sum()
    return 20 * math.log10(max(a, 1e-30) / amp)


def test_resampling_down_filters_what_16k_cannot_hold():
    y = resample(tone(11000, 2.0, 48000), 48000)  # above 8 kHz: would fold to 5 kHz unfiltered
    assert level_db(y, RATE_HZ, 5000) < -120  # measured -156 dB (the hand-written filter: -55)


def test_resampling_keeps_the_top_of_the_speech_band():
    y = resample(tone(7000, 2.0, 48000), 48000)
    assert abs(level_db(y, RATE_HZ, 7000)) < 0.1  # measured 0.00 dB (the hand-written filter: -3.9)
    y = resample(tone(7500, 2.0, 48000), 48000)
    assert level_db(y, RATE_HZ, 7500) > -1  # measured -0.43 dB (the hand-written filter: -10.5)


def test_resampling_up_makes_no_mirror_image():
    """8 kHz telephone audio to 16 kHz: a 3 kHz tone must not gain a twin at 8 - 3 = 5 kHz."""
    y = resample(tone(3000, 2.0, 8000), 8000)
    assert abs(level_db(y, RATE_HZ, 3000)) < 0.1  # measured 0.00 dB (hand-written: -3.2)
    assert level_db(y, RATE_HZ, 5000) < -120  # measured -144 dB (hand-written: -10.2)


def test_streaming_resampler_matches_the_whole_file_and_loses_nothing():
    x = tone(300, 2.0, 44100) + tone(1200, 2.0, 44100, 2000)
    whole = resample(x, 44100)
    r = Resampler(44100, 1)
    parts = [r.push(to_pcm16(x[i:i + 1234])) for i in range(0, len(x), 1234)] + [r.push(b"", flush=True)]
    y = np.concatenate(parts)
    assert abs(len(y) - len(whole)) <= 1
    n = min(len(y), len(whole)) - 200
    assert np.abs(y[200:n] - whole[200:n]).max() < 2  # pcm16 rounding only


def test_a_stream_goes_on_after_a_final_chunk():
    """The chunk that ends an utterance drains the filter; the next utterance starts afresh."""
    x = tone(440, 1.0, 8000)
    r = Resampler(8000, 1)
    first = np.concatenate([r.push(to_pcm16(x[:4000])), r.push(to_pcm16(x[4000:]), flush=True)])
    second = np.concatenate([r.push(to_pcm16(x[:4000])), r.push(to_pcm16(x[4000:]), flush=True)])
    assert abs(len(first) - RATE_HZ) <= 1 and len(second) == len(first)
    assert np.abs(first - second).max() < 1e-3


def test_stereo_is_mixed_and_odd_bytes_are_refused():
    left, right = np.full(100, 1000, np.int16), np.full(100, 3000, np.int16)
    inter = np.stack([left, right], axis=1).astype("<i2").tobytes()
    assert np.allclose(pcm16_to_mono(inter, 2), 2000)
    with pytest.raises(AudioError, match="whole number of 2-channel"):
        pcm16_to_mono(inter[:-1], 2)


@pytest.mark.parametrize("width", [1, 2, 3, 4])
def test_wav_files_of_every_integer_width_and_stereo(tmp_path, width):
    x = tone(500, 0.5, 22050, amp=0.5)
    full = {1: 127, 2: 32767, 3: 8388607, 4: 2147483647}[width]
    ints = np.round(x * full).astype(np.int64)
    stereo = np.stack([ints, ints], axis=1).ravel()
    if width == 1:
        raw = (stereo + 128).astype(np.uint8).tobytes()
    elif width == 3:
        raw = b"".join(int(v).to_bytes(3, "little", signed=True) for v in stereo)
    else:
        raw = stereo.astype({2: "<i2", 4: "<i4"}[width]).tobytes()
    path = tmp_path / f"w{width}.wav"
    with wave.open(str(path), "wb") as w:
        w.setnchannels(2)
        w.setsampwidth(width)
        w.setframerate(22050)
        w.writeframes(raw)
    y, rate = read_wav(path)
    assert rate == 22050 and len(y) == len(x)
    assert abs(peak_hz(y, rate) - 500) < 3 and 0.3 * 32767 < np.abs(y).max() < 0.6 * 32767


def test_bad_wav_files_are_named(tmp_path):
    with pytest.raises(AudioError, match="no such file"):
        read_wav(tmp_path / "absent.wav")
    bad = tmp_path / "bad.wav"
    bad.write_bytes(b"RIFF not really")
    with pytest.raises(AudioError, match="not a PCM WAV"):
        read_wav(bad)
    empty = tmp_path / "empty.wav"
    buf = io.BytesIO()
    with wave.open(buf, "wb") as w:
        w.setnchannels(1)
        w.setsampwidth(2)
        w.setframerate(16000)
    empty.write_bytes(buf.getvalue())
    with pytest.raises(AudioError, match="holds no audio"):
        read_wav(empty)


def speechlike(seconds: float) -> np.ndarray:
    """Syllables: 150 ms bursts with 60 ms gaps (a breath is not the end)."""
    rng = np.random.default_rng(0)
    out = []
    while sum(map(len, out)) < seconds * RATE_HZ:
        out.append(rng.normal(0, 3000, int(0.15 * RATE_HZ)).astype(np.float32))
        out.append(rng.normal(0, 30, int(0.06 * RATE_HZ)).astype(np.float32))
    return np.concatenate(out)[: int(seconds * RATE_HZ)]


def feed(ep: Endpointer, x: np.ndarray) -> list[float]:
    """Times (s) at which an utterance ended."""
    ends, step = [], RATE_HZ // 10
    for i in range(0, len(x), step):
        if ep.push(x[i:i + step]):
            ends.append((i + step) / RATE_HZ)
    return ends


def test_an_utterance_ends_after_the_silence_not_at_a_breath():
    noise = lambda s: np.random.default_rng(1).normal(0, 30, int(s * RATE_HZ)).astype(np.float32)
    x = np.concatenate([noise(0.5), speechlike(2.0), noise(0.4), speechlike(1.0), noise(1.5)])
    ends = feed(Endpointer(EndpointConfig(silence_s=0.8)), x)
    assert len(ends) == 1 and 3.9 + 0.8 <= ends[0] <= 3.9 + 1.0


def test_a_click_alone_is_not_an_utterance():
    x = np.zeros(int(2 * RATE_HZ), np.float32)
    x[1000:1400] = 20000  # 25 ms
    assert feed(Endpointer(), x) == []


def test_the_language_model_is_a_normalised_arpa_backoff_model():
    text = arpa([["go", "north", "ten", "meters"], ["go", "south", "ten", "meters"], ["go", "north", "five", "meters"]])
    lines = text.splitlines()
    assert lines[0] == "\\data\\" and lines[-1] == "\\end\\"
    grams: dict[int, dict[tuple, tuple[float, float]]] = {1: {}, 2: {}, 3: {}}
    n = 0
    for ln in lines:
        if ln.startswith("\\") and ln.endswith("-grams:"):
            n = int(ln[1])
        elif ln == "\\end\\":
            n = 0
        elif n and ln:
            parts = ln.split("\t")
            grams[n][tuple(parts[1].split())] = (10 ** float(parts[0]), 10 ** float(parts[2]) if len(parts) > 2 else 1.0)
    assert f"ngram 3={len(grams[3])}" in lines
    vocab = [g[0] for g in grams[1] if g[0] != "<s>"]

    def p(word, ctx):
        if ctx + (word,) in grams[len(ctx) + 1]:
            return grams[len(ctx) + 1][ctx + (word,)][0]
        back = grams[len(ctx)].get(ctx, (0, 1.0))[1] if ctx else 1.0
        return back * p(word, ctx[1:]) if ctx else grams[1].get((word,), (0, 0))[0]

    for ctx in [("go",), ("<s>", "go"), ("go", "north"), ("north",)]:
        assert abs(sum(p(w, ctx) for w in vocab) - 1) < 1e-3, ctx
    with pytest.raises(ValueError, match="no sentences"):
        arpa([])
