"""``GET /api/health``: the service is up, and which version it runs."""

from __future__ import annotations

from typing import Literal

from fastapi import APIRouter
from pydantic import BaseModel, Field

import cartpole_ftc

router = APIRouter(prefix="/api", tags=["health"])


class Health(BaseModel):
    """The service answers."""

    status: Literal["ok"] = Field(description="always ok when the service answers")
    version: str = Field(description="version of cartpole-ftc")


@router.get("/health")
async def health() -> Health:
    """Whether the service answers (it does so while simulations run)."""
    return Health(status="ok", version=cartpole_ftc.__version__)
