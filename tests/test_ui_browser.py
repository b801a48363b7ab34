"""The operator's page in headless Chromium (Debian's), against the real services, with every
request that is not to this machine refused (the page must work with the network cut off)."""

from __future__ import annotations

import json
from pathlib import Path
from urllib.parse import urlparse

import pytest

from services.translator.translate import DEFAULT_CHECKPOINT
from tests.browser_util import ARTIFACTS, BROWSER_MARKS, Operator, served_ui
from tests.conftest import PAPER_1
from tests.stack import RunningStack

pytestmark = [
    *BROWSER_MARKS,
    pytest.mark.skipif(not (DEFAULT_CHECKPOINT / "ct2-int8" / "model.bin").exists(), reason="no translator checkpoint"),
]
PAPER_1_TEXT = ("Start at 38.7969 N, 75.1538 W. Circle once clockwise with a radius of 10 m at an altitude of 1 m. "
                "Move south 30 m, then move south 10 m, then move south 100 m and track left for 100 m with a "
                "spacing of 14 m. End at 38.7968 N, 75.1535 W.")


@pytest.fixture(scope="module")
def stack(tmp_path_factory):
    # the ASR service asked for Vosk with no model: the page must say how to get one
    with RunningStack(tmp_path_factory.mktemp("ui"), vessel="uitest", env={"W2W_ENGINE": "vosk"}) as s:
        yield s


@pytest.fixture
def ana(browser, stack):
    op = Operator(browser, stack, "ana")
    yield op
    op.close()


def current(stack):
    return stack.call("GET", "/api/draft")[1]


def test_typed_paper_mission_is_translated(ana, stack):
    p = ana.page
    p.fill("#text", PAPER_1_TEXT)
    p.press("#text", "Enter")
    p.wait_for_selector("#banner:not([hidden])", timeout=20000)
    draft = current(stack)
    assert draft["tokens"] == PAPER_1 and draft["author"] == "ana"
    assert draft["text"] == PAPER_1_TEXT


def test_typed_text_reaches_translator_and_page(ana, stack):
    """Typing and Enter give either a drawn mission or the translator's specific refusal."""
    p = ana.page
    before = (current(stack) or {}).get("version", 0)
    p.fill("#text", PAPER_1_TEXT)
    p.press("#text", "Enter")
    p.wait_for_selector("#banner:not([hidden])", timeout=20000)
    banner = p.inner_text("#banner")
    if banner.startswith("translated by"):
        ana.wait_version(before + 1)
        assert int(ana.page.get_attribute("#map", "data-command-layers")) >= 2
    else:
        assert banner.startswith("translation failed: ") and len(banner) > 30


def test_mission_is_drawn_with_its_layers(ana, stack):
    p = ana.page
    p.fill("#tokens", PAPER_1)
    p.press("#tokens", "Enter")
    p.wait_for_function("document.getElementById('map').dataset.commandLayers === '7'", timeout=20000)
    draft = current(stack)
    assert draft["tokens"] == PAPER_1 and draft["author"] == "ana"
    assert ana.vertices() == len(draft["plan"]["waypoints"])
    assert p.locator(".leaflet-control-layers-overlays label").count() == 7
    assert p.locator(".chip").count() == 7
    assert "all checks pass" in p.inner_text("#checks")
    assert p.locator("#approve").is_enabled()
    ARTIFACTS.mkdir(exist_ok=True)
    p.screenshot(path=str(ARTIFACTS / "map-paper-mission-1.png"))
    # toggle the circle's layer off and on
    box = p.locator(".leaflet-control-layers-overlays label").nth(1).locator("input")
    box.uncheck()
    assert p.evaluate("map.hasLayer(state.layers[1].group)") is False
    box.check()
    assert p.evaluate("map.hasLayer(state.layers[1].group)") is True
    # the command under the cursor is highlighted in the token line
    p.hover(".chip[data-index='5']")
    assert "hl" in p.get_attribute(".chip[data-index='5']", "class")


