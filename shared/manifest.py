"""The services of Word2Wave, declared once (as dora declares its nodes): what each runs, the keys
it publishes, subscribes to, serves and asks, its certificate identity and the deployment profiles
that run it. Everything else is derived from this list:

- ``w2w <service>`` and ``w2w run`` (the launcher starts them in this order),
- the profiles (``deploy/profiles/*.toml`` say how a machine links up; which services it runs is
  each service's ``profiles`` here),
- ``w2w certs init`` (one identity per service, plus the routers and the launcher),
- the access control list (`shared.acl`: each service may use exactly the keys declared here),
- ``docker-compose.yml`` (``w2w compose`` writes it; a test checks the committed file is that).

Adding a service is one entry here and its module (``services/<name>/node.py`` with a settings
class and ``main(settings)``).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Callable

from shared.keys import EVERYTHING, Keys

KeyList = Callable[[Keys], tuple[str, ...]]


def _none(_k: Keys) -> tuple[str, ...]:
    return ()


@dataclass(frozen=True)
class Service:
    name: str
    settings: str  # "module:Class", the pydantic-settings class of its flags and W2W_* variables
    main: str  # "module:function" that runs it with those settings
    profiles: tuple[str, ...]  # the deployment profiles that run it
    instance: str = "default"  # its W2W_NAME when one instance runs
    # The keys it uses, as functions of the vessel's Keys; its ACL grants are made from these.
    publishes: KeyList = _none
    subscribes: KeyList = _none  # key expressions it declares subscribers on
    serves: KeyList = _none  # queries it answers (request and reply traced for the recorder)
    asks: KeyList = _none  # queries it sends
    watches_alive: bool = False  # subscribes to every service's liveliness token
    announces: bool = True  # holds a liveliness token and a status of its own
    subcommand: str | None = None  # `w2w <name> <subcommand>` runs it, where `w2w <name>` has other jobs too
    # docker-compose: what its container needs beyond the shared part (environment, volumes, ports)
    compose: dict[str, Any] = field(default_factory=dict)

    @property
    def identity(self) -> str:
        """Its name in the certificate folder and the access control list."""
        return self.name

    @property
    def command(self) -> list[str]:
        """The ``w2w`` subcommand that runs it (the container's command, the launcher's argv)."""
        return [self.name, self.subcommand] if self.subcommand else [self.name]


ROUTER = Service("router", "services.router.node:RouterSettings", "services.router.node:main",
                 profiles=("local", "vessel", "shore"), announces=False)

SERVICES: tuple[Service, ...] = (
    ROUTER,
    # first after the router: the launcher waits for it, so the others' first messages are recorded
    Service("recorder", "services.recorder.node:RecorderSettings", "services.recorder.node:main",
            profiles=("local", "vessel"), instance="recorder",
            subscribes=lambda k: (EVERYTHING,),
            compose={"environment": {"W2W_DIR": "/app/recordings"}, "volumes": ["recordings:/app/recordings"]}),
    Service("translator", "services.translator.node:TranslatorSettings", "services.translator.node:main",
            profiles=("local", "shore"), serves=lambda k: (k.translate("*"),)),
    Service("planner", "services.planner.node:PlannerSettings", "services.planner.node:main",
            profiles=("local", "vessel"),
            publishes=lambda k: (k.draft, k.draft_map, k.upload_status),
            serves=lambda k: k.planner_queries, asks=lambda k: (k.vehicle_load,),
            # the draft databases: every version and approval, kept across restarts
            compose={"environment": {"W2W_STATE_DIR": "/app/state"}, "volumes": ["state:/app/state"]}),
    Service("vehicle", "services.vehicle.node:VehicleSettings", "services.vehicle.node:main",
            profiles=("local", "vessel"), subcommand="serve",  # `w2w vehicle status|start|…` are the CLI's
            publishes=lambda k: (k.vehicle_state, k.mission_progress, k.vehicle_position, k.upload_status,
                                 k.vehicle_event),
            serves=lambda k: (k.vehicle_load, k.vehicle_command),
            asks=lambda k: (k.draft_query,),  # after a restart: is the mission on the vehicle the approved one?
            # the vehicle's MAVLink address, from the host's environment (empty: no vehicle yet)
            compose={"environment": {"W2W_VEHICLE_URL": "${W2W_VEHICLE_URL:-}"}}),
    Service("asr", "services.asr.node:ASRSettings", "services.asr.node:main", profiles=("local", "vessel"),
            publishes=lambda k: (k.transcript(),), subscribes=lambda k: (k.audio(),),
            compose={"environment": {"W2W_VOSK_MODEL": "/app/models/vosk-model-small-en-us-0.15"}}),
    Service("ui", "services.ui.settings:UISettings", "services.ui.node:main", profiles=("local", "vessel"), instance="ui",
            publishes=lambda k: (k.audio(),),
            subscribes=lambda k: (k.status_tree, k.draft, k.transcript(), k.upload_status,
                                  k.vehicle_position, k.vehicle_state, k.mission_progress, k.vehicle_event),
            asks=lambda k: (k.translate("*"), *k.planner_queries, k.status_tree, k.vehicle_command),
            watches_alive=True,
            compose={"environment": {"W2W_HOST": "0.0.0.0", "W2W_PORT": "8000"}, "ports": ["8000:8000"],
                     "healthcheck": ["CMD", "python", "-c", "import urllib.request; urllib.request.urlopen("
                                     "'http://127.0.0.1:8000/api/health', timeout=4)"]}),
)

BY_NAME: dict[str, Service] = {s.name: s for s in SERVICES}
# every service but the router: what a profile may run beside it
RUNNABLE: tuple[str, ...] = tuple(s.name for s in SERVICES if s is not ROUTER)
# `w2w run` watches the services' tokens: an identity of its own, with only that grant
LAUNCHER = "launcher"
PROFILES: tuple[str, ...] = tuple(dict.fromkeys(p for s in SERVICES for p in s.profiles))


def runs_in(profile: str) -> tuple[str, ...]:
    """The services (not the router) a profile of that name runs, in start order."""
    return tuple(s.name for s in SERVICES if s is not ROUTER and profile in s.profiles)


def load_object(ref: str) -> Any:
    """``module:attribute`` imported."""
    import importlib

    module, _, attr = ref.partition(":")
    return getattr(importlib.import_module(module), attr)
