"""The default-deny access control list a secured router enforces (Zenoh ``access_control``).

Each identity (a certificate's common name *and* a user name, see `shared.certs`) may do
exactly what its service does and nothing more; the table below is derived from the keys each
service declares in `shared.manifest`, and a test runs every service against it. A router
applies it to the links of its own clients. Router-to-router links (vessel to shore) are between two routers of
the same deployment, each enforcing the list for its own side, so they carry the vessel's keys.

Zenoh checks a declared key expression for *inclusion* in the allowed ones: a subscriber on
``status/*/*`` needs ``status/**`` allowed, not just the keys it will see.
"""

from __future__ import annotations

from dataclasses import dataclass

from shared.keys import EVERYTHING, Keys
from shared.manifest import LAUNCHER, ROUTER, SERVICES, Service

MESSAGES = ("put", "delete", "declare_subscriber", "query", "declare_queryable", "reply",
            "liveliness_token", "declare_liveliness_subscriber", "liveliness_query")


@dataclass(frozen=True)
class Grant:
    messages: tuple[str, ...]
    flow: str  # "ingress": from the service to the router; "egress": from the router to it
    keys: tuple[str, ...]


def _announce(k: Keys, service: str) -> list[Grant]:
    """What every service does to be seen: its status (published and queryable) and its token."""
    own = k.status(service, "*")
    # A client publisher sends only while it knows of a matching subscriber, and Zenoh checks the
    # subscriber's own key expression (the recorder's is w2w/**): without this a service's
    # publications stop reaching anyone once the router has answered its interest. It tells a
    # service which key expressions are subscribed to, never any data.
    return [Grant(("declare_subscriber",), "egress", (EVERYTHING,)),
            Grant(("put", "declare_queryable", "reply"), "ingress", (own,)),
            Grant(("liveliness_token",), "ingress", (k.alive(service, "*"),)),
            Grant(("query",), "egress", (k.status_tree,))]


def _serves(k: Keys, *query_keys: str) -> list[Grant]:
    """Answering queries, with the request and reply traced for the recorder."""
    traces = tuple(k.trace(q, "*") for q in query_keys)
    return [Grant(("declare_queryable", "reply"), "ingress", query_keys),
            Grant(("query",), "egress", query_keys),
            Grant(("put",), "ingress", traces)]


def service_grants(k: Keys, svc: Service) -> list[Grant]:
    """What a service of the manifest may do: exactly the keys it declares there."""
    out = _announce(k, svc.name) if svc.announces else []
    if svc.serves(k):
        out += _serves(k, *svc.serves(k))
    if svc.publishes(k):
        out.append(Grant(("put",), "ingress", svc.publishes(k)))
    if svc.subscribes(k):
        out += [Grant(("declare_subscriber",), "ingress", svc.subscribes(k)),
                Grant(("put", "delete"), "egress", svc.subscribes(k))]
    if svc.asks(k):
        out += [Grant(("query",), "ingress", svc.asks(k)), Grant(("reply",), "egress", svc.asks(k))]
    if svc.watches_alive:
        out += [Grant(("declare_liveliness_subscriber", "liveliness_query"), "ingress", (k.alive_tree,)),
                Grant(("liveliness_token",), "egress", (k.alive_tree,))]
    return out


def grants(vessel: str) -> dict[str, list[Grant]]:
    """Every client identity's grants: each service of the manifest, and the launcher (`w2w run`
    waits for each service's liveliness token before it says the system is up)."""
    k = Keys(vessel)
    table = {s.identity: service_grants(k, s) for s in SERVICES if s is not ROUTER}
    table[LAUNCHER] = service_grants(k, Service(LAUNCHER, "", "", (), announces=False, watches_alive=True))
    return table


# identities with access rules (the same for every vessel)
CLIENTS: tuple[str, ...] = tuple(grants("local"))


def _router_link() -> list[Grant]:
    return [Grant(MESSAGES, "ingress", (EVERYTHING,)), Grant(MESSAGES, "egress", (EVERYTHING,))]


def access_control(vessel: str, identities: list[str], peers: list[str]) -> dict[str, object]:
    """The ``access_control`` section for a router whose clients are ``identities`` and whose
    router links are to ``peers``. Anything not granted is denied."""
    table = grants(vessel)
    unknown = [i for i in identities if i not in table]
    if unknown:
        raise ValueError(f"no access rules for {', '.join(unknown)}; known: {', '.join(table)}")
    rules, subjects, policies = [], [], []
    for ident in [*identities, *peers]:
        own = table[ident] if ident in table else _router_link()
        ids = []
        for i, g in enumerate(own):
            rid = f"{ident}-{i}"
            rules.append({"id": rid, "messages": list(g.messages), "flows": [g.flow], "permission": "allow",
                          "key_exprs": list(g.keys)})
            ids.append(rid)
        subject = {"id": ident, "cert_common_names": [ident]}
        if ident not in peers:
            # A password is shown only by the side that connects, so the router that dialled
            # out knows its peer by certificate alone; a client needs both to match.
            subject["usernames"] = [ident]
        subjects.append(subject)
        policies.append({"rules": ids, "subjects": [ident]})
    return {"enabled": True, "default_permission": "deny", "rules": rules, "subjects": subjects,
            "policies": policies}
