"""The page as a planning tool, in Debian's Chromium against the UI and a real planner (an
in-memory bus, no translator): the mission item editor, dragging a move on the map, the
depth/altitude profile, the operator's units, the geofence and home, keyboard-only operation,
WCAG 2.1 AA (axe-core) and the layout at 1024×700. Screenshots go to tests/artifacts/
(`W2W_SCREENSHOTS=1` refreshes the committed ones; otherwise `*.latest.png`, ignored)."""

from __future__ import annotations

import json
import re
import shutil
import subprocess
from pathlib import Path

import pytest
from pyproj import Geod

from tests.browser_util import BROWSER_MARKS, Operator, screenshot_path, served_ui
from tests.conftest import PAPER_1

pytestmark = BROWSER_MARKS
GEOD = Geod(ellps="WGS84")
JS = Path(__file__).parent / "js"
AXE = JS / "node_modules" / "axe-core" / "axe.min.js"
# an operating area around the paper's first mission (lon, lat), a few hundred metres across
AREA = [[-75.1565, 38.7940], [-75.1500, 38.7940], [-75.1500, 38.7990], [-75.1565, 38.7990], [-75.1565, 38.7940]]
# depth and altitude legs both, for the profile's two bands
MIXED = ("[S: 38.7969, -75.1538] [Mv: 180, 60, 1.5, d, 12] [Cr: 1, 10, cw, a, 3] [Mv: 90, 80, 1, d, 20] "
         "[E: 38.7962, -75.1525]")


@pytest.fixture(scope="module")
def ui(tmp_path_factory):
    fence = tmp_path_factory.mktemp("fence") / "area.geojson"
    fence.write_text(json.dumps({"type": "Polygon", "coordinates": [AREA]}))
    # a tile server nobody answers on: the layer is there, the page must not depend on it
    with served_ui(tmp_path_factory.mktemp("state"), geofence=fence,
                   ui={"tiles_url": "http://127.0.0.1:9/{z}/{x}/{y}.png"}) as s:
        yield s


@pytest.fixture
def ana(browser, ui):
    op = Operator(browser, ui, "ana")
    yield op
    op.close()


def plan(ui, tokens: str) -> dict:
    status, draft = ui.call("POST", "/api/plan", {"tokens": tokens, "author": "bo"})
    assert status == 200, draft
    return draft


def current(ui) -> dict:
    return ui.call("GET", "/api/draft")[1]


def shown(op: Operator, draft: dict) -> None:
    op.wait_version(draft["version"])
    count = draft["tokens"].count("[")
    op.page.wait_for_function(f"document.querySelectorAll('#items li.item').length === {count}")


def row(p, i: int):
    return p.locator(f"#items li[data-index='{i}']")


def test_editing_a_radius_in_its_row_changes_the_tokens_and_the_map(ana, ui):
    d = plan(ui, PAPER_1)
    shown(ana, d)
    p = ana.page
    before = ana.vertices()
    circle = row(p, 1)
    assert "circle" in circle.inner_text()
    # typed fields with their units, in the order of the language's layout
    assert circle.locator("label", has_text="radius (m)").count() == 1
    assert circle.locator("[data-field='radius_m']").input_value() == "10"
    assert circle.locator("[data-field='direction']").input_value() == "cw"
    circle.locator("[data-field='radius_m']").fill("20")
    circle.locator("[data-field='radius_m']").press("Enter")
    ana.wait_version(d["version"] + 1)
    assert "[Cr: 1, 20, cw, a, 1]" in current(ui)["tokens"]
    p.wait_for_function("document.getElementById('tokens').value.includes('[Cr: 1, 20, cw, a, 1]')")
    assert ana.vertices() != before  # a circle of twice the radius has more samples
    assert "[Cr: 1, 20, cw, a, 1]" in p.inner_text("#chips")
    # the planner's check shows on its row, with the check's own message
    row(p, 1).locator("[data-field='radius_m']").fill("2")
    row(p, 1).locator("[data-field='radius_m']").press("Enter")
    ana.wait_version(d["version"] + 2)
    check = row(p, 1).locator(".item-check[data-code='VEHICLE_TURN_RADIUS']")
    check.wait_for()
    assert "tighter than the minimum turning radius 5 m" in check.inner_text()
    assert row(p, 1).locator("[data-field='radius_m']").get_attribute("aria-invalid") == "true"
    # a value that is not a number is refused on the row, and nothing is sent
    row(p, 1).locator("[data-field='turns']").fill("two")
    row(p, 1).locator("[data-field='turns']").press("Enter")
    p.wait_for_selector("#items li[data-index='1'] .item-check.local")
    assert "“two” is not a number" in row(p, 1).inner_text()
    assert current(ui)["version"] == d["version"] + 2
    # delete, reorder and insert keep the token line in step
    row(p, 3).get_by_role("button", name="delete command 4").click()
    ana.wait_version(d["version"] + 3)
    assert current(ui)["tokens"].count("[Mv:") == 2
    row(p, 2).get_by_role("button", name="move command 3 down").click()
    ana.wait_version(d["version"] + 4)
    assert "[Mv: 180, 100, 1, n, n] [Mv: 180, 30, 1, n, n]" in current(ui)["tokens"]
    p.wait_for_selector("#items li[data-index='3'].selected")
    p.select_option("#item-kind", "Az")
    p.click("#item-add")
    ana.wait_version(d["version"] + 5)
    template = next(c["template"] for c in ui.call("GET", "/api/editor")[1]["commands"] if c["symbol"] == "Az")
    assert f"[Mv: 180, 30, 1, n, n] {template}" in current(ui)["tokens"]
    assert p.input_value("#tokens") == current(ui)["tokens"]


