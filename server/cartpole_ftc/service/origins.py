"""Which pages may open the server's websockets: its own, and origins configured for it.

A browser lets any page open a websocket to any server, sending the page's ``Origin``; the
server must refuse foreign ones itself, or any site a student visits could drive it. A
websocket is accepted when it carries no ``Origin`` (not a browser: a script or the CLI),
when its ``Origin`` is one of ``allowed_origins``, or when it is the server's own: the
``Origin``'s host and port equal the ``Host`` header, and that host is a name this server
answers to (an IP address, ``localhost``, this machine's name, or an allowed origin's host).
The last condition defeats DNS rebinding, where a foreign name is pointed at this server's
address so that the page's origin and the ``Host`` header agree. ``Origin: null`` (a
sandboxed frame or a file) is refused. A refused websocket is closed before it is accepted
(HTTP 403).
"""

from __future__ import annotations

import ipaddress
import socket
from functools import cache
from urllib.parse import urlsplit

from starlette.websockets import WebSocket

from cartpole_ftc.settings import Settings

POLICY_VIOLATION = 1008  # websocket close code


def refusal(origin: str | None, host: str | None, settings: Settings) -> str | None:
    """Why a websocket with these ``Origin`` and ``Host`` headers is refused, or None."""
    if origin is None:
        return None
    origin = origin.rstrip("/")
    allowed = settings.origins()
    if origin in allowed:
        return None
    parts = urlsplit(origin)
    if parts.scheme not in ("http", "https") or not parts.hostname:
        return f"websocket from origin {origin!r} refused: not a web page's origin"
    if host is None or parts.netloc.lower() != host.lower():
        return (
            f"websocket from origin {origin!r} refused: not this server's page; allow it with "
            "CARTPOLE_FTC_ALLOWED_ORIGINS"
        )
    if not _own_name(parts.hostname, tuple(allowed)):
        return (
            f"websocket for host {parts.hostname!r} refused: not a name of this server; "
            "allow it with CARTPOLE_FTC_ALLOWED_ORIGINS"
        )
    return None


async def refuse_foreign(websocket: WebSocket, settings: Settings) -> bool:
    """Close ``websocket`` (403) if its origin is refused; whether it was."""
    reason = refusal(websocket.headers.get("origin"), websocket.headers.get("host"), settings)
    if reason is None:
        return False
    await websocket.close(code=POLICY_VIOLATION, reason=reason[:120])
    return True


def _own_name(hostname: str, allowed_origins: tuple[str, ...]) -> bool:
    hostname = hostname.lower()
    try:
        ipaddress.ip_address(hostname)
    except ValueError:
        pass
    else:
        return True
    allowed_hosts = {urlsplit(origin).hostname for origin in allowed_origins}
    return hostname in _machine_names() or hostname in allowed_hosts


@cache
def _machine_names() -> frozenset[str]:
    """localhost and the names this machine calls itself."""
    names = {"localhost", socket.gethostname().lower()}
    names |= {name + ".local" for name in names if "." not in name}
    return frozenset(names)