def test_editing_a_token_replans_and_an_error_disables_approve(ana, stack):
    stack.call("POST", "/api/plan", {"tokens": PAPER_1, "author": "bo"})
    v = current(stack)["version"]
    p = ana.page
    ana.wait_version(v)
    before = ana.vertices()
    p.fill("#tokens", PAPER_1.replace("[Tr: left, 14, 100, n, n]", "[Tr: left, 25, 100, n, n]"))
    p.press("#tokens", "Enter")
    ana.wait_version(v + 1)
    assert ana.vertices() != before  # 4 track lines instead of 7
    assert current(stack)["author"] == "ana"
    p.fill("#tokens", PAPER_1.replace("[Cr: 1, 10, cw, a, 1]", "[Cr: 1, 10, cw, d, 400]"))
    p.press("#tokens", "Enter")
    ana.wait_version(v + 2)
    assert p.locator("#approve").is_disabled()
    assert "VEHICLE_MAX_DEPTH" in p.inner_text("#checks")
    p.click("#checks li.error")  # a check is clickable to its place
    # undo steps back to the version before, redo forward again; the history says which
    p.click("#undo")
    ana.wait_version(v + 3)
    assert current(stack)["tokens"].startswith("[S: 38.7969, -75.1538] [Cr: 1, 10, cw, a, 1]")
    assert p.locator("#approve").is_enabled()
    assert f"undo (back to v{v + 1})" in p.inner_text("#history li.current")
    p.locator("#map").click()  # away from the token line: Ctrl+Shift+Z is then the draft's redo
    p.keyboard.press("Control+Shift+Z")
    ana.wait_version(v + 4)
    assert f"redo (v{v + 2})" in p.inner_text("#history li.current")
    assert "[Cr: 1, 10, cw, d, 400]" in current(stack)["tokens"] and p.locator("#approve").is_disabled()


def test_bad_input_gets_a_specific_message(ana):
    p = ana.page
    p.fill("#text", "hello, can you hear me?")
    p.click("#translate")
    p.wait_for_selector("#banner:not([hidden])")
    assert "no start position" in p.inner_text("#banner")
    p.fill("#tokens", "[S: 38.8 -75.1]")
    p.press("#tokens", "Enter")
    p.wait_for_selector("#token-error:not([hidden])")
    assert "column" in p.inner_text("#token-error")
    p.click("#mic")
    p.wait_for_function("document.getElementById('banner').textContent.includes('W2W_VOSK_MODEL')")
    assert p.locator("#map").is_visible()


def test_two_operators_share_the_draft(browser, stack):
    a, b = Operator(browser, stack, "ana"), Operator(browser, stack, "bo")
    try:
        v = (current(stack) or {}).get("version", 0)
        a.page.fill("#tokens", PAPER_1.replace("[Mv: 180, 30, 1, n, n]", "[Mv: 180, 35, 1, n, n]"))
        a.page.press("#tokens", "Enter")
        b.page.wait_for_function(f"state.draft && state.draft.version > {v}", timeout=1000)
        assert "[Mv: 180, 35, 1, n, n]" in b.page.input_value("#tokens")
        assert "ana" in b.page.inner_text("#history li.current")
        # approval: asked first, then shown to everyone
        a.page.click("#approve")
        a.page.click("#confirm-ok")
        b.page.wait_for_function("state.draft && state.draft.approved", timeout=2000)
        assert b.page.locator("#upload").is_enabled()
    finally:
        a.close()
        b.close()