def test_clicking_a_waypoint_selects_its_row_and_a_parse_error_puts_the_caret_there(ana, ui):
    d = plan(ui, PAPER_1)
    shown(ana, d)
    p = ana.page
    p.evaluate("map.setView(state.layers[4].marker.getLatLng(), 18, { animate: false })")
    p.locator(".w2w-cmd[data-index='4']").click()
    p.wait_for_selector("#items li[data-index='4'].selected")
    assert p.locator("#items li.selected").count() == 1
    # a click on a command's line selects it too: the track's, away from its marker
    p.evaluate("map.fitBounds(state.path.getBounds().pad(0.15), { animate: false })")
    # a third of the way along one of its lines (the middle holds the direction arrow)
    x, y = p.evaluate("""(() => { const pts = state.layers[5].points, r = document.getElementById('map').getBoundingClientRect();
        const a = map.latLngToContainerPoint(pts[2]), b = map.latLngToContainerPoint(pts[3]);
        return [r.left + a.x + (b.x - a.x) / 3, r.top + a.y + (b.y - a.y) / 3]; })()""")
    p.mouse.click(x, y)
    p.wait_for_selector("#items li[data-index='5'].selected")
    p.fill("#tokens", "[S: 38.8 -75.1]")
    p.press("#tokens", "Enter")
    p.wait_for_selector("#token-error:not([hidden])")
    column = int(re.search(r"at column (\d+)", p.inner_text("#token-error")).group(1))
    assert column == 10  # where the ',' is missing
    assert p.evaluate("document.activeElement.id") == "tokens"
    assert p.evaluate("document.getElementById('tokens').selectionStart") == column - 1


