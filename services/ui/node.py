"""UI service process: the FastAPI app under uvicorn."""

from __future__ import annotations

import uvicorn

from .app import UISettings, create_app


def main(settings: UISettings) -> int:
    uvicorn.run(create_app(settings), host=settings.host, port=settings.port, log_level="info")
    return 0
