"""The one bus every service uses: publish, subscribe, query/reply, liveliness.

`Bus` is the contract and the transport-independent part (typed decoding, error replies,
tracing); `ZenohBus` runs it on a real Zenoh session, `MemoryBus` in one process for unit tests
of node wiring. `tests/test_bus_contract.py` runs one suite against both. A malformed message is
logged and dropped (subscribers); a query that cannot be decoded, or whose handler fails, is
answered with an error reply (the request's codec error, the handler's `W2WError`, or "internal
error" for anything else); neither kills the service. A bus is a context manager that closes it.
"""

from __future__ import annotations

import fnmatch
import json
import logging
import threading
import time
from abc import ABC, abstractmethod
from dataclasses import dataclass
from types import TracebackType
from collections.abc import Iterator
from typing import TYPE_CHECKING, Any, Callable, Protocol, TypeVar

from shared.certs import Identity
from shared.codec import CodecError, decode, encode
from shared.keys import Keys
from shared.errors import W2WError
from shared.messages import Message

if TYPE_CHECKING:
    import zenoh

log = logging.getLogger("w2w.bus")
Json = dict[str, Any]
M = TypeVar("M", bound=Message)
D = TypeVar("D", bound="Declared")
R = TypeVar("R", bound=Message)
T = TypeVar("T")


class BusError(W2WError):
    """A request that got no usable answer (no replier, timeout, an error reply)."""


class NoReplier(BusError):
    """Nobody is serving that key right now."""


@dataclass
class RawSample:
    key: str
    data: bytes
    encoding: str
    timestamp_ns: int


@dataclass(frozen=True)
class RawReply:
    """What a served query answers: a payload (``ok``), or an error's text."""

    ok: bool
    data: bytes
    encoding: str


class Declared(Protocol):
    """A subscription, queryable or liveliness token: ``undeclare()`` withdraws it."""

    def undeclare(self) -> None: ...


class Watchdog(Protocol):
    def watch(self, key: str, work: Callable[[], Message]) -> Message: ...


RawHandler = Callable[[str, bytes, str], RawReply]


