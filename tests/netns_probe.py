"""Probes the shore-link test runs inside a network namespace (``ip netns exec NS python -m
tests.netns_probe …``): each prints one JSON line and exits, so the test reads what happened on
that host without sharing its network.
"""

from __future__ import annotations

import argparse
import json
import sys
import threading
import urllib.error
import urllib.request
from pathlib import Path

from shared.bus import config_dict, to_zenoh
from shared.certs import Identity


class _Ident(Identity):
    """An identity whose password can be replaced (to show a wrong one is refused)."""

    def __init__(self, folder: Path, name: str, password: str | None) -> None:
        super().__init__(folder, name)
        object.__setattr__(self, "_password", password)

    def password(self) -> str:
        return self._password if self._password is not None else super().password()


def _config(args):
    data = config_dict("client", [args.endpoint], identity=_Ident(Path(args.certs), args.identity, args.password))
    data["connect"]["timeout_ms"] = int(args.timeout_s * 1000)
    return to_zenoh(data)


def http(args) -> dict:
    data = args.body.encode() if args.body else None
    req = urllib.request.Request(args.url, data=data, method=args.method, headers={"content-type": "application/json"})
    try:
        with urllib.request.urlopen(req, timeout=args.timeout_s) as r:
            return {"status": r.status, "body": json.loads(r.read() or b"null")}
    except urllib.error.HTTPError as exc:
        return {"status": exc.code, "body": json.loads(exc.read() or b"null")}
    except (urllib.error.URLError, OSError) as exc:
        return {"status": None, "error": str(exc)}


def connect(args) -> dict:
    import zenoh

    try:
        session = zenoh.open(_config(args))
    except zenoh.ZError as exc:
        return {"connected": False, "error": str(exc).splitlines()[0]}
    session.close()
    return {"connected": True}


def listen(args) -> dict:
    """Subscribe to ``key`` until ``until`` has arrived three times; report every key seen."""
    import zenoh

    session = zenoh.open(_config(args))
    seen: list[str] = []
    done = threading.Event()

    def on_sample(s) -> None:
        seen.append(str(s.key_expr))
        if seen.count(args.until) >= 3:
            done.set()

    sub = session.declare_subscriber(args.key, on_sample)
    print(json.dumps({"ready": True}), flush=True)
    got = done.wait(args.timeout_s)
    sub.undeclare()
    session.close()
    return {"seen": seen, "finished": got}


def publish(args) -> dict:
    """Round after round, put on each of ``keys`` and then on ``allowed``: whatever the router
    lets through arrives beside the allowed samples. (A publisher limited to its own keys is not
    told who subscribes, so it cannot wait for a match; it keeps going until the rounds end.)"""
    import zenoh

    session = zenoh.open(_config(args))
    pace = threading.Event()
    for _ in range(args.rounds):
        for key in args.keys:
            session.put(key, b"probe")
        session.put(args.allowed, b"probe")
        pace.wait(0.1)
    session.close()
    return {"rounds": args.rounds}


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="netns_probe")
    sub = p.add_subparsers(dest="cmd", required=True)
    h = sub.add_parser("http")
    h.add_argument("method")
    h.add_argument("url")
    h.add_argument("body", nargs="?")
    for name in ("connect", "listen", "publish"):
        q = sub.add_parser(name)
        q.add_argument("endpoint")
        q.add_argument("certs")
        q.add_argument("identity")
        q.add_argument("--password")
        if name == "listen":
            q.add_argument("key")
            q.add_argument("until")
        if name == "publish":
            q.add_argument("allowed")
            q.add_argument("keys", nargs="*")
            q.add_argument("--rounds", type=int, default=30)
    for q in sub.choices.values():
        q.add_argument("--timeout-s", type=float, default=10.0)
    args = p.parse_args(argv)
    out = {"http": http, "connect": connect, "listen": listen, "publish": publish}[args.cmd](args)
    print(json.dumps(out), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
