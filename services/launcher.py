"""``w2w run``: the whole system as plain processes on one machine, started in order, each one
waited for on the bus (liveliness), all stopped cleanly on Ctrl-C.

Every service runs the same command here as in ``docker-compose.yml`` (``w2w <service>``), with
its settings in ``W2W_*`` environment variables.
"""

from __future__ import annotations

import logging
import os
import signal
import subprocess
import sys
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path

from shared.bus import ZenohBus
from shared.language import W2WError
from shared.profiles import Profile
from services.router.node import READY_LINE

log = logging.getLogger("w2w.launcher")

# The command of each service, exactly as compose runs it (entrypoint `w2w`).
SERVICE_COMMANDS: dict[str, list[str]] = {
    "router": ["router"],
    "translator": ["translator"],
    "planner": ["planner"],
    "asr": ["asr"],
    "recorder": ["recorder"],
    "ui": ["ui"],
}
START_ORDER = ["router", "recorder", "translator", "planner", "asr", "ui"]


class LaunchError(W2WError):
    """A service that did not come up."""


@dataclass
class Stack:
    endpoint: str = "tcp/127.0.0.1:7447"
    vessel: str = "local"
    ui_host: str = "127.0.0.1"
    ui_port: int = 8000
    recordings: Path = Path("recordings")
    state: Path = Path("state")  # the planner's draft databases
    translators: list[str] = field(default_factory=lambda: ["default"])
    extra_env: dict[str, str] = field(default_factory=dict)
    profile: Profile | None = None  # None: every service, plain TCP on ``endpoint``

    @property
    def services(self) -> list[str]:
        return ["router", *(s for s in START_ORDER[1:] if self.profile is None or s in self.profile.services)]

    @property
    def client_endpoint(self) -> str:
        return self.profile.services_connect if self.profile else self.endpoint

    def identity(self, name: str):
        return self.profile.identity(name) if self.profile else None

    def _router_env(self) -> dict[str, str]:
        if self.profile is None:
            return {"W2W_ROUTER_LISTEN": self.endpoint}
        return {f"W2W_ROUTER_{k.upper()}": ",".join(v) if isinstance(v, list) else str(v)
                for k, v in self.profile.router_settings(self.vessel).items() if v is not None}

    def env_for(self, service: str, name: str | None = None) -> dict[str, str]:
        if service == "router":
            return self._router_env()
        env = {"W2W_VESSEL": self.vessel, "W2W_CONNECT": self.client_endpoint, **self.extra_env}
        if self.profile is not None and self.profile.certs is not None:
            env["W2W_CERTS"] = str(self.profile.certs)
        if service == "ui":
            env.update(W2W_HOST=self.ui_host, W2W_PORT=str(self.ui_port), W2W_NAME="ui")
        elif service == "recorder":
            env.update(W2W_DIR=str(self.recordings), W2W_NAME="recorder")
        elif service == "planner":
            # absolute: the services run in the repository root, the user gave it from where they are
            env.update(W2W_STATE_DIR=str(self.state.resolve()), W2W_NAME=name or "default")
        else:
            env["W2W_NAME"] = name or "default"
        return env

    def processes(self) -> list[tuple[str, str, list[str], dict[str, str]]]:
        """(service, instance name, argv, env) in start order."""
        out = []
        for service in self.services:
            names = self.translators if service == "translator" else [service if service in ("ui", "recorder") else "default"]
            for name in names:
                argv = [sys.executable, "-m", "services.cli", *SERVICE_COMMANDS[service]]
                out.append((service, name, argv, self.env_for(service, name)))
        return out


