"""Shared pieces of the page's browser tests: Debian's Chromium through Playwright, an operator's
browser context that may reach only this machine, and the UI served alone over an in-memory bus
with a real planner (no Zenoh, no translator) for tests of the page itself."""

from __future__ import annotations

import contextlib
import json
import os
import shutil
import threading
import urllib.request
from pathlib import Path
from urllib.parse import urlparse

import pytest

from services.ui.app import VENDOR, WEB

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
playwright_api = pytest.importorskip("playwright.sync_api", reason="playwright is not installed")
BROWSER_MARKS = [
    pytest.mark.skipif(CHROMIUM is None, reason="Debian's chromium is not installed (make browser installs it)"),
    pytest.mark.skipif(not all((WEB / "node_modules" / sub).is_dir() for sub in VENDOR.values()),
                       reason="the page's npm packages are not installed (make web)"),
]
ARTIFACTS = Path(__file__).parent / "artifacts"


def screenshot_path(name: str) -> Path:
    """Where a test's screenshot goes: the committed one (``tests/artifacts/<name>``) only when
    ``W2W_SCREENSHOTS=1`` asks to refresh them, else an ignored ``<name>.latest.png`` beside it,
    so that running the tests leaves the tree as it was."""
    ARTIFACTS.mkdir(exist_ok=True)
    if os.environ.get("W2W_SCREENSHOTS") == "1":
        return ARTIFACTS / name
    return ARTIFACTS / (Path(name).stem + ".latest.png")
ARGS = ["--headless=new", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
        "--disable-background-networking", "--disable-component-update", "--disable-sync"]


@contextlib.contextmanager
def launched_browser():
    with playwright_api.sync_playwright() as p:
        b = p.chromium.launch(executable_path=CHROMIUM, args=ARGS)
        try:
            yield b
        finally:
            b.close()


class Operator:
    """One browser context: an operator's screen, offline except for this machine."""

    def __init__(self, browser, stack, name: str | None, viewport=(1280, 800)) -> None:
        self.ctx = browser.new_context(viewport={"width": viewport[0], "height": viewport[1]})
        self.blocked: list[str] = []
        self.errors: list[str] = []
        self.ctx.route("**/*", self._only_local)
        self.page = self.ctx.new_page()
        self.page.on("pageerror", lambda e: self.errors.append(str(e)))
        self.page.goto(stack.base + "/")
        if name is not None:
            self.page.fill("#operator", name)
            self.page.press("#operator", "Tab")
        self.page.wait_for_selector("#link.ok")

    def _only_local(self, route) -> None:
        host = urlparse(route.request.url).hostname
        if host in ("127.0.0.1", "localhost") or route.request.url.startswith("data:"):
            route.continue_()
        else:
            self.blocked.append(route.request.url)
            route.abort("internetdisconnected")

    def layers(self) -> int:
        return int(self.page.get_attribute("#map", "data-command-layers"))

    def vertices(self) -> int:
        return int(self.page.get_attribute("#map", "data-path-vertices"))

    def wait_version(self, version: int) -> None:
        self.page.wait_for_function(f"state.draft && state.draft.version >= {version}", timeout=5000)

    def close(self) -> None:
        assert not self.blocked, f"the page tried to reach the network: {self.blocked}"
        assert not self.errors, self.errors
        self.ctx.close()


class ServedUI:
    """The UI alone (real planner wiring over an in-memory bus) served by uvicorn on a free port."""

    def __init__(self, base: str) -> None:
        self.base = base

    def call(self, method: str, path: str, body: dict | None = None) -> tuple[int, dict | None]:
        req = urllib.request.Request(self.base + path, method=method,
                                     data=None if body is None else json.dumps(body).encode(),
                                     headers={"content-type": "application/json"})
        try:
            with urllib.request.urlopen(req, timeout=30) as r:
                text = r.read()
                return r.status, json.loads(text) if text else None
        except urllib.error.HTTPError as e:
            return e.code, json.loads(e.read() or b"null")


@contextlib.contextmanager
def served_ui(tmp: Path, users: Path | None = None, ui: dict | None = None, **planner):
    """Yield a `ServedUI`; ``planner`` are the planner's settings (``geofence=…``), ``ui`` the UI's."""
    import uvicorn

    from services.ui.app import UISettings, create_app
    from shared.bus import MemoryBus, MemoryHub
    from tests.planner_util import planner_on
    from tests.stack import free_port

    hub = MemoryHub()
    planner_bus, ui_bus = MemoryBus("v", hub), MemoryBus("v", hub)
    port = free_port()
    with planner_on(planner_bus, tmp, **planner):
        server = uvicorn.Server(uvicorn.Config(
            create_app(UISettings(vessel="v", users=users, port=port, **(ui or {})), bus=ui_bus),
            host="127.0.0.1", port=port, log_level="warning"))
        thread = threading.Thread(target=server.run, daemon=True)
        thread.start()
        try:
            while not server.started:
                if not thread.is_alive():
                    raise RuntimeError("the UI did not start")
                threading.Event().wait(0.02)
            yield ServedUI(f"http://127.0.0.1:{port}")
        finally:
            server.should_exit = True
            thread.join(10)
            planner_bus.close()
            ui_bus.close()
