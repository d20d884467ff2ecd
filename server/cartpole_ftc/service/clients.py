"""Who a client is, for fair shares and per-client limits: its network address.

A client is the address its connection comes from. Behind a reverse proxy every connection
comes from the proxy, so the address the proxy reports (``X-Forwarded-For``) is believed
instead, but only from the proxies listed in ``trusted_proxies`` (off by default: anyone
could otherwise claim to be anyone). uvicorn applies that rule before the app sees the
connection (``serve`` passes the list as ``forwarded_allow_ips``), so the address here is
always ``scope["client"]``.
"""

from __future__ import annotations

from starlette.requests import HTTPConnection

UNKNOWN = "unknown"  # a connection without an address (an in-process test client)


def client_of(connection: HTTPConnection) -> str:
    """The client's key: its address (IPv4 or IPv6 text)."""
    return connection.client.host if connection.client else UNKNOWN
