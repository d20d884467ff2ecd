"""A preset: a named partial request with a title and a description a student can read."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any


@dataclass(frozen=True)
class Preset:
    """A named partial request."""

    name: str
    title: str
    description: str
    overrides: dict[str, Any] = field(default_factory=dict)

    @property
    def system(self) -> str:
        """The system it runs (:mod:`cartpole_ftc.systems`)."""
        return self.overrides.get("system", "cartpole")
