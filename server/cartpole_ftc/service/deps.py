"""What a route may ask for: the app's worker pool, its settings, its stream registry and its
background jobs."""

from __future__ import annotations

from typing import Annotated

from fastapi import Depends
from starlette.requests import HTTPConnection

from cartpole_ftc.service.background import JobService
from cartpole_ftc.service.jobs import JobPool
from cartpole_ftc.service.streaming import StreamRegistry
from cartpole_ftc.settings import Settings


def _jobs(connection: HTTPConnection) -> JobPool:
    return connection.app.state.jobs


def _limits(connection: HTTPConnection) -> Settings:
    return connection.app.state.settings


def _background(connection: HTTPConnection) -> JobService:
    return connection.app.state.background


def _streams(connection: HTTPConnection) -> StreamRegistry:
    return connection.app.state.streams


Jobs = Annotated[JobPool, Depends(_jobs)]
Limits = Annotated[Settings, Depends(_limits)]
Background = Annotated[JobService, Depends(_background)]
Streams = Annotated[StreamRegistry, Depends(_streams)]
