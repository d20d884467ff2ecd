"""``/guide/``: the guides of ``web/docs/`` as pages, and their list (see :mod:`.guides`)."""

from __future__ import annotations

from fastapi import APIRouter, HTTPException, Response

from cartpole_ftc.viewer import guides
from cartpole_ftc.viewer.pages import NO_CACHE

router = APIRouter(prefix=guides.ROUTE.rstrip("/"), include_in_schema=False)


@router.get("/")
def index() -> Response:
    """Every guide, with what it covers."""
    return Response(guides.index_page(), media_type="text/html", headers=NO_CACHE)


@router.get("/{name}")
def guide(name: str) -> Response:
    """One guide as a page; 404 for a name that is none of theirs."""
    page = guides.page(name)
    if page is None:
        raise HTTPException(status_code=404, detail=f"no guide {name!r}")
    return Response(page, media_type="text/html", headers=NO_CACHE)
