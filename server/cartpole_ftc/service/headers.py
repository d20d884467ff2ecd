"""Security headers on every HTTP answer: pages, API, docs, errors.

- ``X-Content-Type-Options: nosniff``: a browser takes each answer as its declared type.
- ``Content-Security-Policy`` with ``frame-ancestors 'none'`` and ``X-Frame-Options: DENY``
  (for older browsers): no other site may frame the page and trick a click.
- ``Referrer-Policy: no-referrer``: links out of the page do not carry its address.
- The CSP allows only this origin's own resources: scripts, styles, images, fonts, and
  connections (its websockets included: ``'self'`` covers ``ws:``/``wss:`` to the same
  host; ``data:`` and ``blob:`` are the page's own decoded data). Swagger UI (``/docs``)
  starts from an inline script, and viser's client is one HTML file whose inline script
  decompresses the application and inserts it as an inline module, so inline scripts are
  allowed (none of the pages echoes user input); both insert inline styles. The 3D page
  (``/`` alone) may also evaluate code (``'unsafe-eval'``): the WebAssembly bindings in
  viser's client build their calls with ``Function()`` (Emscripten's embind).
"""

from __future__ import annotations

from starlette.datastructures import MutableHeaders
from starlette.types import ASGIApp, Message, Receive, Scope, Send


def _policy(script_src: str) -> str:
    return "; ".join(
        [
            "default-src 'self'",
            f"script-src {script_src}",
            "style-src 'self' 'unsafe-inline'",
            "img-src 'self' data: blob:",
            "font-src 'self' data:",
            "connect-src 'self' data: blob:",
            "worker-src 'self' blob:",
            "object-src 'none'",
            "base-uri 'self'",
            "form-action 'self'",
            "frame-ancestors 'none'",
        ]
    )


CONTENT_SECURITY_POLICY = _policy("'self' 'unsafe-inline'")
PAGE_POLICY = _policy("'self' 'unsafe-inline' 'unsafe-eval'")  # the 3D page at /
PAGE_PATH = "/"
SECURITY_HEADERS = {
    "X-Content-Type-Options": "nosniff",
    "X-Frame-Options": "DENY",
    "Referrer-Policy": "no-referrer",
    "Content-Security-Policy": CONTENT_SECURITY_POLICY,
}


class SecurityHeaders:
    """ASGI middleware adding :data:`SECURITY_HEADERS` to every HTTP response."""

    def __init__(self, app: ASGIApp) -> None:
        self.app = app

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return

        async def send_with_headers(message: Message) -> None:
            if message["type"] == "http.response.start":
                headers = MutableHeaders(scope=message)
                for name, value in SECURITY_HEADERS.items():
                    headers.setdefault(name, value)
                if scope["path"] == PAGE_PATH:
                    headers["Content-Security-Policy"] = PAGE_POLICY
            await send(message)

        await self.app(scope, receive, send_with_headers)