def test_exports_download_and_name_their_approval(ana, stack):
    stack.call("POST", "/api/plan", {"tokens": PAPER_1, "author": "bo"})
    v = current(stack)["version"]
    ana.wait_version(v)
    p = ana.page
    # not approved: the links are off until an unapproved copy is asked for, and it says so
    assert p.get_attribute(".exports a[data-format='qgc']", "aria-disabled") == "true"
    p.check("#export-unapproved")
    checks = (("geojson", lambda t: {f["properties"]["approval_status"] for f in json.loads(t)["features"]} == {"unapproved"}),
              ("qgc", lambda t: json.loads(t)["mission"]["vehicleType"] == 12
               and json.loads(t)["w2w"]["approval_status"] == "unapproved"),
              ("waypoints", lambda t: t.startswith("QGC WPL 110\n")),
              ("kml", lambda t: "<kml" in t), ("csv", lambda t: t.startswith("seq,")))
    for fmt, check in checks:
        with p.expect_download() as info:
            p.click(f".exports a[data-format='{fmt}']")
        assert info.value.suggested_filename.startswith(f"mission-v{v}-unapproved.")
        assert check(Path(info.value.path()).read_text())
    assert stack.call("POST", "/api/approve", {"version": v, "author": "sue"})[0] == 200
    p.wait_for_function("state.draft && state.draft.approved")
    assert p.locator("#unapproved-box").is_hidden()
    with p.expect_download() as info:
        p.click(".exports a[data-format='qgc']")
    assert info.value.suggested_filename == f"mission-v{v}.plan"
    assert json.loads(Path(info.value.path()).read_text())["w2w"]["approved_by"] == "sue"


def test_bob_is_shown_the_conflict_and_reapplies_on_top(browser, stack):
    """Bob edits the token line while Ana adds a command: Bob's Enter does not silently undo
    Ana's change; his page says who changed what, and re-applying keeps both."""
    stack.call("POST", "/api/plan", {"tokens": PAPER_1, "author": "cy"})
    v = current(stack)["version"]
    ana, bob = Operator(browser, stack, "ana"), Operator(browser, stack, "bob")
    try:
        for op in (ana, bob):
            op.wait_version(v)
        bob.page.fill("#tokens", PAPER_1.replace("[Mv: 180, 30, 1, n, n]", "[Mv: 180, 35, 1, n, n]"))
        ana.page.fill("#tokens", PAPER_1.replace(" [E:", " [Az: d, 10] [E:"))
        ana.page.press("#tokens", "Enter")
        bob.wait_version(v + 1)
        bob.page.wait_for_selector("#token-stale:not([hidden])")  # told while still typing
        assert "ana changed the draft" in bob.page.inner_text("#token-stale")
        assert "[Mv: 180, 35, 1, n, n]" in bob.page.input_value("#tokens")  # his line is not replaced
        bob.page.press("#tokens", "Enter")
        bob.page.wait_for_selector("#conflict:not([hidden])")
        said = bob.page.inner_text("#conflict-text")
        assert "ana changed the draft" in said and "added [Az: d, 10]" in said and "not saved" in said
        assert current(stack)["version"] == v + 1 and "[Az: d, 10]" in current(stack)["tokens"]
        ARTIFACTS.mkdir(exist_ok=True)
        bob.page.screenshot(path=str(ARTIFACTS / "conflict-bob.png"))
        bob.page.click("#conflict-reapply")
        bob.wait_version(v + 2)
        merged = current(stack)
        assert merged["author"] == "bob" and merged["base_version"] == v + 1
        assert "[Mv: 180, 35, 1, n, n]" in merged["tokens"] and "[Az: d, 10]" in merged["tokens"]
        assert bob.page.locator("#conflict").is_hidden()
        ana.wait_version(v + 2)
        assert ana.page.input_value("#tokens") == merged["tokens"]
    finally:
        ana.close()
        bob.close()


