"""The page's vehicle layer in headless Chromium, against the real services and the simulated
vehicle: the icon turned to its heading, the trail, the command in progress marked in the chips
and on the map, progress, the link, and Start / Pause / Abort, each confirmed."""

from __future__ import annotations

import pytest

from tests.stack import RunningStack
from tests.test_ui_browser import ARTIFACTS, Operator, pytestmark  # noqa: F401  (the skips)
from tests.test_vehicle_service import TOKENS
from tests.test_vehicle_system import poll
from tests.vehicle_sim import simulated_vehicle


@pytest.fixture(scope="module")
def stack(tmp_path_factory):
    with simulated_vehicle(time_scale=10) as (_sim, url), RunningStack(
            tmp_path_factory.mktemp("vui"), vessel="vuitest", env={"W2W_VEHICLE_URL": url}) as s:
        yield s


def confirm(page, button: str) -> str:
    page.click(button)
    page.wait_for_selector("#confirm[open]")
    text = page.text_content("#confirm-text")
    page.click("#confirm-ok")
    return text


def test_the_vehicle_is_drawn_flying_and_controlled_from_the_page(browser, stack):
    code, draft = stack.call("POST", "/api/plan", {"tokens": TOKENS, "author": "ana"})
    assert code == 200, draft
    version = draft["version"]
    assert stack.call("POST", "/api/approve", {"version": version, "author": "ana"})[0] == 200
    poll(stack, lambda v: v["state"] and v["state"]["link"] == "ok", 20, "the link up")
    assert stack.call("POST", "/api/upload", {"version": version, "author": "ana"})[0] == 202
    poll(stack, lambda v: v["progress"] and v["progress"]["state"] == "loaded", 30, "the mission loaded")

    ana = Operator(browser, stack, "ana")
    p = ana.page
    p.wait_for_selector("#vehicle-link.ok")
    p.wait_for_selector("#vehicle-start:not([disabled])")
    assert p.is_disabled("#vehicle-pause")
    text = confirm(p, "#vehicle-start")
    assert f"Start version {version} on the vehicle" in text and "as ana" in text
    p.wait_for_selector("#vehicle-panel[data-state='running']")
    p.wait_for_function("+document.getElementById('map').dataset.vehicleTrail > 5", timeout=15000)
    assert "rotate(" in p.get_attribute(".w2w-vehicle", "style")  # the icon is turned to the heading
    p.wait_for_selector("#vehicle-panel[data-command='1']", timeout=15000)  # the first move, after the start
    assert p.get_attribute(".chip.current", "data-index") == "1"
    assert p.locator("path.w2w-current").count() == 1  # and its leg on the map
    assert "to go · ETA" in p.text_content("#vehicle-mission")
    assert p.evaluate("document.getElementById('vehicle-progress').value") > 0
    confirm(p, "#vehicle-pause")
    p.wait_for_selector("#vehicle-panel[data-state='paused']")
    p.wait_for_selector("#vehicle-start:not([disabled])")
    assert "ana: paused: holding position" in p.text_content("#vehicle-event")
    confirm(p, "#vehicle-abort")
    p.wait_for_selector("#vehicle-panel[data-state='aborted']")
    ARTIFACTS.mkdir(exist_ok=True)
    p.screenshot(path=str(ARTIFACTS / "vehicle.png"))
    ana.close()
