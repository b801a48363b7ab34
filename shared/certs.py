"""A deployment's own certificate authority and each service's identity (``w2w certs init``).

One folder holds everything a deployment needs for its secured links:

    ca.pem / ca-key.pem           the CA (its key signs nothing else afterwards: keep it offline)
    <identity>.pem / -key.pem     one certificate per identity, its common name the identity
    <identity>.secret             that identity's Zenoh password (user name = identity)
    users.txt                     the routers' user:password dictionary

Routers check certificates (mutual TLS) and passwords; the access control list names the same
identities, so a stolen password without its certificate, or the reverse, gets nowhere.
"""

from __future__ import annotations

import datetime as dt
import ipaddress
import os
import secrets
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from cryptography import x509

from shared.manifest import LAUNCHER, ROUTER, SERVICES

ROUTERS = ("router", "shore-router")
# the routers, every service of the manifest, and the launcher
IDENTITIES = (*ROUTERS, *(s.identity for s in SERVICES if s is not ROUTER), LAUNCHER)
VALID_DAYS = 825  # the longest lifetime clients commonly accept for a leaf certificate


def peer_routers(identity: str) -> list[str]:
    """The router identities at the other end of a router's links (vessel ↔ shore)."""
    return [r for r in ROUTERS if r != identity]


class CertError(Exception):
    """The certificate folder is missing, incomplete or would be overwritten."""


@dataclass(frozen=True)
class Identity:
    """Paths of one identity's files in a certificate folder."""

    folder: Path
    name: str

    @property
    def ca(self) -> Path:
        return self.folder / "ca.pem"

    @property
    def cert(self) -> Path:
        return self.folder / f"{self.name}.pem"

    @property
    def key(self) -> Path:
        return self.folder / f"{self.name}-key.pem"

    @property
    def secret(self) -> Path:
        return self.folder / f"{self.name}.secret"

    @property
    def users(self) -> Path:
        return self.folder / "users.txt"

    def password(self) -> str:
        return self.secret.read_text(encoding="utf-8").strip()

    def check(self) -> "Identity":
        missing = [p.name for p in (self.ca, self.cert, self.key, self.secret) if not p.is_file()]
        if missing:
            raise CertError(f"{self.folder} lacks {', '.join(missing)} for {self.name!r}: "
                            f"run `w2w certs init {self.folder}`")
        return self


def _write_private(path: Path, data: bytes) -> None:
    fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o600)
    with os.fdopen(fd, "wb") as f:
        f.write(data)


def _names(sans: list[str]) -> list["x509.GeneralName"]:
    from cryptography import x509

    out: list[x509.GeneralName] = []
    for s in sans:
        try:
            out.append(x509.IPAddress(ipaddress.ip_address(s)))
        except ValueError:
            out.append(x509.DNSName(s))
    return out


def init(folder: Path, hosts: Sequence[str] = (), force: bool = False, days: int = VALID_DAYS) -> list[Path]:
    """Create the CA and every identity. ``hosts`` are extra names or addresses the routers are
    reached by (TLS checks them on connect); localhost and 127.0.0.1 are always included."""
    from cryptography import x509
    from cryptography.hazmat.primitives import hashes, serialization
    from cryptography.hazmat.primitives.asymmetric import ec
    from cryptography.x509.oid import ExtendedKeyUsageOID, NameOID

    folder = Path(folder)
    if (folder / "ca.pem").exists() and not force:
        raise CertError(f"{folder} already holds a CA; pass --force to replace every certificate in it")
    folder.mkdir(parents=True, exist_ok=True)
    now = dt.datetime.now(dt.timezone.utc)
    pem = serialization.Encoding.PEM

    def private_pem(key: ec.EllipticCurvePrivateKey) -> bytes:
        return key.private_bytes(encoding=pem, format=serialization.PrivateFormat.PKCS8,
                                 encryption_algorithm=serialization.NoEncryption())

    ca_key = ec.generate_private_key(ec.SECP256R1())
    ca_name = x509.Name([x509.NameAttribute(NameOID.ORGANIZATION_NAME, "Word2Wave deployment"),
                         x509.NameAttribute(NameOID.COMMON_NAME, "w2w-ca")])
    ca = (x509.CertificateBuilder().subject_name(ca_name).issuer_name(ca_name)
          .public_key(ca_key.public_key()).serial_number(x509.random_serial_number())
          .not_valid_before(now - dt.timedelta(minutes=5)).not_valid_after(now + dt.timedelta(days=days))
          .add_extension(x509.BasicConstraints(ca=True, path_length=0), critical=True)
          .add_extension(x509.KeyUsage(digital_signature=False, content_commitment=False, key_encipherment=False,
                                       data_encipherment=False, key_agreement=False, key_cert_sign=True,
                                       crl_sign=True, encipher_only=False, decipher_only=False), critical=True)
          .sign(ca_key, hashes.SHA256()))
    written = [folder / "ca.pem", folder / "ca-key.pem"]
    (folder / "ca.pem").write_bytes(ca.public_bytes(pem))
    _write_private(folder / "ca-key.pem", private_pem(ca_key))

    users: list[str] = []
    for name in IDENTITIES:
        ident = Identity(folder, name)
        key = ec.generate_private_key(ec.SECP256R1())
        # "router" is the router's name on a compose network, whichever identity it has
        sans = [name, "localhost", "127.0.0.1", *(("router", *hosts) if name in ROUTERS else ())]
        cert = (x509.CertificateBuilder()
                .subject_name(x509.Name([x509.NameAttribute(NameOID.COMMON_NAME, name)]))
                .issuer_name(ca_name).public_key(key.public_key()).serial_number(x509.random_serial_number())
                .not_valid_before(now - dt.timedelta(minutes=5)).not_valid_after(now + dt.timedelta(days=days))
                .add_extension(x509.BasicConstraints(ca=False, path_length=None), critical=True)
                .add_extension(x509.SubjectAlternativeName(_names(list(dict.fromkeys(sans)))), critical=False)
                .add_extension(x509.ExtendedKeyUsage([ExtendedKeyUsageOID.SERVER_AUTH,
                                                      ExtendedKeyUsageOID.CLIENT_AUTH]), critical=False)
                .sign(ca_key, hashes.SHA256()))
        ident.cert.write_bytes(cert.public_bytes(pem))
        _write_private(ident.key, private_pem(key))
        password = secrets.token_urlsafe(24)
        _write_private(ident.secret, (password + "\n").encode())
        users.append(f"{name}:{password}")
        written += [ident.cert, ident.key, ident.secret]
    _write_private(folder / "users.txt", ("\n".join(users) + "\n").encode())
    written.append(folder / "users.txt")
    return written


def describe(folder: Path) -> list[str]:
    """One line per identity: its certificate's subject, expiry and whether its files are there."""
    from cryptography import x509

    lines = []
    for name in IDENTITIES:
        ident = Identity(Path(folder), name)
        try:
            ident.check()
        except CertError as exc:
            lines.append(f"{name}: {exc}")
            continue
        cert = x509.load_pem_x509_certificate(ident.cert.read_bytes())
        lines.append(f"{name}: {cert.subject.rfc4514_string()}, valid until {cert.not_valid_after_utc:%Y-%m-%d}")
    return lines