def test_dragging_a_moves_end_sets_its_geodesic_bearing_and_distance(ana, ui):
    d = plan(ui, PAPER_1)
    shown(ana, d)
    p = ana.page
    p.evaluate("map.fitBounds(L.latLngBounds(state.layers[4].points).pad(1.5), { animate: false })")
    marker = p.locator(".w2w-cmd.w2w-drag[data-index='4']")
    box = marker.bounding_box()
    x, y = box["x"] + box["width"] / 2, box["y"] + box["height"] / 2
    # where the drop lands, read before the drag (the view stays put after the page's own edit)
    dropped = p.evaluate(f"(() => {{ const r = document.getElementById('map').getBoundingClientRect();"
                         f" const ll = map.containerPointToLatLng([{x + 60} - r.left, {y + 20} - r.top]); return [ll.lat, ll.lng]; }})()")
    per_px = p.evaluate("map.distance(map.containerPointToLatLng([0, 0]), map.containerPointToLatLng([1, 0]))")
    p.mouse.move(x, y)
    p.mouse.down()
    for k in range(1, 11):
        p.mouse.move(x + 6 * k, y + 2 * k)
    p.mouse.up()
    ana.wait_version(d["version"] + 1)
    new = current(ui)
    mv = re.findall(r"\[Mv: ([^\]]+)\]", new["tokens"])[2].split(", ")
    bearing, distance = float(mv[0]), float(mv[1])
    assert bearing != 180 and distance != 100
    # the move's new end, from its start, is the geodesic the tokens now say (to their 0.1 rounding)
    wps = new["plan"]["waypoints"]
    start = [w for w in wps if w["command"] == 3][-1]
    end = [w for w in wps if w["command"] == 4][-1]
    az, _, dist = GEOD.inv(start["lon"], start["lat"], end["lon"], end["lat"])
    assert abs((az % 360) - bearing) < 0.01 and abs(dist - distance) < 0.01
    # and it lies where the marker was dropped (one pixel at this zoom is well under a metre)
    _, _, off = GEOD.inv(dropped[1], dropped[0], end["lon"], end["lat"])
    assert off < 3 * per_px + 0.2
    assert p.locator("#items li[data-index='4'].selected").count() == 1
    # the same from the keyboard: an arrow key on the focused end point moves it, the map stays
    p.wait_for_selector(".w2w-cmd.w2w-drag[data-index='4']")
    centre = p.evaluate("[map.getCenter().lat, map.getCenter().lng]")
    p.focus(".w2w-cmd.w2w-drag[data-index='4']")
    p.keyboard.press("ArrowRight")
    ana.wait_version(d["version"] + 2)
    moved = re.findall(r"\[Mv: ([^\]]+)\]", current(ui)["tokens"])[2].split(", ")
    assert (float(moved[0]), float(moved[1])) != (bearing, distance)
    assert p.evaluate("[map.getCenter().lat, map.getCenter().lng]") == pytest.approx(centre, abs=1e-9)


def test_the_profile_has_axes_units_both_bands_and_the_limits(ana, ui):
    d = plan(ui, MIXED)
    shown(ana, d)
    p = ana.page
    assert p.text_content("#profile .axis-title[data-band='depth']") == "depth (m) ↓"
    assert p.text_content("#profile .axis-title[data-band='altitude']") == "altitude above seabed (m)"
    assert "distance along the path (m)" in p.text_content("#profile")
    assert p.locator("#profile .axis-x").count() >= 3 and p.locator("#profile .axis-y").count() >= 4
    # the depth axis grows downwards: 20 m is drawn below 12 m
    ys = p.evaluate("[...document.querySelectorAll('#profile .band-depth .axis-y')].map((t) => [t.textContent, +t.getAttribute('y')])")
    assert ys[0][0] == "0" and ys[-1][1] > ys[0][1]
    assert p.locator("#profile [data-limit='altitude']").count() == 1  # min altitude 1 m: a line
    assert "max depth 300 m (below the scale)" in p.text_content("#profile")
    assert p.locator("#profile .series-depth").count() == 1 and p.locator("#profile .series-altitude").count() == 1
    # the pointer over the profile shows the place on the map; the map's hover lights the profile
    p.locator("#profile").scroll_into_view_if_needed()
    box = p.locator("#profile").bounding_box()
    p.mouse.move(box["x"] + box["width"] * 0.55, box["y"] + box["height"] * 0.3)
    p.wait_for_selector(".profile-marker")
    assert "waypoint" in p.inner_text("#profile-readout") and "along" in p.inner_text("#profile-readout")
    p.hover(".chip[data-index='2']")
    assert p.locator("#profile .cmd-seg.hl[data-command='2']").count() >= 1
    assert p.get_attribute("#profile", "role") == "img" and "altitude above seabed" in p.get_attribute("#profile", "aria-label")


def test_units_switch_the_display_and_the_tokens_stay_canonical(ana, ui):
    d = plan(ui, PAPER_1)
    shown(ana, d)
    p = ana.page
    stat = lambda k: p.inner_text(f"#stats dd[data-stat='{k}']")  # noqa: E731
    assert stat("depth") == "surface only"  # not "0–0 m" for a mission flown at an altitude
    assert stat("altitude") == "1 m above seabed"
    assert stat("length") == "1.10 km" and stat("speed") == "1 m/s"
    assert re.fullmatch(r"\d+ % of 8 h 0 min usable \(10 h 0 min less reserve\)", stat("endurance"))
    assert "T+0:18:18" in row(p, 6).inner_text()  # the end: when it is reached after the start
    p.select_option("#units", "nautical")
    assert stat("length") == "0.59 nmi" and stat("speed") == "1.9 kn"
    assert stat("altitude") == "3.28 ft above seabed"
    circle = row(p, 1)
    assert circle.locator("label", has_text="radius (ft)").count() == 1
    assert circle.locator("[data-field='radius_m']").input_value() == "32.8"
    assert "ft" in p.text_content("#profile .axis-title[data-band='altitude']")
    assert "328 ft · 1.9 kn" in row(p, 4).inner_text()
    assert p.input_value("#tokens") == d["tokens"]  # display only
    circle.locator("[data-field='radius_m']").fill("50")
    circle.locator("[data-field='radius_m']").press("Enter")
    ana.wait_version(d["version"] + 1)
    assert "[Cr: 1, 15.24, cw, a, 1]" in current(ui)["tokens"]  # 50 ft, in metres
    p.reload()
    p.wait_for_selector("#link.ok")
    assert p.input_value("#units") == "nautical"  # the operator's choice is kept
    p.select_option("#units", "metric")


