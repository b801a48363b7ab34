"""The default-deny access control list a secured router enforces (Zenoh ``access_control``).

Each identity (a certificate's common name *and* a user name, see `shared.certs`) may do
exactly what its service does and nothing more; the table below is derived from the services'
use of `shared.keys`, and a test runs every service against it. A router applies it to the
links of its own clients. Router-to-router links (vessel to shore) are between two routers of
the same deployment, each enforcing the list for its own side, so they carry the vessel's keys.

Zenoh checks a declared key expression for *inclusion* in the allowed ones: a subscriber on
``status/*/*`` needs ``status/**`` allowed, not just the keys it will see.
"""

from __future__ import annotations

from dataclasses import dataclass

from shared.keys import EVERYTHING, Keys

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


def grants(vessel: str) -> dict[str, list[Grant]]:
    k = Keys(vessel)
    observe = (k.status(), k.draft, k.transcript(), k.upload_status, k.vehicle_position)
    return {
        "translator": _announce(k, "translator") + _serves(k, k.translate("*")),
        "planner": _announce(k, "planner") + _serves(k, *k.planner_queries) + [
            Grant(("put",), "ingress", (k.draft, k.draft_map, k.upload_status, k.vehicle_position)),
        ],
        "asr": _announce(k, "asr") + [
            Grant(("declare_subscriber",), "ingress", (k.audio(),)),
            Grant(("put",), "egress", (k.audio(),)),
            Grant(("put",), "ingress", (k.transcript(),)),
        ],
        "ui": _announce(k, "ui") + [
            Grant(("query",), "ingress", (k.translate("*"), *k.planner_queries, k.status_tree)),
            Grant(("reply",), "egress", (k.translate("*"), *k.planner_queries, k.status_tree)),
            Grant(("declare_subscriber",), "ingress", (k.status_tree, *observe[1:])),
            Grant(("put",), "egress", observe),
            Grant(("put",), "ingress", (k.audio(),)),
            Grant(("declare_liveliness_subscriber", "liveliness_query"), "ingress", (k.alive_tree,)),
            Grant(("liveliness_token",), "egress", (k.alive_tree,)),
        ],
        # `w2w run` waits for each service's liveliness token before it says the system is up
        "launcher": [Grant(("declare_liveliness_subscriber", "liveliness_query"), "ingress", (k.alive_tree,)),
                     Grant(("liveliness_token",), "egress", (k.alive_tree,))],
        "recorder": _announce(k, "recorder") + [
            Grant(("declare_subscriber",), "ingress", (EVERYTHING,)),
            Grant(("put", "delete"), "egress", (EVERYTHING,)),
        ],
    }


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
