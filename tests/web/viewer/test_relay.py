"""Facts about the one-port relay of viser's websocket."""

from __future__ import annotations

import contextlib
import socket
import threading
from collections.abc import Iterator
from contextlib import contextmanager

import pytest
import viser
from starlette.websockets import WebSocketDisconnect

from cartpole_ftc.viewer.hosts import PageHost, PageHosts
from cartpole_ftc.viewer.relay import chosen_subprotocol, sendable

PROTOCOL = f"viser-v{viser.__version__}"


def test_the_viser_subprotocol_is_picked_among_those_offered():
    assert chosen_subprotocol(["chat", PROTOCOL]) == PROTOCOL
    assert chosen_subprotocol(["chat"]) is None


def test_reserved_close_codes_are_replaced_by_sendable_ones():
    assert sendable(None) == 1000
    assert sendable(1005) == 1000
    assert sendable(1006) == 1011
    assert sendable(4001) == 4001


def test_the_page_socket_is_accepted_with_its_subprotocol_and_carries_viser_messages(
    app_client,
):
    with app_client.websocket_connect("/", subprotocols=[PROTOCOL]) as socket:
        assert socket.accepted_subprotocol == PROTOCOL
        first = socket.receive_bytes()
        assert len(first) > 0


def test_a_socket_without_the_subprotocol_is_refused(app_client):
    with pytest.raises(WebSocketDisconnect) as refused, app_client.websocket_connect("/"):
        pass
    assert refused.value.code == 1002


def test_viser_s_own_close_code_passes_through(app_client):
    with (
        app_client.websocket_connect("/", subprotocols=["viser-v0.0.0"]) as socket,
        pytest.raises(WebSocketDisconnect) as closed,
    ):
        socket.receive_bytes()
    assert closed.value.code == 1002
    assert "Version mismatch" in closed.value.reason


@pytest.mark.parametrize(
    "origin", ["http://evil.example", "null", "http://testserver.evil.example"]
)
def test_a_page_of_another_origin_cannot_open_the_page_socket(app_client, origin):
    headers = {"origin": origin}
    with (
        pytest.raises(WebSocketDisconnect) as refused,
        app_client.websocket_connect("/", subprotocols=[PROTOCOL], headers=headers),
    ):
        pass
    assert refused.value.code == 1008


def test_the_page_socket_opens_from_the_server_s_own_origin(app_client):
    headers = {"origin": "http://127.0.0.1:8000", "host": "127.0.0.1:8000"}
    with app_client.websocket_connect("/", subprotocols=[PROTOCOL], headers=headers) as socket:
        assert len(socket.receive_bytes()) > 0


class Running:
    """A stand-in for a page process that polls as running (as a dying one still does)."""

    pid = 0

    def poll(self) -> None:
        return None


def closed_port() -> int:
    """A loopback port nothing listens on."""
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return probe.getsockname()[1]


@contextmanager
def dropping_port() -> Iterator[int]:
    """A loopback port that accepts connections and closes them at once, as a dying page
    process's socket does."""
    listener = socket.create_server(("127.0.0.1", 0))

    def drop() -> None:
        with contextlib.suppress(OSError):  # the listener closed: the test is over
            while True:
                listener.accept()[0].close()

    threading.Thread(target=drop, daemon=True).start()
    try:
        yield listener.getsockname()[1]
    finally:
        listener.close()


@pytest.fixture(params=["refusing", "dropping"])
def dying_port(request) -> Iterator[int]:
    """The port of a page process that is dying: refusing connections, or dropping them."""
    if request.param == "refusing":
        yield closed_port()
    else:
        with dropping_port() as port:
            yield port


@contextmanager
def page_hosts(app_client, hosts: list[PageHost]) -> Iterator[None]:
    """The app's tabs sent to ``hosts`` for the test's length."""
    app_client.app.state.page_hosts = PageHosts(hosts)
    try:
        yield
    finally:
        app_client.app.state.page_hosts = None


def test_a_tab_a_dying_page_process_does_not_take_goes_to_the_next_living_one(
    app_client, dying_port
):
    dying = PageHost(Running(), dying_port)  # the emptier one
    living = PageHost(Running(), app_client.app.state.viser.get_port(), tabs=1)
    with page_hosts(app_client, [dying, living]):
        with app_client.websocket_connect("/", subprotocols=[PROTOCOL]) as page:
            assert len(page.receive_bytes()) > 0  # drawn by the living one
            assert (dying.tabs, living.tabs) == (0, 2)
        assert (dying.tabs, living.tabs) == (0, 1)  # every tab counted off when it closes


def test_a_tab_that_no_page_process_takes_is_closed_1011(app_client):
    hosts = [PageHost(Running(), closed_port()) for _ in range(2)]
    with (
        page_hosts(app_client, hosts),
        app_client.websocket_connect("/", subprotocols=[PROTOCOL]) as page,
        pytest.raises(WebSocketDisconnect) as closed,
    ):
        page.receive_bytes()
    assert closed.value.code == 1011
    assert [host.tabs for host in hosts] == [0, 0]