class Bus(ABC):
    """The contract both transports keep, and what they share: typed decoding, error replies,
    query tracing. A transport provides the raw methods; a raw handler never raises."""

    def __init__(self, vessel: str) -> None:
        self.keys = Keys(vessel)
        self._lock = threading.Lock()
        self.dropped = 0  # malformed messages seen and dropped
        # set by `run_service` before wiring: every served query is timed against its budget
        self.watchdog: Watchdog | None = None

    def __enter__(self) -> "Bus":
        return self

    def __exit__(self, exc_type: type[BaseException] | None, exc: BaseException | None,
                 tb: TracebackType | None) -> None:
        self.close()

    # -- provided by a transport ---------------------------------------------------------
    @abstractmethod
    def publish_raw(self, key: str, data: bytes, encoding: str) -> None: ...

    @abstractmethod
    def subscribe_raw(self, key: str, callback: Callable[[RawSample], None]) -> Declared: ...

    @abstractmethod
    def _serve_raw(self, key: str, handler: RawHandler) -> Declared:
        """Answer queries on ``key`` with ``handler(key it answers as, payload, encoding)``."""

    @abstractmethod
    def query_raw(self, key: str, data: bytes, encoding: str, timeout_s: float) -> list[tuple[str, bytes, str, bool]]:
        """Every reply within ``timeout_s``: (key, payload or error text, encoding, ok)."""

    @abstractmethod
    def declare_alive(self, key: str) -> Declared: ...

    @abstractmethod
    def alive(self, pattern: str) -> list[str]: ...

    @abstractmethod
    def watch_alive(self, pattern: str, callback: Callable[[str, bool], None]) -> Declared:
        """``callback(key, up)`` for each token that appears (those alive now first) or goes. An
        appearance may be reported twice (Zenoh's first look and its subscription can both see a
        token declared meanwhile): ``up`` is a state to apply, not an event to count."""

    @abstractmethod
    def close(self) -> None:
        """Undeclare everything this bus declared, then end its session."""

    # -- typed API ----------------------------------------------------------------------
    def publish(self, key: str, msg: Message) -> None:
        data, enc = encode(msg)
        self.publish_raw(key, data, enc)

    def subscribe(self, key: str, cls: type[M], callback: Callable[[str, M], None]) -> Declared:
        def on_sample(s: RawSample) -> None:
            try:
                msg = decode(s.data, s.encoding, cls)
            except CodecError as exc:
                self.dropped += 1
                log.warning("dropped a message on %s: %s", s.key, exc)
                return
            try:
                callback(s.key, msg)
            except Exception:  # a subscriber's bug must not take the session's thread down
                log.exception("subscriber of %s failed on a %s", key, cls.SCHEMA)

        return self.subscribe_raw(key, on_sample)

    def serve(self, key: str, req_cls: type[M], handler: Callable[[str, M], Message], watched: bool = True) -> Declared:
        """Answer queries on ``key``. The request and the reply are also published on the
        trace keys so that a recording holds the whole exchange. A ``watched`` handler runs under
        the bus's watchdog, if it has one (the status query is not: it must answer, and say
        ``degraded``, while the worker is stuck). A request that cannot be decoded, or a handler
        that raises, is answered with an error reply; the service lives on."""
        watchdog = self.watchdog if watched else None

        def answer(qkey: str, data: bytes, enc: str) -> tuple[bytes, str]:
            req = decode(data, enc, req_cls)
            reply = handler(qkey, req) if watchdog is None else watchdog.watch(qkey, lambda: handler(qkey, req))
            out = encode(reply)
            try:
                self.publish(self.keys.trace(qkey, "request"), req)
                self.publish_raw(self.keys.trace(qkey, "reply"), *out)
            except Exception:  # tracing is best effort; the reply matters more
                log.exception("could not trace a query on %s", qkey)
            return out

        def on_query(qkey: str, data: bytes, enc: str) -> RawReply:
            try:
                return RawReply(True, *answer(qkey, data, enc))
            except W2WError as exc:  # a codec refusal or the handler's own, meant for the caller
                return RawReply(False, str(exc).encode(), "text/plain")
            except Exception as exc:  # a bug: the caller learns that much, the log the rest
                log.exception("handler for %s failed", qkey)
                return RawReply(False, f"internal error in the service: {type(exc).__name__}".encode(), "text/plain")

        return self._serve_raw(key, on_query)

    def request(self, key: str, msg: Message, reply_cls: type[R], timeout_s: float = 5.0) -> list[tuple[str, R]]:
        """Every reply to a query, decoded; raises NoReplier when nobody answered."""
        data, enc = encode(msg)
        raw = self.query_raw(key, data, enc, timeout_s)
        if not raw:
            raise NoReplier(f"no service answered on {key} within {timeout_s:g} s")
        replies, errors = [], []
        for rkey, rdata, renc, ok in raw:
            if not ok:
                errors.append(rdata.decode(errors="replace"))
                continue
            try:
                replies.append((rkey, decode(rdata, renc, reply_cls)))
            except CodecError as exc:
                errors.append(f"{rkey}: {exc}")
        if not replies:
            raise BusError(errors[0] if errors else f"no usable reply on {key}")
        return replies

    def request_one(self, key: str, msg: Message, reply_cls: type[R], timeout_s: float = 5.0) -> R:
        return self.request(key, msg, reply_cls, timeout_s)[0][1]


# ---------------------------------------------------------------------------------------
# Zenoh
# ---------------------------------------------------------------------------------------


