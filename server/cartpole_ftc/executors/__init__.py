"""Where many runs execute: one seam for every multi-run job (batches, maps, Monte Carlo,
tuning). :class:`~cartpole_ftc.executors.base.Executor` is the contract; the local thread
pool is the default implementation."""

from cartpole_ftc.executors.base import CancelledError, Executor, Progress, WorkersLostError
from cartpole_ftc.executors.local import LocalExecutor

__all__ = ["CancelledError", "Executor", "LocalExecutor", "Progress", "WorkersLostError"]