def test_the_page_survives_a_planner_restart(ana, stack):
    """SIGKILL of the planner, then a restart on the same state: the page shows the same version,
    takes the next one (no 'late' drop) and can approve it."""
    import os
    import signal

    stack.call("POST", "/api/plan", {"tokens": PAPER_1, "author": "bo"})
    v = current(stack)["version"]
    ana.wait_version(v)
    old = stack.process("planner/default")
    os.kill(old.pid, signal.SIGKILL)
    old.wait()
    stack.launcher.children.remove(("planner/default", old))
    p = ana.page
    p.wait_for_function("!state.services.some((s) => s.service === 'planner')", timeout=10000)
    service, name, argv, env = next(x for x in stack.stack.processes() if x[:2] == ("planner", "default"))
    stack.launcher._spawn(service, name, argv, env)
    p.wait_for_function("state.services.some((s) => s.service === 'planner')", timeout=60000)
    p.wait_for_function(f"state.draft && state.draft.version === {v} && state.history.size > 0", timeout=10000)
    assert stack.call("POST", "/api/plan", {"tokens": PAPER_1.replace("30,", "31,"), "author": "bo"})[1]["version"] == v + 1
    ana.wait_version(v + 1)
    p.click("#approve")
    p.click("#confirm-ok")
    p.wait_for_function("state.draft && state.draft.approved", timeout=5000)
    assert current(stack)["approved_by"] == "ana"


@pytest.fixture(scope="module")
def signin_page(tmp_path_factory):
    """The UI alone (real planner wiring, in-memory bus) with a user file, served by uvicorn."""
    from services.ui.auth import add_user

    users = tmp_path_factory.mktemp("users") / "users.txt"
    add_user(users, "sue", "supervisor", "supervisor-pass-1")
    add_user(users, "vic", "viewer", "viewer-pass-1")
    with served_ui(tmp_path_factory.mktemp("state"), users=users) as ui:
        yield ui.base


def test_operators_sign_in_and_roles_show(browser, signin_page):
    ctx = browser.new_context(viewport={"width": 1280, "height": 800})
    ctx.route("**/*", lambda route: route.continue_() if urlparse(route.request.url).hostname == "127.0.0.1"
              else route.abort("internetdisconnected"))
    page = ctx.new_page()
    try:
        page.goto(signin_page + "/")
        page.wait_for_selector("#signin[open]")
        page.fill("#signin-name", "sue")
        page.fill("#signin-password", "wrong-password")
        page.click("#signin-ok")
        page.wait_for_function("document.getElementById('signin-error').textContent.includes('wrong name or password')")
        page.fill("#signin-password", "supervisor-pass-1")
        page.click("#signin-ok")
        page.wait_for_function("!document.getElementById('signin').open")
        assert page.inner_text("#who") == "sue · supervisor"
        assert page.locator("#operator").is_disabled() and page.input_value("#operator") == "sue"
        page.wait_for_selector("#link.ok")  # the live feed opened with the session
        page.fill("#tokens", PAPER_1)
        page.press("#tokens", "Enter")
        page.wait_for_function("state.draft && state.draft.author === 'sue'")
        page.click("#signout")
        page.wait_for_selector("#signin[open]")  # signed out: the page asks again, and shows nothing
    finally:
        ctx.close()


def test_uncertain_commands_must_be_confirmed_before_approval(ana, stack):
    """No turns and no direction said for the loiter: the translator says what it assumed, the page
    marks those commands, and Approve waits until the operator has confirmed each one."""
    p = ana.page
    p.fill("#text", "Start at 38.7969 N, 75.1538 W. Loiter at 10 m radius, then go south 30 m. "
                    "End at 38.7968 N, 75.1535 W.")
    p.press("#text", "Enter")
    p.wait_for_selector(".chip.doubt", timeout=20000)
    assert "unsure" in p.inner_text("#banner")
    confirms = p.locator("#chips button.confirm")
    assert confirms.count() >= 1 and p.is_disabled("#approve")
    assert "clockwise assumed" in p.get_attribute(".chip.doubt", "title")
    while confirms.count():
        assert p.is_disabled("#approve")
        confirms.first.click()
    assert p.locator(".chip.doubt").count() == 0 and p.locator(".chip.confirmed").count() >= 1
    p.wait_for_function("!document.getElementById('approve').disabled", timeout=5000)
