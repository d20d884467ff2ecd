"""The server as uvicorn runs it: headers bounded, forwarded addresses believed only from
configured proxies, and work still waiting at shutdown answered 503, not 500."""

from __future__ import annotations

import asyncio
import socket
import threading
import time

import httpx
import pytest
from uvicorn.protocols.http.h11_impl import H11Protocol
from websockets.sync.client import connect

from cartpole_ftc.service.server import Server, uvicorn_config
from tests.support.processes import running

from .support import live_server, make_app, wait_until

pytestmark = pytest.mark.anyio


def raw_request(address: str, head: bytes) -> tuple[bytes, float]:
    """Send ``head`` (growing it by 1 MB chunks if it is long) and read what comes back."""
    host, port = address.split(":")
    start = time.perf_counter()
    answer = b""
    with socket.create_connection((host, int(port)), timeout=10) as sock:
        try:
            for offset in range(0, len(head), 1 << 20):
                sock.sendall(head[offset : offset + (1 << 20)])
        except (BrokenPipeError, ConnectionResetError):
            pass  # the server answered and closed while the rest was being sent
        try:
            while chunk := sock.recv(65536):
                answer += chunk
        except ConnectionResetError:
            pass
    return answer, time.perf_counter() - start


def test_an_oversized_header_is_refused_400_at_once_and_health_keeps_answering() -> None:
    with live_server(make_app(max_header_bytes=16 * 1024)) as address:
        big = b"GET /api/health HTTP/1.1\r\nHost: x\r\nX-Big: " + b"a" * (20 << 20) + b"\r\n\r\n"
        answer, seconds = raw_request(address, big)
        assert answer.startswith(b"HTTP/1.1 400")
        assert len(answer) < 1000
        assert seconds < 5
        fits = b"GET /api/health HTTP/1.1\r\nHost: x\r\nConnection: close\r\nX-Ok: "
        fits += b"a" * 8000 + b"\r\n\r\n"  # closed once answered: read to the end at once
        answer, _ = raw_request(address, fits)
        assert answer.startswith(b"HTTP/1.1 200")


def test_the_http_parser_is_h11_with_the_header_bound() -> None:
    # httptools, uvicorn's default when installed, does not bound headers.
    config = uvicorn_config(make_app(), make_app().state.settings, "127.0.0.1", 0)
    assert issubclass(config.http, H11Protocol)
    assert config.h11_max_incomplete_event_size == make_app().state.settings.max_header_bytes
    assert config.proxy_headers is False  # no forwarded address is believed by default


async def test_a_forwarded_address_is_not_believed_by_default() -> None:
    app = make_app(max_client_jobs=1, workers=1)
    with live_server(app) as address:
        release = threading.Event()
        blocker = app.state.pool.submit("elsewhere", release.wait, 10)  # the one worker
        try:
            # The client's one job is taken by a request waiting behind the blocker...
            async with httpx.AsyncClient(base_url=f"http://{address}") as client:
                first = asyncio.create_task(client.post("/api/simulate", json={}))
                await asyncio.sleep(0.3)
                # ...and a second request claiming another address is still that client.
                spoofed = await client.post(
                    "/api/simulate", json={}, headers={"X-Forwarded-For": "10.9.9.9"}
                )
                assert spoofed.status_code == 503
                assert "127.0.0.1" in spoofed.json()["detail"][0]["msg"]
                release.set()
                assert (await first).status_code == 200
        finally:
            release.set()
            blocker.result(5)


def test_work_still_waiting_at_shutdown_is_answered_503_with_retry_after() -> None:
    app = make_app(workers=1)
    sock = socket.socket()
    sock.bind(("127.0.0.1", 0))
    port = sock.getsockname()[1]
    server = Server(uvicorn_config(app, app.state.settings, "127.0.0.1", port, log_level="error"))
    thread = threading.Thread(target=server.run, kwargs={"sockets": [sock]}, daemon=True)
    thread.start()
    wait_until(lambda: server.started, timeout=30)
    release = threading.Event()
    blocker = app.state.pool.submit("someone", release.wait, 10)  # the one worker is busy
    answers: list[httpx.Response] = []
    waiting = threading.Thread(
        target=lambda: answers.append(
            httpx.post(f"http://127.0.0.1:{port}/api/simulate", json={}, timeout=30)
        )
    )
    waiting.start()
    wait_until(lambda: app.state.pool.waiting("127.0.0.1") == 1, timeout=10)
    server.should_exit = True  # as SIGTERM does
    time.sleep(0.3)
    release.set()
    waiting.join(15)
    thread.join(15)
    sock.close()
    assert blocker.done()
    (answer,) = answers
    assert answer.status_code == 503
    assert answer.headers["retry-after"] == "1"
    assert "shutting down" in answer.json()["detail"][0]["msg"]


def test_the_server_starts_the_bulk_process_with_itself_and_ends_it_with_itself() -> None:
    # Started with the server, not with the first batch, which would wait a second for it.
    app = make_app(bulk_process=True)
    with live_server(app):
        bulk = app.state.pool.bulk
        wait_until(lambda: bulk.pid is not None, timeout=30, poll=0.05)
        child = bulk.pid
        assert running(child)
    wait_until(lambda: not running(child), timeout=10)


def slow_head(address: str, pause: float, seconds: float) -> tuple[bytes, float]:
    """Send a request's headers a line every ``pause`` s for up to ``seconds`` s; what came
    back and when the server closed the connection (or ``seconds`` if it never did)."""
    host, port = address.split(":")
    start = time.perf_counter()
    with socket.create_connection((host, int(port)), timeout=seconds) as sock:
        sock.sendall(b"GET /api/health HTTP/1.1\r\nHost: x\r\n")
        try:
            while time.perf_counter() - start < seconds:
                sock.sendall(b"X-Slow: a\r\n")
                time.sleep(pause)
        except (BrokenPipeError, ConnectionResetError):
            return b"", time.perf_counter() - start
        try:
            return sock.recv(1000), time.perf_counter() - start
        except (TimeoutError, ConnectionResetError):
            return b"", time.perf_counter() - start


def test_headers_sent_too_slowly_are_cut_off_and_others_are_served() -> None:
    with live_server(make_app(header_timeout=1.0)) as address:
        answer, seconds = slow_head(address, pause=0.2, seconds=6)
        assert answer == b"" and seconds < 3  # closed unanswered after ~1 s, not 6
        host, port = address.split(":")
        with socket.create_connection((host, int(port)), timeout=5) as sock:
            for _ in range(2):  # a second request on the connection has its own deadline
                time.sleep(0.6)
                sock.sendall(b"GET /api/health HTTP/1.1\r\nHost: x\r\n\r\n")
                assert sock.recv(1000).startswith(b"HTTP/1.1 200")


def test_a_websocket_outlives_the_header_deadline() -> None:
    with (
        live_server(make_app(header_timeout=0.5)) as address,
        connect(f"ws://{address}/api/stream") as ws,
    ):
        time.sleep(1.5)
        ws.send('{"type": "stop"}')
        assert '"stopped"' in ws.recv(timeout=5)
