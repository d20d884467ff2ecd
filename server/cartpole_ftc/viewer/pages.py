"""The page's HTTP side: viser's installed client at ``/``, our pages from ``web/``.

``/`` is viser's own single-file client from the installed package (its version must match
the server's exactly), sent with ``Cache-Control: no-cache`` so that an upgrade is never
mixed with a cached page; only its title, one script (``web/page.js``) and one style sheet
(``web/page.css``) are ours. Once
the class is full it is the page that says so instead. The files of ``web/`` ship inside the
package as ``cartpole_ftc.web``: ``/about`` is the method page and ``/web/<name>`` any
other file there (styles, images). Nothing here links outside the server.
"""

from __future__ import annotations

import mimetypes
from functools import lru_cache
from importlib.resources import files
from importlib.resources.abc import Traversable
from pathlib import Path

import viser
from fastapi import APIRouter, HTTPException, Request, Response

from cartpole_ftc.viewer.capacity import RETRY_AFTER

VISER_INDEX = Path(viser.__file__).parent / "client" / "build" / "index.html"
TITLE = "cartpole-ftc — finite-time stabilisation of the cart–pole"
NO_CACHE = {"Cache-Control": "no-cache"}

router = APIRouter(include_in_schema=False)


@lru_cache
def viewer_index() -> bytes:
    """viser's client page with our title, ``web/page.js`` (the address and the keys),
    which must run before viser's client reads the page's address, and ``web/page.css``
    (folders, the phone's sheet), after viser's styles so that it wins."""
    text = VISER_INDEX.read_text(encoding="utf-8")
    ours = f'<title>{TITLE}</title><script src="/web/page.js"></script>'
    text = text.replace("<title>Viser</title>", ours, 1)
    style = '<link rel="stylesheet" href="/web/page.css">'
    return text.replace("</head>", style + "</head>", 1).encode()


def web_files() -> dict[str, Traversable]:
    """Every file of the ``web/`` folder by its path relative to it, e.g. ``img/run.png``."""
    found: dict[str, Traversable] = {}

    def walk(folder: Traversable, prefix: str) -> None:
        for entry in folder.iterdir():
            if entry.name.startswith((".", "__")):
                continue
            if entry.is_dir():
                walk(entry, f"{prefix}{entry.name}/")
            elif not entry.name.endswith(".py"):
                found[f"{prefix}{entry.name}"] = entry

    walk(files("cartpole_ftc.web"), "")
    return found


def web_file(name: str) -> Response:
    """One file of ``web/`` with its media type; 404 for anything else."""
    entry = web_files().get(name)
    if entry is None:
        raise HTTPException(status_code=404, detail=f"no page {name!r}")
    media_type = mimetypes.guess_type(name)[0] or "application/octet-stream"
    return Response(entry.read_bytes(), media_type=media_type, headers=NO_CACHE)


@router.get("/")
def index(request: Request) -> Response:
    """The interactive page: viser's client, which then opens its websocket on ``/``; or,
    once the class is full, the page that says so (503)."""
    capacity = request.app.state.capacity
    if capacity.full:
        headers = {**NO_CACHE, "Retry-After": str(RETRY_AFTER)}
        return Response(capacity.full_page(), 503, media_type="text/html", headers=headers)
    return Response(viewer_index(), media_type="text/html", headers=NO_CACHE)


@router.get("/about")
def about() -> Response:
    """The method in brief, the chapter's printing errors, how to read the plots."""
    return web_file("about.html")


@router.get("/web/{name:path}")
def asset(name: str) -> Response:
    """A file of the ``web/`` folder (CSS, images)."""
    return web_file(name)
