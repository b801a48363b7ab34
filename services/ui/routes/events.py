"""The WebSocket: every change to the browser as a typed event (`shared.messages.UIEvent`),
and an operator's microphone from the browser to the ASR service."""

from __future__ import annotations

import asyncio
import json
import logging
import secrets

from fastapi import APIRouter, HTTPException, WebSocket
from pydantic import ValidationError

from shared.keys import BadKeyName, check_name
from shared.language import first_problem
from shared.messages import AudioChunk, DraftEvent, ErrorEvent, ServicesEvent

from ..auth import COOKIE
from ..deps import AuthDep, BusDep, LiveDep, SettingsDep
from ..guard import request_refusal

log = logging.getLogger("w2w.ui")
router = APIRouter(prefix="/api")


def audio_event(text: str) -> tuple[AudioChunk, str | None] | str:
    """A browser's audio message and the operator it names, or the reason it is refused."""
    try:
        obj = json.loads(text)
    except json.JSONDecodeError as exc:
        return f"not JSON: {exc.msg}"
    if not isinstance(obj, dict) or obj.get("type") != "audio":
        return "only {\"type\": \"audio\", …} messages are accepted here"
    obj.pop("type")
    operator = obj.pop("operator", None)
    if operator is not None and (not isinstance(operator, str) or not 0 < len(operator) <= 100):
        return "bad audio chunk: operator: a name of 1–100 characters"
    try:
        return AudioChunk.model_validate(obj), operator
    except ValidationError as exc:
        where, what = first_problem(exc)
        return f"bad audio chunk: {where}: {what}"


def own_stream(client_id: str, chunk: AudioChunk) -> AudioChunk | str:
    """The chunk under a stream id that starts with its browser connection's, so that transcripts
    find their way back to that browser and no page can speak into another's stream."""
    stream = f"{client_id}.{chunk.stream_id}"
    try:
        check_name(stream, "audio stream")
    except BadKeyName as exc:
        return str(exc)
    return chunk.model_copy(update={"stream_id": stream})


@router.websocket("/ws")
async def events(ws: WebSocket, bus: BusDep, live: LiveDep, auth: AuthDep, settings: SettingsDep) -> None:
    """Server → browser: every change (draft, services, transcripts, upload, position).
    Browser → server: audio chunks for the ASR service (an operator's, not a viewer's)."""
    refusal = request_refusal(settings, "WS", ws.headers)
    if refusal is not None:
        log.warning("refused a WebSocket: %s", refusal)
        await ws.close(code=4403, reason=refusal[:120])
        return
    try:
        user = auth.user(ws.cookies.get(COOKIE))
    except HTTPException as exc:
        await ws.close(code=4401, reason=str(exc.detail))
        return
    await ws.accept()
    loop = asyncio.get_running_loop()
    q = live.add_client(loop)
    client_id = secrets.token_hex(4)

    async def outgoing() -> None:
        await ws.send_text(ServicesEvent(data=live.services()).model_dump_json())
        if live.draft is not None:
            await ws.send_text(DraftEvent(data=live.draft).model_dump_json())
        while True:
            await ws.send_text((await q.get()).model_dump_json())

    async def incoming() -> None:
        while True:
            event = audio_event(await ws.receive_text())
            if not isinstance(event, str) and not user.may("operator"):
                event = f"{user.name} is a {user.role}: only an operator may speak a mission"
            if not isinstance(event, str):
                chunk, claimed = event
                event = own_stream(client_id, chunk)
            if isinstance(event, str):
                await ws.send_text(ErrorEvent(detail=event).model_dump_json())
                continue
            live.own_stream(event.stream_id, (loop, q), auth.author(user, claimed or "someone"))
            await asyncio.to_thread(bus.publish, bus.keys.audio(event.stream_id), event)

    tasks = [asyncio.create_task(outgoing()), asyncio.create_task(incoming())]
    try:
        await asyncio.wait(tasks, return_when=asyncio.FIRST_COMPLETED)
    finally:
        for t in tasks:
            t.cancel()
        live.remove_client(loop, q)
