"""``w2w run``: the whole system as plain processes on one machine, started in order, each one
waited for on the bus (liveliness), all stopped cleanly on Ctrl-C.

Once up, each process is supervised: one that dies is restarted with the same command and
settings after an exponentially growing delay, up to a limit of restarts within a window
(`RestartPolicy`); past it the whole system stops, since a service that keeps dying is a fault
to look at, not to hide. The services are Zenoh clients that reconnect on their own, so a
restarted router needs none of them restarted.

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

from pydantic import Field, model_validator
from pydantic_settings import BaseSettings, SettingsConfigDict

from shared.bus import ZenohBus
from shared.errors import W2WError
from shared.manifest import BY_NAME, SERVICES
from shared.messages import ServiceStatus
from shared.profiles import Profile
from services.router.node import READY_LINE

log = logging.getLogger("w2w.launcher")

# The command of each service, exactly as compose runs it (entrypoint `w2w`), in start order.
SERVICE_COMMANDS: dict[str, list[str]] = {s.name: s.command for s in SERVICES}
START_ORDER = [s.name for s in SERVICES]


class LaunchError(W2WError):
    """A service that did not come up."""


class RestartPolicy(BaseSettings):
    """How the launcher restarts a service that died (env ``W2W_RESTART_*``). The same limit is
    in docker-compose.yml (``restart: on-failure:<max_count>``), whose engine also doubles its
    delay from 100 ms."""

    model_config = SettingsConfigDict(env_prefix="W2W_RESTART_", extra="forbid", frozen=True)

    max_count: int = Field(default=5, ge=0, le=1000, description="restarts allowed within window_s; "
                           "0 turns supervision off (the first death stops the system)")
    window_s: float = Field(default=300.0, gt=0, le=86_400, description="deaths older than this are forgiven")
    first_delay_s: float = Field(default=0.1, ge=0, le=60, description="delay before the first restart")
    max_delay_s: float = Field(default=10.0, ge=0, le=600, description="the delay stops doubling here")
    # A little over the services' default 30 s query budget: a service is marked degraded once a
    # query has run past its budget, so by the time this grace ends the query has run more than
    # twice as long as any query should, which is a loop, not a slow answer.
    degraded_s: float = Field(default=45.0, ge=0, le=86_400, description="how long a service may stay "
                              "degraded (a query stuck past its budget) before it is killed and restarted; "
                              "0 leaves degraded services running")

    @model_validator(mode="after")
    def _delays(self):
        if self.max_delay_s < self.first_delay_s:
            raise ValueError(f"max_delay_s ({self.max_delay_s:g}) is below first_delay_s ({self.first_delay_s:g})")
        return self


def restart_delay_s(policy: RestartPolicy, deaths_s: list[float], now_s: float) -> float | None:
    """Seconds to wait before restarting a service that died at ``now_s``, having died before
    at ``deaths_s``; None once it has died more than ``max_count`` times within the window.
    The delay doubles with each death in the window, so a crash loop slows down instead of
    spinning, and one death after a long quiet run is restarted at once."""
    recent = [t for t in [*deaths_s, now_s] if now_s - t <= policy.window_s]
    if len(recent) > policy.max_count:
        return None
    return min(policy.max_delay_s, policy.first_delay_s * 2 ** (len(recent) - 1))


@dataclass
class DegradedTracker:
    """Since when each service has said ``degraded``, from the statuses it publishes: a plain
    record fed with (key, state, time), so the decision is testable without a bus or a clock."""

    grace_s: float
    since_s: dict[str, tuple[float, str]] = field(default_factory=dict)  # key -> (first degraded, detail)

    def seen(self, key: str, state: str, detail: str, now_s: float) -> None:
        if state == "degraded":
            self.since_s.setdefault(key, (now_s, detail))  # the first of a run of degraded statuses counts
        else:
            self.since_s.pop(key, None)

    def forget(self, key: str) -> None:
        """The process behind ``key`` is gone: whatever its successor says starts afresh."""
        self.since_s.pop(key, None)

    def overdue(self, now_s: float) -> list[tuple[str, float, str]]:
        """(key, seconds degraded, detail) of each service degraded for longer than the grace,
        longest first; none while the grace is 0 (turned off)."""
        if self.grace_s <= 0:
            return []
        late = [(k, now_s - t, d) for k, (t, d) in self.since_s.items() if now_s - t > self.grace_s]
        return sorted(late, key=lambda x: -x[1])

    def wait_s(self, now_s: float) -> float | None:
        """Seconds until the next service would be overdue; None while none is degraded."""
        if self.grace_s <= 0 or not self.since_s:
            return None
        return max(0.0, min(t for t, _ in self.since_s.values()) + self.grace_s - now_s)


def exit_text(code: int) -> str:
    """An exit status as a person reads it: ``-9`` is ``signal SIGKILL``."""
    if code < 0:
        try:
            return f"signal {signal.Signals(-code).name}"
        except ValueError:
            return f"signal {-code}"
    return f"code {code}"


@dataclass
class Supervised:
    """One process under supervision: how to start it again, and what happened to it so far."""

    service: str
    name: str
    argv: list[str]
    env: dict[str, str]
    deaths_s: list[float] = field(default_factory=list)  # monotonic times it died
    restarts: int = 0
    last_exit: int | None = None

    @property
    def key(self) -> str:
        return f"{self.service}/{self.name}"

    def restart_env(self) -> dict[str, str]:
        """The settings of the next run, with what its status should say about this one."""
        extra = {"W2W_RESTARTS": str(self.restarts)}
        if self.last_exit is not None:
            extra["W2W_LAST_EXIT"] = str(max(-128, min(255, self.last_exit)))
        return {**self.env, **extra} if self.service != "router" else self.env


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
            env["W2W_NAME"] = name or BY_NAME[service].instance
        return env

    def processes(self) -> list[tuple[str, str, list[str], dict[str, str]]]:
        """(service, instance name, argv, env) in start order."""
        out = []
        for service in self.services:
            names = self.translators if service == "translator" else [BY_NAME[service].instance]
            for name in names:
                argv = [sys.executable, "-m", "services.cli", *SERVICE_COMMANDS[service]]  # as compose runs it
                out.append((service, name, argv, self.env_for(service, name)))
        return out


class Launcher:
    def __init__(self, stack: Stack, start_timeout_s: float = 60.0, policy: RestartPolicy | None = None) -> None:
        self.stack = stack
        self.timeout = start_timeout_s
        self.policy = policy or RestartPolicy()
        self.children: list[tuple[str, subprocess.Popen]] = []  # the current process of each
        self.supervised: dict[str, Supervised] = {}
        self.bus: ZenohBus | None = None
        self.gave_up = threading.Event()  # a service died more often than the policy allows
        self._stopping = threading.Event()
        self._lock = threading.RLock()  # between a restart and stop(): nothing is started once stopping
        self._watchers: list[threading.Thread] = []
        self.degraded = DegradedTracker(self.policy.degraded_s)
        self._degraded_changed = threading.Condition(self._lock)
        self._status_sub = None  # the subscription to the children's statuses, while supervising

    def _spawn(self, service: str, name: str, argv: list[str], env: dict[str, str], **kw) -> subprocess.Popen:
        full_env = {**os.environ, **env, "PYTHONUNBUFFERED": "1"}
        if service == "router":  # its ready line is read from its output
            kw.setdefault("stdout", subprocess.PIPE)
            kw.setdefault("text", True)
        proc = subprocess.Popen(argv, env=full_env, cwd=Path(__file__).resolve().parents[1], **kw)
        key = f"{service}/{name}"
        with self._lock:
            self.children = [(k, p) for k, p in self.children if k != key] + [(key, proc)]
            self.supervised.setdefault(key, Supervised(service, name, argv, env))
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

    # -- supervision -------------------------------------------------------------------------
    def supervise(self) -> None:
        """Watch every process from a thread of its own (blocked in ``wait``: no polling), and
        their statuses for one that stays degraded."""
        for key in list(self.supervised):
            t = threading.Thread(target=self._watch, args=(key,), daemon=True, name=f"supervise-{key}")
            t.start()
            self._watchers.append(t)
        if self.bus is not None and self.policy.degraded_s > 0:
            self._status_sub = self.bus.subscribe(self.bus.keys.status(), ServiceStatus, self._on_status)
            t = threading.Thread(target=self._restart_degraded, daemon=True, name="supervise-degraded")
            t.start()
            self._watchers.append(t)

    def _on_status(self, _key: str, status: ServiceStatus) -> None:
        key = f"{status.service}/{status.name}"
        if key not in self.supervised:  # another machine's service (shore's, seen from the vessel): not ours
            return
        with self._degraded_changed:
            self.degraded.seen(key, status.state, status.detail, time.monotonic())
            self._degraded_changed.notify_all()

    def _restart_degraded(self) -> None:
        """Kill each child that has stayed degraded past the grace; its watcher then restarts it
        under the policy like any other death. Sleeps until the next deadline or status change."""
        with self._degraded_changed:
            while not self._stopping.is_set():
                now = time.monotonic()
                for key, degraded_s, detail in self.degraded.overdue(now):
                    self.degraded.forget(key)
                    proc = self.process(key)
                    if proc.poll() is not None:
                        continue  # died meanwhile: its watcher has it already
                    # SIGKILL, not SIGTERM: a stuck worker may hold what a clean stop waits for
                    # (the bus's query threads); what the services keep is safe against kill -9
                    log.warning("%s has been degraded for %.1f s, past the %g s grace (%s): killing pid %d "
                                "so that it is restarted", key, degraded_s, self.policy.degraded_s, detail, proc.pid)
                    proc.kill()
                self._degraded_changed.wait(self.degraded.wait_s(now))

    def process(self, key: str) -> subprocess.Popen:
        with self._lock:
            return next(p for k, p in self.children if k == key)

    def _watch(self, key: str) -> None:
        sup = self.supervised[key]
        while True:
            code = self.process(key).wait()
            if self._stopping.is_set():
                return
            now = time.monotonic()
            delay = restart_delay_s(self.policy, sup.deaths_s, now)
            sup.deaths_s = [t for t in [*sup.deaths_s, now] if now - t <= self.policy.window_s]
            sup.last_exit = code
            if delay is None:
                log.error("%s exited with %s, its %d. death in %g s: not restarted; stopping the system",
                          key, exit_text(code), len(sup.deaths_s), self.policy.window_s)
                self.gave_up.set()
                return
            sup.restarts += 1
            log.warning("%s exited with %s: restart %d in %.2f s", key, exit_text(code), sup.restarts, delay)
            if self._stopping.wait(delay):
                return
            try:
                with self._lock:
                    if self._stopping.is_set():
                        return
                    proc = self._spawn(sup.service, sup.name, sup.argv, sup.restart_env())
                    self.degraded.forget(key)  # a late status of the process before must not count
                if sup.service == "router":
                    self._wait_router(proc)
            except (OSError, LaunchError) as exc:
                log.error("could not restart %s: %s", key, exc)
                continue  # its watcher sees it dead (or waits for it) and counts it like any death
            log.info("restarted %s (pid %d)", key, proc.pid)

    def start(self) -> None:
        alive: dict[str, threading.Event] = {}
        for service, name, argv, env in self.stack.processes():
            if service == "router":
                proc = self._spawn(service, name, argv, env)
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
        self.supervise()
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
        """Until Ctrl-C, or until a service has died more often than the policy restarts it (then
        everything stops: a half system misleads). The half-second tick only bounds how soon
        that second case is noticed; restarts happen in the watchers, at once."""
        while not stop.wait(0.5):
            if self.gave_up.is_set():
                return 1
        return 0

    def stop(self, grace_s: float = 10.0) -> None:
        """Services first, all at once; then the recorder, so that what they last said (a reply's
        trace still on its way, their goodbyes) is in the file; the router last, so that each
        service can still say goodbye on the bus (a client whose router vanished waits out its
        lease on close)."""
        with self._lock:
            self._stopping.set()  # no watcher restarts anything from here on
            self._degraded_changed.notify_all()
        if self._status_sub is not None:
            self._status_sub.undeclare()
            self._status_sub = None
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


def main(stack: Stack, policy: RestartPolicy | None = None) -> int:
    from shared.service import setup_logging, stop_event

    setup_logging()
    stop = stop_event()
    launcher = Launcher(stack, policy=policy)
    try:
        launcher.start()
        return launcher.wait(stop)
    except LaunchError as exc:
        log.error("%s", exc)
        return 1
    finally:
        launcher.stop()
