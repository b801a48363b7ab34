"""Command lines name the problem in one line (no traceback) for a down router or bad settings;
services follow W2W_ROUTER_LISTEN."""

from __future__ import annotations

import os
import socket
import subprocess
import sys

from shared.profiles import dial_endpoint, load


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def w2w(*args: str, env: dict | None = None):
    return subprocess.run([sys.executable, "-m", "services.cli", *args], capture_output=True, text=True, timeout=60,
                          env={**os.environ, **(env or {})})


def test_alive_with_the_router_down_is_one_line_naming_the_endpoint():
    endpoint = f"tcp/127.0.0.1:{free_port()}"
    out = w2w("alive", "planner", "--connect", endpoint)
    assert out.returncode == 2
    assert "Traceback" not in out.stderr and len(out.stderr.strip().splitlines()) == 1
    assert out.stderr.startswith(f"w2w alive: cannot open a Zenoh session to {endpoint}: ")
    assert ".rs:" not in out.stderr


def test_alive_with_a_bad_setting_is_one_line_naming_it():
    out = w2w("alive", "planner", env={"W2W_CONNECT": "bogus"})
    assert out.returncode == 2 and "Traceback" not in out.stderr
    assert out.stderr.strip() == ("w2w alive: bad setting connect (env W2W_CONNECT): Value error, 'bogus' is not a "
                                  "Zenoh endpoint such as tcp/127.0.0.1:7447")


def test_services_follow_the_routers_listen_endpoint():
    assert dial_endpoint("tcp/127.0.0.1:7999", "tcp/127.0.0.1:7447") == "tcp/127.0.0.1:7999"
    assert dial_endpoint("tls/0.0.0.0:7550", "tls/localhost:7447") == "tls/localhost:7550"
    assert dial_endpoint("tcp/[::]:7448", "tcp/127.0.0.1:7447") == "tcp/127.0.0.1:7448"
    assert load("local", env={}).services_connect == "tcp/127.0.0.1:7447"
    moved = load("local", env={"W2W_ROUTER_LISTEN": "tcp/127.0.0.1:7811"})
    assert moved.router_listen == ("tcp/127.0.0.1:7811",) or list(moved.router_listen) == ["tcp/127.0.0.1:7811"]
    assert moved.services_connect == "tcp/127.0.0.1:7811"
