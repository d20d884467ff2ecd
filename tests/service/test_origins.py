"""Which pages may open the websockets: the server's own, configured origins, non-browsers."""

from __future__ import annotations

import pytest
from fastapi.testclient import TestClient
from starlette.websockets import WebSocketDisconnect

from cartpole_ftc.service.origins import refusal
from cartpole_ftc.settings import Settings

from .support import make_app

OWN = Settings()
BEHIND_A_NAME = Settings(allowed_origins="https://ftc.school.example, http://lab:8080/")


@pytest.mark.parametrize(
    ("origin", "host", "settings"),
    [
        (None, "anything", OWN),  # not a browser: a script, the CLI
        ("http://127.0.0.1:8000", "127.0.0.1:8000", OWN),
        ("http://192.168.1.20:8000", "192.168.1.20:8000", OWN),
        ("http://[::1]:8000", "[::1]:8000", OWN),
        ("http://localhost:8000", "localhost:8000", OWN),
        ("https://ftc.school.example", "127.0.0.1:8000", BEHIND_A_NAME),  # a proxy's Host
        ("http://lab:8080", "lab:8080", BEHIND_A_NAME),
    ],
)
def test_accepted(origin: str | None, host: str, settings: Settings) -> None:
    assert refusal(origin, host, settings) is None


@pytest.mark.parametrize(
    ("origin", "host", "settings", "words"),
    [
        ("http://evil.example", "127.0.0.1:8000", OWN, "not this server's page"),
        ("null", "127.0.0.1:8000", OWN, "not a web page's origin"),
        ("file://", "127.0.0.1:8000", OWN, "not a web page's origin"),
        ("http://127.0.0.1:9999", "127.0.0.1:8000", OWN, "not this server's page"),
        # DNS rebinding: a foreign name pointed at this server; Origin and Host agree.
        ("http://evil.example:8000", "evil.example:8000", OWN, "not a name of this server"),
        ("https://other.school.example", "x", BEHIND_A_NAME, "not this server's page"),
    ],
)
def test_refused(origin: str, host: str, settings: Settings, words: str) -> None:
    reason = refusal(origin, host, settings)
    assert reason is not None
    assert words in reason


def test_a_refusal_says_how_to_allow_an_origin() -> None:
    reason = refusal("http://evil.example", "127.0.0.1:8000", OWN)
    assert reason is not None and "CARTPOLE_FTC_ALLOWED_ORIGINS" in reason


@pytest.mark.parametrize("origin", ["http://evil.example", "null"])
def test_the_stream_refuses_a_foreign_page(origin: str) -> None:
    with TestClient(make_app()) as client:
        with (
            pytest.raises(WebSocketDisconnect) as refused,
            client.websocket_connect("/api/stream", headers={"origin": origin}),
        ):
            pass
        assert refused.value.code == 1008
        # The server's own page still streams.
        own = {"origin": "http://127.0.0.1:8000", "host": "127.0.0.1:8000"}
        with client.websocket_connect("/api/stream", headers=own) as ws:
            ws.send_json({"type": "start", "request": {"duration": 0.05}, "speed": 0})
            assert ws.receive_json()["type"] == "meta"
