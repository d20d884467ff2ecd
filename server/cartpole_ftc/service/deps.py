"""What a route may ask for: the app's worker pool, its settings, its stream registry, its
background jobs, the client asking and, for a job, the tokens it presents."""

from __future__ import annotations

from typing import Annotated

from fastapi import Depends
from starlette.requests import HTTPConnection

from cartpole_ftc.jobs.owner import Caller
from cartpole_ftc.service.background import JobService
from cartpole_ftc.service.clients import client_of
from cartpole_ftc.service.owners import caller_of
from cartpole_ftc.service.pool import FairPool
from cartpole_ftc.service.streaming import StreamRegistry
from cartpole_ftc.settings import Settings


def _pool(connection: HTTPConnection) -> FairPool:
    return connection.app.state.pool


def _limits(connection: HTTPConnection) -> Settings:
    return connection.app.state.settings


def _background(connection: HTTPConnection) -> JobService:
    return connection.app.state.background


def _streams(connection: HTTPConnection) -> StreamRegistry:
    return connection.app.state.streams


Pool = Annotated[FairPool, Depends(_pool)]
Client = Annotated[str, Depends(client_of)]
Limits = Annotated[Settings, Depends(_limits)]
Background = Annotated[JobService, Depends(_background)]
Streams = Annotated[StreamRegistry, Depends(_streams)]
Owner = Annotated[Caller, Depends(caller_of)]