def config_dict(mode: str = "client", connect: list[str] | None = None, listen: list[str] | None = None,
                identity: Identity | None = None, acl: Json | None = None, lease_ms: int | None = None) -> Json:
    """A Zenoh configuration as plain data (what ``zenohd -c`` reads, too). With ``identity`` every
    link is TLS with that identity's certificate (mutual: the other side shows one from the same
    CA) and its user name and password; a router also checks its clients' passwords and enforces
    ``acl`` (see `shared.acl`)."""
    if mode not in ("client", "peer", "router"):
        raise ValueError(f"zenoh mode must be client, peer or router, not {mode!r}")
    # Services find the router by its endpoint, never by multicast: two stacks on one host
    # (tests, vessels sharing a LAN) must not join each other by accident.
    cfg: Json = {"mode": mode, "connect": {"endpoints": list(connect or [])},
                 "listen": {"endpoints": list(listen or [])}, "scouting": {"multicast": {"enabled": False}}}
    transport: Json = {}
    if lease_ms is not None:
        # a link that goes silent (cable cut, radio fade) is declared dead after this long
        transport["link"] = {"tx": {"lease": lease_ms}}
    if identity is not None:
        tls = {"root_ca_certificate": str(identity.ca), "enable_mtls": True, "verify_name_on_connect": True}
        for side in ("listen", "connect"):
            tls[f"{side}_private_key"] = str(identity.key)
            tls[f"{side}_certificate"] = str(identity.cert)
        transport.setdefault("link", {})["tls"] = tls
        auth = {"user": identity.name, "password": identity.password()}
        if mode == "router":
            auth["dictionary_file"] = str(identity.users)
        transport["auth"] = {"usrpwd": auth}
    if transport:
        cfg["transport"] = transport
    if acl is not None:
        cfg["access_control"] = acl
    return cfg


def zenoh_config(mode: str = "client", connect: list[str] | None = None, listen: list[str] | None = None,
                 identity: Identity | None = None, acl: Json | None = None,
                 lease_ms: int | None = None) -> "zenoh.Config":
    if identity is not None:
        identity.check()
    return to_zenoh(config_dict(mode, connect, listen, identity, acl, lease_ms))


def to_zenoh(data: Json) -> "zenoh.Config":
    import zenoh

    cfg = zenoh.Config()
    for key, value in _leaves(data):
        cfg.insert_json5(key, json.dumps(value))
    return cfg


def _leaves(d: Json, prefix: str = "") -> Iterator[tuple[str, Any]]:
    """Set leaf by leaf, so that Zenoh's defaults beside each one stay as they are."""
    for key, value in d.items():
        path = f"{prefix}{key}"
        if isinstance(value, dict) and path != "access_control":
            yield from _leaves(value, path + "/")
        else:
            yield path, value


