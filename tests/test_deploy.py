"""Deployment profiles, the certificate folder, the access control list and the settings that
refuse an insecure mix — without a network (the shore-link test does the real thing)."""

import json

import pytest
from pydantic import ValidationError

from services.router.node import RouterSettings
from shared.acl import access_control, grants
from shared.bus import config_dict
from shared.certs import IDENTITIES, CertError, Identity, describe, init
from shared.profiles import ProfileError, load
from shared.settings import ServiceSettings


@pytest.fixture(scope="module")
def certs(tmp_path_factory):
    folder = tmp_path_factory.mktemp("certs")
    init(folder, hosts=["198.18.0.1", "shore.example.org"])
    return folder


def test_init_makes_a_ca_and_one_private_identity_each(certs):
    from cryptography import x509

    for name in IDENTITIES:
        ident = Identity(certs, name).check()
        assert ident.key.stat().st_mode & 0o077 == 0 and ident.secret.stat().st_mode & 0o077 == 0
        cert = x509.load_pem_x509_certificate(ident.cert.read_bytes())
        assert cert.subject.rfc4514_string() == f"CN={name}"
        ca = x509.load_pem_x509_certificate(ident.ca.read_bytes())
        cert.verify_directly_issued_by(ca)
    sans = x509.load_pem_x509_certificate((certs / "shore-router.pem").read_bytes()).extensions.get_extension_for_class(
        x509.SubjectAlternativeName).value
    assert {"198.18.0.1"} <= {str(ip) for ip in sans.get_values_for_type(x509.IPAddress)}
    assert {"shore.example.org", "localhost", "router"} <= set(sans.get_values_for_type(x509.DNSName))
    users = (certs / "users.txt").read_text().split()
    assert len(users) == len(IDENTITIES) and f"planner:{Identity(certs, 'planner').password()}" in users
    assert all("valid until" in line for line in describe(certs))


def test_init_refuses_to_replace_a_ca_and_check_names_what_is_missing(certs, tmp_path):
    with pytest.raises(CertError, match="already holds a CA"):
        init(certs)
    with pytest.raises(CertError, match="lacks ca.pem"):
        Identity(tmp_path, "planner").check()


def test_profiles_say_what_runs_where(certs):
    local = load("local", env={})
    assert local.services == ("recorder", "translator", "planner", "vehicle", "asr", "ui") and not local.secure
    vessel = load("vessel", env={"W2W_CERTS": str(certs), "W2W_SHORE": "tls/198.18.0.1:7447"})
    assert vessel.services == ("recorder", "planner", "vehicle", "asr", "ui") and vessel.router_connect == ("tls/198.18.0.1:7447",)
    assert vessel.peers == ("shore-router",) and vessel.lease_ms == 3000 and "launcher" in vessel.clients
    shore = load("shore", env={"W2W_CERTS": str(certs)})
    assert shore.services == ("translator",) and shore.router_identity == "shore-router" and shore.peers == ("router",)


@pytest.mark.parametrize("text, message", [
    ('run = ["planner"]\nsecure = false\ncolour = "red"\n[router]\nlisten = ["tcp/127.0.0.1:7447"]\n', "unknown key colour"),
    ('run = ["planner", "kitchen"]\n[router]\nlisten = ["tcp/127.0.0.1:7447"]\n', "run must list some of"),
    ('run = ["planner"]\nsecure = true\n[router]\nlisten = ["tcp/0.0.0.0:7447"]\n', "is not TLS"),
    ('run = ["planner"]\n[router]\nlisten = ["tcp/127.0.0.1:99999"]\n', "no valid port"),
    ('run = ["planner"]\n[router]\nlisten = ["tcp/127.0.0.1:7447"]\nlease_ms = 5\n', "lease_ms"),
    ('run = ["planner"]\n[router]\nlisten = []\n', "listens nowhere"),
    ('run = [\n', "Invalid value"),
])
def test_bad_profiles_are_refused_with_the_reason(tmp_path, text, message):
    path = tmp_path / "p.toml"
    path.write_text(text)
    with pytest.raises(ProfileError, match=message):
        load(path, env={})


def test_a_secure_profile_needs_its_certificates(tmp_path):
    with pytest.raises(ProfileError, match="w2w certs init"):
        load("vessel", env={"W2W_CERTS": str(tmp_path)})
    with pytest.raises(ProfileError, match="no profile 'moon'.*known: local, shore, vessel"):
        load("moon", env={})


