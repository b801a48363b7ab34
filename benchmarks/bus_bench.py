"""Bus figures through a real Zenoh router on loopback, with in-process baselines from the same run.

- round trip of a translation-sized query (a typical mission's text out, its tokens back);
- pub/sub throughput of Draft-sized messages through the router;
- the recorder's sustained messages per second (MCAP writing, flushed as in service).
"""

from __future__ import annotations

import statistics
import sys
import tempfile
import threading
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import zenoh  # noqa: E402

from services.recorder.node import make_sink  # noqa: E402
from shared.bus import MemoryBus, MemoryHub, RawSample, ZenohBus, zenoh_config  # noqa: E402
from shared.codec import encode  # noqa: E402
from shared.messages import ServiceStatus, TranslateRequest, TranslateResult  # noqa: E402
from shared.recording import Recorder  # noqa: E402

TEXT = ("Start at 38.7969 N, 75.1538 W. Circle once clockwise with a radius of 10 m at an altitude of 1 m. "
        "Move south 30 m, then move south 10 m, then move south 100 m and track left for 100 m with a spacing "
        "of 14 m. End at 38.7968 N, 75.1535 W.")
TOKENS = ("[S: 38.7969, -75.1538] [Cr: 1, 10, cw, a, 1] [Mv: 180, 30, 1, n, n] [Mv: 180, 10, 1, n, n] "
          "[Mv: 180, 100, 1, n, n] [Tr: left, 14, 100, n, n] [E: 38.7968, -75.1535]")


def rtt(client, server, n: int) -> list[float]:
    server.serve(server.keys.translate("bench"), TranslateRequest,
                 lambda k, r: TranslateResult(translator="bench", model="echo", tokens=TOKENS))
    req = TranslateRequest(text=TEXT)
    for _ in range(20):
        client.request_one(client.keys.translate("bench"), req, TranslateResult)
    out = []
    for _ in range(n):
        t = time.perf_counter()
        client.request_one(client.keys.translate("bench"), req, TranslateResult)
        out.append(time.perf_counter() - t)
    return out


def throughput(pub, sub, n: int) -> float:
    done = threading.Event()
    count = [0]

    def on(_s) -> None:
        count[0] += 1
        if count[0] == n:
            done.set()

    sub.subscribe_raw(sub.keys.status("bench", "*"), on)
    data, enc = encode(ServiceStatus(service="bench", name="x", state="ready", detail="d" * 400))
    key = pub.keys.status("bench", "x")
    pub.publish_raw(key, data, enc)  # declare the publisher before timing
    count[0] = 0
    t = time.perf_counter()
    for _ in range(n):
        pub.publish_raw(key, data, enc)
    if not done.wait(30):
        print(f"  (only {count[0]} of {n} delivered)")
    return count[0] / (time.perf_counter() - t)


def recorder_rate(n: int) -> float:
    with tempfile.TemporaryDirectory() as d:
        rec = Recorder(Path(d) / "bench.mcap")
        sink = make_sink(rec, {})
        data, enc = encode(ServiceStatus(service="bench", name="x", state="ready", detail="d" * 400))
        t = time.perf_counter()
        for _ in range(n):
            sink(RawSample("w2w/local/status/bench/x", data, enc, time.time_ns()))
        rec.close()
        return n / (time.perf_counter() - t)


def main() -> None:
    with tempfile.TemporaryDirectory():
        import socket

        s = socket.socket()
        s.bind(("127.0.0.1", 0))
        ep = f"tcp/127.0.0.1:{s.getsockname()[1]}"
        s.close()
        router = zenoh.open(zenoh_config("router", listen=[ep]))
        a, b = ZenohBus.open("local", [ep]), ZenohBus.open("local", [ep])
        hub = MemoryHub()
        ma, mb = MemoryBus("local", hub), MemoryBus("local", hub)
        try:
            z = rtt(a, b, 500)
            m = rtt(ma, mb, 500)
            print(f"query round trip via router   p50 {statistics.median(z) * 1e3:.3f} ms  "
                  f"p95 {sorted(z)[int(0.95 * len(z))] * 1e3:.3f} ms")
            print(f"  in-process baseline         p50 {statistics.median(m) * 1e3:.3f} ms  "
                  f"(router adds {statistics.median(z) / statistics.median(m):.1f}x)")
            zt = throughput(a, b, 20000)
            mt = throughput(ma, mb, 20000)
            print(f"pub/sub via router            {zt:,.0f} msg/s (~0.5 KB each)")
            print(f"  in-process baseline         {mt:,.0f} msg/s ({zt / mt:.2f}x of it)")
            print(f"recorder sustained            {recorder_rate(20000):,.0f} msg/s written to MCAP")
        finally:
            for bus in (a, b, ma, mb):
                bus.close()
            router.close()


if __name__ == "__main__":
    main()