class ZenohBus(Bus):
    def __init__(self, vessel: str, session: "zenoh.Session") -> None:
        super().__init__(vessel)
        self.session = session
        self._entities: list[Declared] = []
        self._publishers: dict[str, "zenoh.Publisher"] = {}

    @classmethod
    def open(cls, vessel: str, connect: list[str], mode: str = "client", listen: list[str] | None = None,
             identity: Identity | None = None) -> "ZenohBus":
        import zenoh

        try:
            session = zenoh.open(zenoh_config(mode, connect, listen, identity=identity))
        except zenoh.ZError as exc:
            # Zenoh's message spans many lines of its internals; the operator needs the first one
            # and the endpoint it was trying
            first = next((ln.strip() for ln in str(exc).splitlines() if ln.strip()), "no reason given")
            first = first.split("  at /", 1)[0]  # and not the Rust source line it came from
            raise BusError(f"cannot open a Zenoh session to {', '.join(connect) or 'no endpoint'}: {first}") from None
        return cls(vessel, session)

    def _keep(self, entity: D) -> D:
        with self._lock:
            self._entities.append(entity)
        return entity

    def publish_raw(self, key: str, data: bytes, encoding: str) -> None:
        import zenoh

        with self._lock:
            pub = self._publishers.get(key)
            if pub is None:
                # BLOCK, not Zenoh's default DROP: a draft or an upload status must not vanish
                # because a queue was momentarily full.
                pub = self.session.declare_publisher(key, congestion_control=zenoh.CongestionControl.BLOCK)
                self._publishers[key] = pub
        pub.put(data, encoding=zenoh.Encoding(encoding))

    def subscribe_raw(self, key: str, callback: Callable[[RawSample], None]) -> Declared:
        def on_sample(sample: "zenoh.Sample") -> None:
            ts = sample.timestamp
            stamp = ts.get_time().timestamp() if ts is not None else time.time()
            callback(RawSample(str(sample.key_expr), sample.payload.to_bytes(), str(sample.encoding), int(stamp * 1e9)))

        return self._keep(self.session.declare_subscriber(key, on_sample))

    def _serve_raw(self, key: str, handler: RawHandler) -> Declared:
        import zenoh

        # Replies carry the queryable's own key, so a caller asking "translate/*" learns who answered.
        reply_key = key if "*" not in key else None

        def on_query(query: "zenoh.Query") -> None:
            # The caller's get() ends when the query is dropped, not when it is answered: leaving
            # `with` drops it at once, even while something holds this frame (a logged
            # traceback kept by a log handler would otherwise hold every caller to its timeout).
            with query:
                qkey = reply_key or str(query.key_expr)
                data = query.payload.to_bytes() if query.payload is not None else b""
                enc = str(query.encoding) if query.encoding is not None else ""
                reply = handler(qkey, data, enc)
                if reply.ok:
                    query.reply(qkey, reply.data, encoding=zenoh.Encoding(reply.encoding))
                else:
                    query.reply_err(reply.data.decode())

        return self._keep(self.session.declare_queryable(key, on_query))

    def query_raw(self, key: str, data: bytes, encoding: str, timeout_s: float) -> list[tuple[str, bytes, str, bool]]:
        import zenoh

        out: list[tuple[str, bytes, str, bool]] = []
        replies = self.session.get(key, payload=data, encoding=zenoh.Encoding(encoding), timeout=timeout_s,
                                   target=zenoh.QueryTarget.ALL)
        for reply in replies:
            if reply.ok is not None:
                s = reply.ok
                out.append((str(s.key_expr), s.payload.to_bytes(), str(s.encoding), True))
            elif reply.err is not None:
                out.append(("", reply.err.payload.to_bytes(), str(reply.err.encoding), False))
        return out

    def declare_alive(self, key: str) -> Declared:
        return self._keep(self.session.liveliness().declare_token(key))

    def alive(self, pattern: str) -> list[str]:
        return sorted(str(r.ok.key_expr) for r in self.session.liveliness().get(pattern, timeout=2.0) if r.ok is not None)

    def watch_alive(self, pattern: str, callback: Callable[[str, bool], None]) -> Declared:
        import zenoh

        def on_sample(sample: "zenoh.Sample") -> None:
            callback(str(sample.key_expr), sample.kind == zenoh.SampleKind.PUT)

        return self._keep(self.session.liveliness().declare_subscriber(pattern, on_sample, history=True))

    def close(self) -> None:
        with self._lock:
            entities: list[Declared] = [*self._entities, *self._publishers.values()]
            self._entities, self._publishers = [], {}
        for e in reversed(entities):
            try:
                e.undeclare()
            except Exception:  # already gone with a closing session: nothing left to release
                log.debug("undeclare failed", exc_info=True)
        if not self.session.is_closed():
            self.session.close()  # type: ignore[no-untyped-call]  # zenoh's stub leaves it unannotated


# ---------------------------------------------------------------------------------------
# In-memory transport for unit tests
# ---------------------------------------------------------------------------------------


def key_matches(pattern: str, key: str) -> bool:
    """Zenoh's key-expression matching for the forms this project uses (``*`` and ``**``)."""
    p, k = pattern.split("/"), key.split("/")

    def go(i: int, j: int) -> bool:
        if i == len(p):
            return j == len(k)
        if p[i] == "**":
            return any(go(i + 1, jj) for jj in range(j, len(k) + 1))
        return j < len(k) and fnmatch.fnmatchcase(k[j], p[i].replace("[", "[[]")) and go(i + 1, j + 1)

    return go(0, 0)


