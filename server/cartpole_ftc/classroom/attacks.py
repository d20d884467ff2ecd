"""The bad student: the attacks of the classroom load's abusive client, each timed with its
answer's size (s, bytes).

From one address: a body of a million gains, a batch of 100,000 runs, a 1 MB websocket
message, a 100 MB header, websockets from a foreign origin, while ten maximal batches run
at once; and from a second address (the first is at its limit with its maximal batches),
ten legal batches at once whose trajectories weigh ~100 MB each. A server that holds
answers each at once with a refusal, and keeps serving the class meanwhile.
"""

from __future__ import annotations

import asyncio
import contextlib
import json
import time
from collections.abc import Awaitable, Callable
from dataclasses import dataclass, field
from typing import Any

import httpx
from websockets.asyncio.client import connect
from websockets.exceptions import ConnectionClosed, InvalidStatus
from websockets.typing import Origin

from cartpole_ftc.classroom.tab import SUBPROTOCOL

JSON = {"content-type": "application/json"}
ATTACKER = "127.0.9.9"
ACCOMPLICE = "127.0.9.10"
HEAVY_ANSWERS = 10  # at once
MAXIMAL_BATCH = {"base": {"duration": 40.0}, "grid": {"initial_state.x": [0.5] * 10_000}}
HEAVY_ANSWER = {  # ~1 kB asking for ~500,000 samples of trajectories
    "base": {"duration": 10.0, "output_period": 0.001},
    "grid": {"controller.gamma": [1.0 + i / 100 for i in range(49)]},
    "include_trajectories": True,
}

Action = Callable[[], Awaitable[tuple[str, int]]]


@dataclass
class AttackLog:
    """What the attacks met: (name, outcome, seconds, answer bytes) of each that ended, and
    (name, seconds waited) of each still unanswered when the class ended."""

    done: list[tuple[str, str, float, int]] = field(default_factory=list)
    unanswered: list[tuple[str, float]] = field(default_factory=list)
    pending: dict[int, tuple[str, float]] = field(default_factory=dict)  # name, start (s)

    def close(self) -> None:
        """The attacks still under way become unanswered."""
        now = time.monotonic()
        self.unanswered = [(name, now - since) for name, since in self.pending.values()]
        self.pending.clear()


async def attack(log: AttackLog, name: str, action: Action) -> None:
    """Run one attack; log its outcome, seconds and answer size."""
    start = time.monotonic()
    key = id(action)
    log.pending[key] = (name, start)
    try:
        outcome, size = await action()
    except Exception as error:  # an attack may end in any way; the log says how
        outcome, size = f"{type(error).__name__}", 0
    finally:
        log.pending.pop(key, None)
    log.done.append((name, outcome, time.monotonic() - start, size))


async def abuse(url: str, log: AttackLog, stop: asyncio.Event) -> None:
    """The bad student's attacks, one after another, while ten maximal batches run."""
    transport = httpx.AsyncHTTPTransport(local_address=ATTACKER)
    host = url.removeprefix("http://")
    async with httpx.AsyncClient(transport=transport, timeout=120) as client:

        async def post(path: str, body: Any) -> tuple[str, int]:
            text = json.dumps(body, separators=(",", ":"))
            answer = await client.post(url + path, content=text, headers=JSON)
            return str(answer.status_code), len(answer.content)

        batches = [
            asyncio.create_task(
                attack(log, "maximal batch", lambda: post("/api/batch", MAXIMAL_BATCH))
            )
            for _ in range(10)
        ]
        await asyncio.sleep(1)
        gains = {"controller": {"beta": [0] * 900_000}}  # 1.8 MB
        await attack(log, "900,000 gains (1.8 MB)", lambda: post("/api/simulate", gains))
        runs = {"runs": [{}] * 100_000}
        await attack(log, "batch of 100,000 runs", lambda: post("/api/batch", runs))
        await attack(log, "1 MB stream message", lambda: big_message(host))
        await attack(log, "100 MB header", lambda: big_header(host))
        await attack(log, "stream from Origin evil", lambda: foreign(host, "/api/stream"))
        await attack(log, "page socket from Origin evil", lambda: foreign(host, "/"))
        await asyncio.gather(*(heavy(url, log) for _ in range(HEAVY_ANSWERS)))
        await stop.wait()
        for task in batches:
            task.cancel()


async def heavy(url: str, log: AttackLog) -> None:
    """A legal ~1 kB batch whose trajectories weigh ~100 MB, read and thrown away, from a
    second address (the first is at its limit with its maximal batches)."""

    async def read() -> tuple[str, int]:
        size = 0
        transport = httpx.AsyncHTTPTransport(local_address=ACCOMPLICE)
        async with (
            httpx.AsyncClient(transport=transport, timeout=300) as client,
            client.stream("POST", url + "/api/batch", json=HEAVY_ANSWER) as answer,
        ):
            async for chunk in answer.aiter_bytes():
                size += len(chunk)
        return str(answer.status_code), size

    await attack(log, "~100 MB of trajectories", read)


async def big_message(host: str) -> tuple[str, int]:
    """A start message of 1 MB on /api/stream: what comes back."""
    async with connect(f"ws://{host}/api/stream", max_size=None, local_addr=(ATTACKER, 0)) as ws:
        body = {"type": "start", "request": {"controller": {"beta": [0] * 500_000}}}
        try:
            await ws.send(json.dumps(body))
            answer = await asyncio.wait_for(ws.recv(), 30)
        except ConnectionClosed as closed:
            return f"closed {closed.rcvd.code if closed.rcvd else '?'}", 0
        return json.loads(answer)["type"], len(answer)


async def big_header(host: str) -> tuple[str, int]:
    """A request whose one header is 100 MB: how the server answers, and when."""
    name, port = host.rsplit(":", 1)
    reader, writer = await asyncio.open_connection(name, int(port), local_addr=(ATTACKER, 0))
    writer.write(b"GET /api/health HTTP/1.1\r\nHost: " + host.encode() + b"\r\nX-Big: ")
    chunk = b"a" * (1 << 20)
    answer = b""
    try:
        for _ in range(100):
            writer.write(chunk)
            await writer.drain()
            with contextlib.suppress(TimeoutError):
                answer += await asyncio.wait_for(reader.read(65536), 0.001)
            if answer:
                break
        else:
            writer.write(b"\r\n\r\n")
            await writer.drain()
            answer = await asyncio.wait_for(reader.read(65536), 60)
    except (ConnectionError, OSError):
        pass
    finally:
        writer.close()
    status = answer.split(b"\r\n", 1)[0].decode(errors="replace") or "connection closed"
    return status, len(answer)


async def foreign(host: str, path: str) -> tuple[str, int]:
    """A websocket opened by a page of another site: accepted or refused."""
    protocols = [SUBPROTOCOL] if path == "/" else None
    try:
        async with connect(
            f"ws://{host}{path}",
            origin=Origin("http://evil.example"),
            subprotocols=protocols,
            local_addr=(ATTACKER, 0),
        ):
            return "accepted", 0
    except InvalidStatus as refused:
        return f"refused {refused.response.status_code}", 0
