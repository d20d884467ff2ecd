"""The FastAPI application: the REST API and the stream under ``/api``, the 3D page at ``/``.

``create_app(settings, viewer=...)`` builds it. Its lifespan owns the fair worker pool
(``app.state.pool``, which the viewer and the background jobs share), the stream registry
(``app.state.streams``) and the background jobs (``app.state.background``); with
``viewer=True`` it also enters the viewer's lifespan, and the viewer's router, which serves
``/`` and the pages beside it, is included last.
"""

from __future__ import annotations

from collections.abc import AsyncIterator, Callable
from contextlib import AbstractAsyncContextManager, AsyncExitStack, asynccontextmanager

from fastapi import APIRouter, FastAPI
from fastapi_offline import FastAPIOffline

import cartpole_ftc
from cartpole_ftc.service import errors, openapi
from cartpole_ftc.service.background import JobService
from cartpole_ftc.service.bulk_process import BulkProcess
from cartpole_ftc.service.headers import SecurityHeaders
from cartpole_ftc.service.pool import FairPool
from cartpole_ftc.service.routes import (
    analyze,
    batch,
    health,
    jobs,
    presets,
    simulate,
    stream,
    studies,
)
from cartpole_ftc.service.streaming import StreamRegistry
from cartpole_ftc.settings import Settings, get_settings

Lifespan = Callable[[FastAPI], AbstractAsyncContextManager]

DESCRIPTION = """\
Finite-time stabilisation of the cart–pole: simulate the chapter's controller (adding a
power integrator with an adaptive compensator) or an LQR baseline, one run or a batch.

SI units throughout (m, kg, s, N; angles in rad). Every invalid request is answered 422 with
the field path and the rule (at most 20 errors, then how many more). Work is queued per
client and served in turn; a client with too much queued already is answered 503 with
Retry-After.

`POST /api/jobs` answers a job's `id` and a secret `token`: reading, cancelling, deleting
and following the job need it (header `X-Job-Token`, or `?token=`); anyone else gets 404.

`WS /api/stream` streams a run: send `{"type": "start", "request": {...}, "speed": 1}`,
receive `meta`, then `frames` (samples in column form, paced at speed × wall time; speed 0
is as fast as possible), then `done`. Send `pause`, `resume`, `{"type": "speed", "value": 4}`,
`stop` (answered `stopped`) or a new `start` at any time; a bad message gets `error`.
"""


def create_app(
    settings: Settings | None = None, *, viewer: bool = True, bulk_process: bool = True
) -> FastAPI:
    """The application; ``viewer=False`` leaves out the 3D page (the API alone);
    ``bulk_process=False`` runs bulk work on the pool's workers in this process, not in a
    :class:`~cartpole_ftc.service.bulk_process.BulkProcess`."""
    settings = settings or get_settings()
    routers: list[APIRouter] = [
        health.router,
        presets.router,
        simulate.router,
        batch.router,
        analyze.router,
        jobs.router,
        studies.router,
        stream.router,
    ]
    viewer_lifespan = None
    if viewer:
        from cartpole_ftc.viewer import lifespan as viewer_lifespan
        from cartpole_ftc.viewer import router as viewer_router

        routers.append(viewer_router)  # last: it serves / and the paths no other route has
    # Swagger UI from files shipped in a package, not a CDN: the docs must work on a classroom
    # network without internet. ReDoc is left out: it fetches its logo from the internet.
    app = FastAPIOffline(
        redoc_url=None,
        title="cartpole-ftc",
        version=cartpole_ftc.__version__,
        description=DESCRIPTION,
        lifespan=_lifespan(settings, viewer_lifespan, bulk_process),
        max_body_size=settings.max_body_bytes,
    )
    app.state.settings = settings
    app.add_middleware(SecurityHeaders)  # outermost: error answers carry the headers too
    errors.install(app)
    openapi.install(app)
    for router in routers:
        app.include_router(router)
    return app


def _lifespan(settings: Settings, viewer_lifespan: Lifespan | None, bulk_process: bool) -> Lifespan:
    @asynccontextmanager
    async def lifespan(app: FastAPI) -> AsyncIterator[None]:
        async with AsyncExitStack() as stack:
            pool = FairPool(
                settings.workers,
                client_queue=settings.max_client_queue,
                client_jobs=settings.max_client_jobs,
                retry_after=settings.retry_after,
                bulk=BulkProcess(nice=settings.worker_nice) if bulk_process else None,
            )
            stack.callback(pool.shutdown)
            app.state.pool = pool
            app.state.streams = StreamRegistry(settings.max_streams, settings.max_client_streams)
            app.state.background = JobService(settings, pool)
            stack.callback(app.state.background.close)
            if viewer_lifespan is not None:
                await stack.enter_async_context(viewer_lifespan(app))
            yield

    return lifespan
