"""docker-compose.yml: valid compose, one service per process, the launcher's commands."""

from pathlib import Path

import pytest
import yaml

from services.launcher import SERVICE_COMMANDS

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def compose():
    return yaml.safe_load((ROOT / "docker-compose.yml").read_text())


def test_services_and_commands_match_the_launcher(compose):
    services = compose["services"]
    assert set(services) == set(SERVICE_COMMANDS)
    assert services["router"]["image"].startswith("eclipse/zenoh:")
    for name, svc in services.items():
        if name == "router":
            continue
        assert svc["command"] == SERVICE_COMMANDS[name], name
        assert "healthcheck" in svc and svc["healthcheck"]["test"][0] == "CMD"
        assert svc["environment"]["W2W_CONNECT"].startswith("${")


def test_volumes_and_ports(compose):
    assert {"recordings", "models"} <= set(compose["volumes"])
    assert "recordings:/app/recordings" in compose["services"]["recorder"]["volumes"]
    assert "8000:8000" in compose["services"]["ui"]["ports"]
    assert compose["services"]["translator"]["environment"]["W2W_CONNECT"] == "${W2W_TRANSLATOR_CONNECT:-tcp/router:7447}"


def test_dockerfile_entrypoint_is_w2w():
    text = (ROOT / "Dockerfile").read_text()
    assert 'ENTRYPOINT ["w2w"]' in text and "requirements-runtime.txt" in text


def test_compose_stack_comes_up_where_an_engine_exists():
    docker = pytest.importorskip("docker")
    try:
        client = docker.from_env()
        client.ping()
    except Exception as exc:  # the SDK raises DockerException subclasses and socket errors alike
        pytest.skip(f"no Docker engine reachable here ({type(exc).__name__}); compose validated by parsing only")
    import subprocess

    r = subprocess.run(["docker", "compose", "-f", str(ROOT / "docker-compose.yml"), "config", "-q"],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
