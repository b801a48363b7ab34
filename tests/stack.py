"""Start the real system as processes on free loopback ports, for integration tests."""

from __future__ import annotations

import json
import socket
import urllib.error
import urllib.request
from pathlib import Path

from services.launcher import Launcher, Stack


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class RunningStack:
    def __init__(self, tmp: Path, translators=("default",), vessel="itest", env: dict[str, str] | None = None,
                 profile=None) -> None:
        self.stack = Stack(endpoint=f"tcp/127.0.0.1:{free_port()}", vessel=vessel, ui_port=free_port(),
                           recordings=tmp / "recordings", state=tmp / "state", translators=list(translators),
                           extra_env=env or {}, profile=profile)
        self.launcher = Launcher(self.stack, start_timeout_s=90)
        self.base = f"http://127.0.0.1:{self.stack.ui_port}"

    def __enter__(self) -> "RunningStack":
        try:
            self.launcher.start()
        except BaseException:
            self.launcher.stop()
            raise
        return self

    def __exit__(self, *exc) -> None:
        self.launcher.stop()

    def call(self, method: str, path: str, body: dict | None = None, timeout: float = 30) -> tuple[int, dict]:
        data = json.dumps(body).encode() if body is not None else None
        req = urllib.request.Request(self.base + path, data=data, method=method,
                                     headers={"content-type": "application/json"})
        try:
            with urllib.request.urlopen(req, timeout=timeout) as r:
                return r.status, json.loads(r.read())
        except urllib.error.HTTPError as e:
            return e.code, json.loads(e.read() or b"{}")

    def recording(self) -> Path:
        files = sorted(self.stack.recordings.glob("*.mcap"))
        assert files, "the recorder wrote no file"
        return files[-1]

    def process(self, key: str):
        return next(p for k, p in self.launcher.children if k == key)