def test_geofence_home_coastline_note_and_tiles_are_drawn(ana, ui):
    d = plan(ui, PAPER_1)
    shown(ana, d)
    p = ana.page
    assert p.get_attribute("#map", "data-geofence-rings") == "1"
    fence = p.locator("path.geofence")
    assert fence.count() == 1
    assert p.locator(".w2w-home").count() == 1
    home = p.evaluate("state.draft.plan.home")
    assert (home["lat"], home["lon"]) == (38.7969, -75.1538)
    assert "1:50 m" in p.inner_text("#coast-note") and "not for navigation" in p.inner_text("#coast-note")
    assert p.locator("#coast-note").is_visible()
    assert p.get_attribute("#map", "data-tiles") == "http://127.0.0.1:9/{z}/{x}/{y}.png"
    assert p.locator(".tiles").count() == 1
    # a leg out of the area: the check is on its row, and the area stays drawn
    out = plan(ui, PAPER_1.replace("[Mv: 180, 100, 1, n, n]", "[Mv: 180, 900, 1, n, n]"))
    shown(ana, out)
    assert row(p, 4).locator(".item-check[data-code='GEOFENCE_OUTSIDE']").count() == 1
    assert p.locator("path.geofence").count() == 1


def test_approval_with_the_keyboard_alone(ana, ui):
    d = plan(ui, PAPER_1)
    shown(ana, d)
    p = ana.page
    p.locator("body").focus()
    p.evaluate("document.activeElement.blur()")

    def tab_to(predicate: str, limit: int = 250) -> None:
        for _ in range(limit):
            p.keyboard.press("Tab")
            if p.evaluate(f"(() => {{ const e = document.activeElement; return !!e && ({predicate}); }})()"):
                return
        raise AssertionError(f"Tab never reached {predicate}")

    # a command chip: Enter selects its item and shows it on the map
    tab_to("e.classList.contains('chip') && e.dataset.index === '2'")
    p.keyboard.press("Enter")
    p.wait_for_selector("#items li[data-index='2'].selected")
    # on to Approve (past the item rows and the checks), then the dialog's Confirm
    tab_to("e.id === 'approve'")
    p.keyboard.press("Enter")
    p.wait_for_selector("#confirm[open]")
    tab_to("e.id === 'confirm-ok'", 5)
    p.keyboard.press("Enter")
    p.wait_for_function("state.draft && state.draft.approved", timeout=5000)
    assert current(ui)["approved_by"] == "ana"
    # past the actions, the map's command markers: Enter on one selects its item
    tab_to("e.classList.contains('w2w-cmd') && e.dataset.index === '3'")
    assert "command 4, move" in p.evaluate("document.activeElement.getAttribute('aria-label')")
    p.keyboard.press("Enter")
    p.wait_for_selector("#items li[data-index='3'].selected")


def test_checks_work_from_the_keyboard(ana, ui):
    d = plan(ui, PAPER_1.replace("[Cr: 1, 10, cw, a, 1]", "[Cr: 1, 10, cw, d, 400]"))
    shown(ana, d)
    p = ana.page
    li = p.locator("#checks li.error").first
    control = li.locator(".check-text")
    assert control.get_attribute("role") == "button" and control.get_attribute("tabindex") == "0"
    control.focus()
    p.keyboard.press("Enter")
    p.wait_for_selector("#items li[data-index='1'].selected")
    assert li.locator(".lvl.error").count() == 1  # drawn, not a glyph from a missing font


