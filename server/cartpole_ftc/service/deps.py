"""What a route may ask for: the app's worker pool, its settings and its stream registry."""

from __future__ import annotations

from typing import Annotated

from fastapi import Depends
from starlette.requests import HTTPConnection

from cartpole_ftc.service.jobs import JobPool
from cartpole_ftc.service.streaming import StreamRegistry
from cartpole_ftc.settings import Settings


def _jobs(connection: HTTPConnection) -> JobPool:
    return connection.app.state.jobs


def _limits(connection: HTTPConnection) -> Settings:
    return connection.app.state.settings


def _streams(connection: HTTPConnection) -> StreamRegistry:
    return connection.app.state.streams


Jobs = Annotated[JobPool, Depends(_jobs)]
Limits = Annotated[Settings, Depends(_limits)]
Streams = Annotated[StreamRegistry, Depends(_streams)]
