"""``docker-compose.yml``, generated from the service manifest (``w2w compose -o docker-compose.yml``).

Each service runs the same command in its container as under ``w2w run`` (entrypoint ``w2w``),
in the compose profiles that the manifest names, with its settings in ``W2W_*`` variables. A test
checks that the committed file is what this writes, so the file never drifts from the manifest.
"""

from __future__ import annotations

import json

from shared.manifest import ROUTER, SERVICES, Service

ZENOH_IMAGE = "eclipse/zenoh:1.10.2"
# as `w2w run` does (RestartPolicy): a service that dies is restarted, the engine doubling its
# delay from 100 ms, at most that many times; one that keeps dying stays down for someone to look at
RESTART = "on-failure:{max_count}"
VOLUMES = ("recordings", "models", "state")
BLOCK_LISTS = ("volumes", "ports")  # one item a line, as people write them; other lists inline

HEADER = """\
# Word2Wave on containers. GENERATED from shared/manifest.py by `w2w compose -o docker-compose.yml`:
# edit the manifest, not this file (a test checks that they agree).
#
# Each service runs the same command as under `w2w run` (entrypoint `w2w`, command = the service's
# name) with its settings in W2W_* variables. The router is the official Zenoh router image,
# configured by deploy/generated/router-<profile>.json5.
#
# One variable picks the deployment profile (deploy/profiles/): which services start, and the
# settings they share (deploy/compose/<profile>.env):
#   docker compose up                          local: everything here, plain TCP
#   COMPOSE_PROFILES=shore docker compose up   router + translator, TLS
#   COMPOSE_PROFILES=vessel docker compose up  router + planner, vehicle, ui, asr, recorder, TLS to shore
# The vehicle service dials W2W_VEHICLE_URL (e.g. W2W_VEHICLE_URL=udp:0.0.0.0:14550 for ArduSub).
# The secure profiles need, once: `w2w certs init deploy/certs --host <shore address>` and
# `W2W_ROUTER_LISTEN=tls/0.0.0.0:7447 w2w profile <profile> --router-config --certs-at /certs \\
#    > deploy/generated/router-<profile>.json5` (and W2W_SHORE=tls/<shore address>:7447 for the
# vessel). See the README, "Shore and vessel".
"""


def _healthcheck(svc: Service) -> dict:
    test = svc.compose.get("healthcheck") or ["CMD", "w2w", "alive", svc.name, svc.instance]
    return {"test": test, "interval": "10s", "timeout": "5s", "retries": 6}


def service_entry(svc: Service, restart: str) -> dict:
    if svc is ROUTER:
        return {"image": ZENOH_IMAGE, "restart": restart,  # the services reconnect to a restarted router
                "command": ["-c", "/etc/w2w/router.json5"],
                "volumes": ["./deploy/generated/router-${COMPOSE_PROFILES:-local}.json5:/etc/w2w/router.json5:ro",
                            "./deploy/certs:/certs:ro"],
                "ports": ["7447:7447"]}
    entry = {"build": ".", "image": "word2wave:latest", "restart": restart,
             "depends_on": {"router": {"condition": "service_started"}},
             "profiles": list(svc.profiles), "command": svc.command,
             "env_file": "deploy/compose/${COMPOSE_PROFILES:-local}.env",
             "environment": {"W2W_VESSEL": "${W2W_VESSEL:-local}", "W2W_NAME": svc.instance,
                             **svc.compose.get("environment", {})},
             "volumes": ["models:/app/models", "./deploy/certs:/certs:ro", *svc.compose.get("volumes", [])]}
    if "ports" in svc.compose:
        entry["ports"] = list(svc.compose["ports"])
    entry["healthcheck"] = _healthcheck(svc)
    return entry


def document() -> dict:
    from services.launcher import RestartPolicy

    restart = RESTART.format(max_count=RestartPolicy().max_count)
    return {"name": "word2wave", "services": {s.name: service_entry(s, restart) for s in SERVICES},
            "volumes": {v: {} for v in VOLUMES}}


def _yaml(value, indent: int) -> list[str]:
    """Block mappings; every scalar and list of scalars as JSON, which is YAML too (and never
    read as another type: "8000" stays a string)."""
    pad = "  " * indent
    lines = []
    for key, v in value.items():
        if isinstance(v, dict) and v:
            lines.append(f"{pad}{key}:")
            lines += _yaml(v, indent + 1)
        elif isinstance(v, list) and key in BLOCK_LISTS:
            lines.append(f"{pad}{key}:")
            lines += [f"{pad}  - {json.dumps(x)}" for x in v]
        else:
            lines.append(f"{pad}{key}: {json.dumps(v)}")
    return lines


def render() -> str:
    doc = document()
    out = [HEADER, f"name: {json.dumps(doc['name'])}", "", "services:"]
    for name, entry in doc["services"].items():
        out += _yaml({name: entry}, 1) + [""]
    out += ["volumes:", *_yaml(doc["volumes"], 1)]
    return "\n".join(out) + "\n"

