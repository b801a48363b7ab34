"""docker-compose.yml: valid compose, one service per process, the launcher's commands."""

import json
import re
import time
import urllib.request
import uuid
from pathlib import Path

import pytest
import yaml

from services.launcher import SERVICE_COMMANDS, START_ORDER
from shared.manifest import BY_NAME as SERVICES

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def compose():
    return yaml.safe_load((ROOT / "docker-compose.yml").read_text())


def test_the_committed_compose_file_is_the_generated_one():
    """docker-compose.yml is written from the manifest (`w2w compose`): editing one without the
    other is caught here."""
    from services.compose import render

    assert (ROOT / "docker-compose.yml").read_text() == render(), \
        "docker-compose.yml differs from the manifest: run `w2w compose -o docker-compose.yml`"


def test_services_and_commands_match_the_launcher(compose):
    services = compose["services"]
    assert set(services) == set(SERVICES) == set(START_ORDER)
    assert services["router"]["image"].startswith("eclipse/zenoh:")
    for name, svc in services.items():
        if name == "router":
            continue
        assert svc["command"] == SERVICE_COMMANDS[name] == SERVICES[name].command, name  # as the launcher runs it
        assert "healthcheck" in svc and svc["healthcheck"]["test"][0] == "CMD"
        assert svc["env_file"] == "deploy/compose/${COMPOSE_PROFILES:-local}.env"


def test_restart_policies_match_the_launcher(compose):
    """Compose restarts a dead container as `w2w run` restarts a dead process, to the same limit."""
    from services.launcher import RestartPolicy

    for name, svc in compose["services"].items():
        assert svc["restart"] == f"on-failure:{RestartPolicy().max_count}", name


def test_volumes_and_ports(compose):
    assert {"recordings", "models", "state"} <= set(compose["volumes"])
    assert "recordings:/app/recordings" in compose["services"]["recorder"]["volumes"]
    assert "state:/app/state" in compose["services"]["planner"]["volumes"]
    assert compose["services"]["planner"]["environment"]["W2W_STATE_DIR"] == "/app/state"
    assert "8000:8000" in compose["services"]["ui"]["ports"]


def test_one_variable_selects_the_profile(compose):
    """COMPOSE_PROFILES picks the services, their shared settings and the router's configuration,
    and each compose profile starts what the launcher's profile of that name runs."""
    from shared.manifest import runs_in
    from shared.profiles import PROFILES, load

    assert "COMPOSE_PROFILES=local" in (ROOT / ".env").read_text()
    for name in ("local", "vessel", "shore"):
        in_compose = {s for s, svc in compose["services"].items() if name in svc.get("profiles", [])}
        data = __import__("tomllib").loads((PROFILES / f"{name}.toml").read_text())
        assert in_compose == set(runs_in(name)), name
        env = (ROOT / "deploy" / "compose" / f"{name}.env").read_text()
        assert ("W2W_CERTS=/certs" in env) == data["secure"] and "W2W_CONNECT=" in env
    assert "router-${COMPOSE_PROFILES:-local}.json5" in compose["services"]["router"]["volumes"][0]
    local = json.loads((ROOT / "deploy" / "generated" / "router-local.json5").read_text())
    assert local["listen"]["endpoints"] == ["tcp/0.0.0.0:7447"] and load("local").secure is False


def _env_file(name: str = "local") -> dict[str, str]:
    lines = (ROOT / "deploy" / "compose" / f"{name}.env").read_text().splitlines()
    return dict(ln.split("=", 1) for ln in lines if ln and not ln.startswith("#"))


def test_dockerfile_entrypoint_is_w2w():
    text = (ROOT / "Dockerfile").read_text()
    assert 'ENTRYPOINT ["w2w"]' in text and "requirements-runtime.txt" in text


def _expand(value: str) -> str:
    """Compose's ${VAR:-default} with nothing set: the default."""
    return re.sub(r"\$\{[A-Z0-9_]+:-([^}]*)\}", r"\1", str(value))


def test_compose_stack_comes_up_where_an_engine_exists(compose):
    docker = pytest.importorskip("docker")
    try:
        client = docker.from_env()
        client.ping()
    except Exception as exc:  # noqa: BLE001 -- the SDK raises DockerException subclasses and socket errors alike
        pytest.skip(f"no Docker engine reachable here ({type(exc).__name__}); compose validated by parsing only")
    tag = "word2wave:compose-test"
    client.images.build(path=str(ROOT), tag=tag, rm=True)
    net = client.networks.create(f"w2w-test-{uuid.uuid4().hex[:8]}")
    containers = []
    try:
        for name in ["router", "recorder", "translator", "planner", "asr", "ui"]:
            svc = compose["services"][name]
            env = {**_env_file(), **{k: _expand(v) for k, v in (svc.get("environment") or {}).items()}}
            command = ["--listen", "tcp/0.0.0.0:7447", "--no-multicast-scouting"] if name == "router" else svc["command"]
            c = client.containers.run(svc.get("image") if name == "router" else tag, command=command,
                                      environment=env, network=net.name, name=f"{net.name}-{name}",
                                      hostname=name, detach=True, ports={"8000/tcp": None} if name == "ui" else None)
            net.reload()
            containers.append(c)
        ui = containers[-1]
        ui.reload()
        port = ui.attrs["NetworkSettings"]["Ports"]["8000/tcp"][0]["HostPort"]
        deadline = time.monotonic() + 180
        services = set()
        while time.monotonic() < deadline:
            try:
                with urllib.request.urlopen(f"http://127.0.0.1:{port}/api/health", timeout=5) as r:
                    services = {s["service"] for s in json.loads(r.read())["services"]}
                if {"translator", "planner", "asr", "recorder", "ui"} <= services:
                    break
            except OSError:
                pass
            time.sleep(1)  # containers start on their own clock; nothing to subscribe to from here
        assert {"translator", "planner", "asr", "recorder", "ui"} <= services
    finally:
        for c in reversed(containers):
            c.remove(force=True)
        net.remove()