class _Handle:
    def __init__(self, remove: Callable[[], None]) -> None:
        self._remove = remove

    def undeclare(self) -> None:
        self._remove()


class MemoryHub:
    """What a router is to Zenoh sessions: MemoryBus instances on one hub see each other."""

    def __init__(self) -> None:
        self.subs: list[tuple[str, Callable[[RawSample], None]]] = []
        self.queryables: list[tuple[str, RawHandler]] = []
        self.tokens: list[str] = []
        self.watchers: list[tuple[str, Callable[[str, bool], None]]] = []
        self.lock = threading.RLock()


class MemoryBus(Bus):
    def __init__(self, vessel: str, hub: MemoryHub | None = None) -> None:
        super().__init__(vessel)
        self.hub = hub or MemoryHub()
        self._mine: list[_Handle] = []

    def _add(self, registry: list[T], item: T) -> _Handle:
        with self.hub.lock:
            registry.append(item)

        def remove() -> None:
            with self.hub.lock:
                if item in registry:
                    registry.remove(item)

        h = _Handle(remove)
        self._mine.append(h)
        return h

    def publish_raw(self, key: str, data: bytes, encoding: str) -> None:
        with self.hub.lock:
            targets = [cb for pat, cb in self.hub.subs if key_matches(pat, key)]
        for cb in targets:
            cb(RawSample(key, data, encoding, time.time_ns()))

    def subscribe_raw(self, key: str, callback: Callable[[RawSample], None]) -> Declared:
        return self._add(self.hub.subs, (key, callback))

    def _serve_raw(self, key: str, handler: RawHandler) -> Declared:
        return self._add(self.hub.queryables, (key, handler))

    def query_raw(self, key: str, data: bytes, encoding: str, timeout_s: float) -> list[tuple[str, bytes, str, bool]]:
        with self.hub.lock:
            targets = [(pat, h) for pat, h in self.hub.queryables if key_matches(key, pat) or key_matches(pat, key)]
        out: list[tuple[str, bytes, str, bool]] = []
        deadline = time.monotonic() + timeout_s

        def ask(qkey: str, h: RawHandler) -> None:
            reply = h(qkey, data, encoding)
            out.append((qkey, reply.data, reply.encoding, True) if reply.ok else ("", reply.data, reply.encoding, False))

        for pat, h in targets:
            # as over Zenoh, a reply later than the timeout is not delivered: the handler runs on
            # a thread of its own and is given up on (left running) at the deadline
            t = threading.Thread(target=ask, args=(key if "*" not in key else pat, h), daemon=True)
            t.start()
            t.join(max(deadline - time.monotonic(), 0.0))
        return list(out)

    def declare_alive(self, key: str) -> Declared:
        with self.hub.lock:
            watchers = [cb for pat, cb in self.hub.watchers if key_matches(pat, key)]
        handle = self._add(self.hub.tokens, key)
        for cb in watchers:
            cb(key, True)
        original = handle._remove

        def remove() -> None:
            original()
            with self.hub.lock:
                gone = [cb for pat, cb in self.hub.watchers if key_matches(pat, key)]
            for cb in gone:
                cb(key, False)

        handle._remove = remove
        return handle

    def alive(self, pattern: str) -> list[str]:
        with self.hub.lock:
            return sorted(k for k in self.hub.tokens if key_matches(pattern, k))

    def watch_alive(self, pattern: str, callback: Callable[[str, bool], None]) -> Declared:
        for k in self.alive(pattern):
            callback(k, True)
        return self._add(self.hub.watchers, (pattern, callback))

    def close(self) -> None:
        for h in reversed(self._mine):
            h.undeclare()
        self._mine = []