def test_settings_refuse_plain_links_when_certificates_are_given(certs):
    with pytest.raises(ValidationError, match="not a TLS endpoint"):
        ServiceSettings(certs=certs, connect=["tcp/127.0.0.1:7447"])
    assert ServiceSettings(certs=certs, connect=["tls/localhost:7447"]).identity("planner").name == "planner"
    with pytest.raises(ValidationError, match="not TLS"):
        RouterSettings(certs=certs, listen=["tcp/0.0.0.0:7447"])
    with pytest.raises(ValidationError, match="one of router, shore-router"):
        RouterSettings(identity="planner")
    with pytest.raises(ValidationError, match="no access rules for kitchen"):
        RouterSettings(clients="planner,kitchen")


def test_secure_config_is_mutual_tls_with_passwords(certs):
    cfg = config_dict("client", ["tls/localhost:7447"], identity=Identity(certs, "ui"))
    tls = cfg["transport"]["link"]["tls"]
    assert tls["enable_mtls"] and tls["verify_name_on_connect"] and tls["connect_certificate"].endswith("ui.pem")
    assert cfg["transport"]["auth"]["usrpwd"]["user"] == "ui" and "dictionary_file" not in cfg["transport"]["auth"]["usrpwd"]
    router = RouterSettings(certs=certs, listen=["tls/0.0.0.0:7447"], lease_ms=3000).config()
    assert router["transport"]["auth"]["usrpwd"]["dictionary_file"].endswith("users.txt")
    assert router["access_control"]["default_permission"] == "deny" and router["transport"]["link"]["tx"]["lease"] == 3000
    assert "access_control" not in RouterSettings().config()  # the local router stays plain


def test_the_acl_grants_each_service_only_its_own_keys():
    acl = access_control("v", ["translator", "planner", "ui"], ["shore-router"])
    rules = {r["id"]: r for r in acl["rules"]}
    translator = [rules[i] for p in acl["policies"] if p["subjects"] == ["translator"] for i in p["rules"]]
    pub = {k for r in translator if "put" in r["messages"] and r["flows"] == ["ingress"] for k in r["key_exprs"]}
    assert pub == {"w2w/v/status/translator/*", "w2w/v/trace/translate/*/*"}
    serves = {k for r in translator if "declare_queryable" in r["messages"] for k in r["key_exprs"]}
    assert serves == {"w2w/v/status/translator/*", "w2w/v/translate/*"}
    assert not any("query" in r["messages"] and r["flows"] == ["ingress"] for r in translator)  # it asks nothing
    subjects = {s["id"]: s for s in acl["subjects"]}
    assert subjects["planner"] == {"id": "planner", "cert_common_names": ["planner"], "usernames": ["planner"]}
    assert subjects["shore-router"] == {"id": "shore-router", "cert_common_names": ["shore-router"]}
    with pytest.raises(ValueError, match="no access rules for kitchen"):
        access_control("v", ["kitchen"], [])
    assert set(grants("v")) == {"translator", "planner", "vehicle", "asr", "ui", "launcher", "recorder"}

    def keys(who, message, flow):
        return {k for g in grants("v")[who] if message in g.messages and g.flow == flow for k in g.keys}

    # the vehicle service alone publishes what the vehicle does; the planner only asks it to load
    assert {"w2w/v/vehicle/state", "w2w/v/vehicle/progress", "w2w/v/vehicle/position"} <= keys("vehicle", "put", "ingress")
    assert not keys("planner", "put", "ingress") & {"w2w/v/vehicle/state", "w2w/v/vehicle/position"}
    assert "w2w/v/vehicle/mission/load" in keys("planner", "query", "ingress") & keys("vehicle", "declare_queryable",
                                                                                     "ingress")
    assert "w2w/v/vehicle/command" in keys("ui", "query", "ingress") - keys("planner", "query", "ingress")
    planner = {k for g in grants("v")["planner"] if "put" in g.messages and g.flow == "ingress" for k in g.keys}
    assert "w2w/v/planner/draft/current" in planner and not any(k.startswith("w2w/v/asr/") for k in planner)
    json.dumps(acl)  # plain data, as zenohd reads it