class Launcher:
    def __init__(self, stack: Stack, start_timeout_s: float = 60.0) -> None:
        self.stack = stack
        self.timeout = start_timeout_s
        self.children: list[tuple[str, subprocess.Popen]] = []
        self.bus: ZenohBus | None = None

    def _spawn(self, service: str, name: str, argv: list[str], env: dict[str, str], **kw) -> subprocess.Popen:
        full_env = {**os.environ, **env, "PYTHONUNBUFFERED": "1"}
        proc = subprocess.Popen(argv, env=full_env, cwd=Path(__file__).resolve().parents[1], **kw)
        self.children.append((f"{service}/{name}", proc))
        return proc

    def _wait_router(self, proc: subprocess.Popen) -> None:
        ready = threading.Event()

        def watch() -> None:
            for line in proc.stdout:
                sys.stdout.write(line)
                if line.startswith(READY_LINE):
                    ready.set()

        threading.Thread(target=watch, daemon=True).start()
        if not ready.wait(self.timeout) or proc.poll() is not None:
            raise LaunchError(f"the router did not start (exit code {proc.poll()})")

    def start(self) -> None:
        alive: dict[str, threading.Event] = {}
        for service, name, argv, env in self.stack.processes():
            if service == "router":
                proc = self._spawn(service, name, argv, env, stdout=subprocess.PIPE, text=True)
                self._wait_router(proc)
                self.bus = ZenohBus.open(self.stack.vessel, [self.stack.client_endpoint],
                                         identity=self.stack.identity("launcher"))
                self.bus.watch_alive(self.bus.keys.alive(), lambda key, up: up and alive.setdefault(
                    "/".join(key.split("/")[3:]), threading.Event()).set())
                continue
            key = f"{service}/{name}"
            alive.setdefault(key, threading.Event())
            proc = self._spawn(service, name, argv, env)
            log.info("started %s (pid %d)", key, proc.pid)
            if service == "recorder":
                # the others start only once it listens: their first messages are recorded too
                self._wait_alive(key, alive[key])
        # services of another machine (shore's translator, seen from the vessel) join ``alive``
        # as their tokens arrive: wait for this machine's own, as they stood at start
        for key, ev in list(alive.items()):
            self._wait_alive(key, ev)
        where = [f"router {self.stack.client_endpoint}"]
        if "ui" in self.stack.services:
            self._wait_http(f"http://{self.stack.ui_host}:{self.stack.ui_port}/api/health")
            where.insert(0, f"UI on http://{self.stack.ui_host}:{self.stack.ui_port}")
        if "recorder" in self.stack.services:
            where.append(f"recordings in {self.stack.recordings}/")
        if "planner" in self.stack.services:
            where.append(f"drafts in {self.stack.state}/")
        profile = self.stack.profile.name if self.stack.profile else "local"
        print(f"Word2Wave is up ({profile} profile: {', '.join(self.stack.services)}): {', '.join(where)}. "
              "Ctrl-C stops everything.", flush=True)

    def _wait_alive(self, key: str, ev: threading.Event) -> None:
        if not ev.wait(self.timeout):
            dead = [k for k, p in self.children if p.poll() is not None]
            raise LaunchError(f"{key} did not come up within {self.timeout:g} s"
                              + (f"; exited: {', '.join(dead)}" if dead else ""))

    def _wait_http(self, url: str) -> None:
        """The UI announces itself on the bus during start-up, a moment before its port accepts
        connections: wait for its health answer too."""
        import urllib.error
        import urllib.request

        deadline = time.monotonic() + self.timeout
        while True:
            try:
                with urllib.request.urlopen(url, timeout=2):
                    return
            except (urllib.error.URLError, OSError):
                if time.monotonic() > deadline:
                    raise LaunchError(f"the UI did not answer on {url}") from None
                threading.Event().wait(0.05)

    def wait(self, stop: threading.Event) -> int:
        """Until Ctrl-C, or until a service dies (then everything stops: a half system misleads)."""
        while not stop.wait(0.5):
            for key, proc in self.children:
                if proc.poll() is not None:
                    log.error("%s exited with code %s: stopping the system", key, proc.returncode)
                    return 1
        return 0

    def stop(self, grace_s: float = 10.0) -> None:
        """Services first, all at once; then the recorder, so that what they last said (a reply's
        trace still on its way, their goodbyes) is in the file; the router last, so that each
        service can still say goodbye on the bus (a client whose router vanished waits out its
        lease on close)."""
        if self.bus is not None:
            self.bus.close()
            self.bus = None
        kind = lambda key: key.split("/", 1)[0]
        groups = [[(k, p) for k, p in self.children if kind(k) not in ("recorder", "router")],
                  [(k, p) for k, p in self.children if kind(k) == "recorder"],
                  [(k, p) for k, p in self.children if kind(k) == "router"]]
        for group in groups:
            for _, proc in group:
                if proc.poll() is None:
                    proc.send_signal(signal.SIGTERM)
            for key, proc in group:
                try:
                    proc.wait(grace_s)
                except subprocess.TimeoutExpired:
                    log.warning("%s did not stop in %g s: killed", key, grace_s)
                    proc.kill()
                    proc.wait()
        self.children = []


def main(stack: Stack) -> int:
    from shared.service import setup_logging, stop_event

    setup_logging()
    stop = stop_event()
    launcher = Launcher(stack)
    try:
        launcher.start()
        return launcher.wait(stop)
    except LaunchError as exc:
        log.error("%s", exc)
        return 1
    finally:
        launcher.stop()