def axe_source() -> str:
    if not AXE.exists():
        if shutil.which("npm") is None:
            pytest.skip("npm is not installed: axe-core cannot be installed")
        r = subprocess.run(["npm", "ci", "--no-audit", "--no-fund"], cwd=JS, capture_output=True, text=True, timeout=300)
        if r.returncode != 0:
            pytest.fail(f"npm ci failed in {JS}: {r.stderr[-500:]}")
    return AXE.read_text()


def serious_violations(page) -> list[str]:
    page.add_script_tag(content=axe_source())
    result = page.evaluate("""async () => {
        const r = await axe.run(document, { runOnly: { type: 'tag', values: ['wcag2a', 'wcag2aa', 'wcag21a', 'wcag21aa'] } });
        return r.violations.map((v) => ({ id: v.id, impact: v.impact, help: v.help,
                                         nodes: v.nodes.slice(0, 3).map((n) => n.target.join(' ') + ': ' + n.failureSummary) }));
    }""")
    return [f"{v['id']} ({v['impact']}): {v['help']}: {v['nodes']}" for v in result if v["impact"] in ("serious", "critical")]


def test_wcag_aa_in_light_and_dark_with_axe_core(ana, ui):
    """With a mission that has an error and a warning on screen (so that banners, checks and
    marked rows are all there), axe-core finds no serious or critical WCAG 2.1 AA violation in
    either theme."""
    d = plan(ui, PAPER_1.replace("[Cr: 1, 10, cw, a, 1]", "[Cr: 1, 10, cw, d, 400]"))
    shown(ana, d)
    p = ana.page
    p.evaluate("showError('not approved: an example of the error banner')")
    for theme in ("dark", "light"):
        if ("dark" in p.get_attribute("body", "class")) != (theme == "dark"):
            p.click("#theme")
        p.wait_for_timeout(50)
        found = serious_violations(p)
        assert not found, f"{theme}: {found}"
        p.screenshot(path=str(screenshot_path(f"page-{theme}.png")))
    assert p.get_attribute("#theme", "aria-label") and p.get_attribute("#help", "aria-label")
    for field in ("#text", "#tokens", "#vehicle-url"):
        name = p.evaluate(f"(() => {{ const e = document.querySelector('{field}'); return (e.labels && e.labels.length ? e.labels[0].textContent : '') + (e.getAttribute('aria-labelledby') ? document.getElementById(e.getAttribute('aria-labelledby')).textContent : ''); }})()")
        assert name.strip(), f"{field} has no accessible name besides its placeholder"


def test_layout_at_1024_by_700_keeps_approve_and_export_in_view(browser, ui):
    d = plan(ui, PAPER_1)
    op = Operator(browser, ui, "ana", viewport=(1024, 700))
    try:
        shown(op, d)
        p = op.page
        p.wait_for_selector(".exports a[data-format='qgc']")  # the formats come from the planner once it is seen
        for sel in ("#approve", "#upload", ".exports a[data-format='qgc']", "#export-unapproved"):
            box = p.locator(sel).bounding_box()
            assert box is not None and box["y"] >= 0 and box["y"] + box["height"] <= 700, f"{sel} is out of view: {box}"
        assert p.locator("#map").bounding_box()["width"] > 500
        p.screenshot(path=str(screenshot_path("page-1024x700.png")))
    finally:
        op.close()


def test_small_defects_name_prompt_sign_out_and_the_text_limit(browser, ui):
    op = Operator(browser, ui, None)
    try:
        p = op.page
        p.evaluate("localStorage.removeItem('w2w.operator')")
        p.reload()
        p.wait_for_selector("#link.ok")
        p.wait_for_function("document.getElementById('banner').textContent.startsWith('Give your name')")
        p.fill("#operator", "cy")
        p.press("#operator", "Tab")
        assert p.locator("#banner").is_hidden()  # the prompt goes once a name is given
        assert p.locator("#signout").is_hidden()  # sign-in is off here: nothing to sign out of
        p.wait_for_function("document.getElementById('text').maxLength === 4000")
        p.fill("#text", "x" * 5000)
        assert len(p.input_value("#text")) == 4000
        assert p.inner_text("#text-count") == "4,000 / 4,000 characters: the limit"
        # a longer text put there by a script is refused here, in words, not with a raw 422
        p.evaluate("document.getElementById('text').value = 'y'.repeat(5000)")
        p.click("#translate")
        assert "at most 4,000" in p.inner_text("#banner") and "5,000 characters" in p.inner_text("#banner")
    finally:
        op.close()
