"""The page: its static files, the npm libraries it uses, and ``/``."""

from __future__ import annotations

from pathlib import Path

from fastapi import FastAPI
from fastapi.responses import FileResponse, HTMLResponse, Response
from fastapi.staticfiles import StaticFiles

WEB = Path(__file__).with_name("web")
# Only these parts of the npm packages are served: the page's libraries and the coastline.
VENDOR = {"leaflet": "leaflet/dist", "topojson": "topojson-client/dist", "world-atlas": "world-atlas"}


def mount_web(app: FastAPI) -> None:
    app.mount("/static", StaticFiles(directory=WEB / "static"), name="static")
    missing = [pkg for pkg, sub in VENDOR.items() if not (WEB / "node_modules" / sub).is_dir()]
    for name, sub in VENDOR.items():
        if name not in missing:
            app.mount(f"/vendor/{name}", StaticFiles(directory=WEB / "node_modules" / sub), name=f"vendor-{name}")

    @app.get("/", include_in_schema=False)
    def index() -> Response:
        if missing:
            return HTMLResponse(f"<h1>Word2Wave</h1><p>The map page needs its web libraries: run <code>npm ci</code> in "
                                f"<code>{WEB}</code> (or <code>make run</code>). Missing: {', '.join(missing)}.</p>",
                                status_code=503)
        return FileResponse(WEB / "static" / "index.html")
