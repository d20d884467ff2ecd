"""Which executor runs a multi-run job: a Dask cluster when an address is given, else the
local worker threads."""

from __future__ import annotations

from cartpole_ftc.executors.local import LocalExecutor


def open_executor(dask_scheduler: str | None, workers: int) -> LocalExecutor:
    """A connected :class:`~cartpole_ftc.executors.dask.DaskExecutor` for ``dask_scheduler``
    (tcp://host:8786), or a :class:`LocalExecutor` of ``workers`` threads; close it after."""
    if dask_scheduler:
        from cartpole_ftc.executors.dask import DaskExecutor  # distributed loads only if asked

        return DaskExecutor(dask_scheduler)
    return LocalExecutor(workers)
