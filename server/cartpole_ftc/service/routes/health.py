"""``GET /api/health``: the service is up, which version it runs, and how its page
processes are."""

from __future__ import annotations

from typing import Literal

from fastapi import APIRouter, Request
from pydantic import BaseModel, Field

import cartpole_ftc

router = APIRouter(prefix="/api", tags=["health"])


class PageProcess(BaseModel):
    """One process that draws the page's tabs."""

    pid: int = Field(description="its process id")
    port: int = Field(description="its loopback viser port")
    alive: bool = Field(description="false: it has died and is being replaced (no new tabs)")
    tabs: int = Field(description="tabs it draws")


class Health(BaseModel):
    """The service answers."""

    status: Literal["ok"] = Field(description="always ok when the service answers")
    version: str = Field(description="version of cartpole-ftc")
    page_processes: list[PageProcess] | None = Field(
        None,
        description="the page processes (CARTPOLE_FTC_PAGE_PROCESSES > 1); null when the "
        "page is drawn in the server's own process or not served",
    )
    page_processes_replaced: int | None = Field(
        None,
        description="page processes that died and were replaced since the start; null "
        "without page processes",
    )


@router.get("/health", response_model_exclude_none=True)
async def health(request: Request) -> Health:
    """Whether the service answers (it does so while simulations run), and the state of
    its page processes."""
    hosts = getattr(request.app.state, "page_hosts", None)
    if hosts is None:
        return Health(status="ok", version=cartpole_ftc.__version__)
    return Health(
        status="ok",
        version=cartpole_ftc.__version__,
        page_processes=[PageProcess(**state) for state in hosts.states()],
        page_processes_replaced=hosts.replaced,
    )
