"""``GET /api/presets``: the named starting points, each with its full request."""

from __future__ import annotations

from functools import cache

from fastapi import APIRouter
from pydantic import BaseModel, Field

from cartpole_ftc.presets import PRESETS
from cartpole_ftc.results import resolve
from cartpole_ftc.schema import AnyRequest

router = APIRouter(prefix="/api", tags=["presets"])


class PresetInfo(BaseModel):
    """A preset as a client shows it."""

    name: str = Field(description="what to send as a request's preset")
    title: str = Field(description="one line for a menu")
    description: str = Field(description="a paragraph a student can read")
    request: AnyRequest = Field(description="the preset's fully resolved request")


@router.get("/presets")
async def presets() -> list[PresetInfo]:
    """Every preset: name, title, description and its full request."""
    return _presets()


@cache
def _presets() -> list[PresetInfo]:
    return [
        PresetInfo(
            name=preset.name,
            title=preset.title,
            description=preset.description,
            request=resolve({"preset": preset.name}),
        )
        for preset in PRESETS.values()
    ]
