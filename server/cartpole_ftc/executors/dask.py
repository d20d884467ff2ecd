"""Chunks on a Dask cluster: the same executor contract, with ``distributed`` doing the work.

Start a cluster with ``dask scheduler`` on one machine and ``dask worker tcp://HOST:8786`` on
each machine that should compute (every worker needs only ``pip install cartpole-ftc``),
then give the scheduler's address to ``serve`` or a CLI command with ``--dask`` or
``CARTPOLE_FTC_DASK_SCHEDULER``. The executor is the local one with a borrowed ``submit``
that sends each chunk to the cluster: the window, the order of results, progress and
cancellation are the same code. A cancelled chunk is cancelled on the cluster too.
"""

from __future__ import annotations

import threading
from collections.abc import Callable
from concurrent.futures import Future, InvalidStateError
from contextlib import suppress
from typing import Any

from distributed import Client
from distributed import Future as RemoteFuture

from cartpole_ftc.executors.local import LocalExecutor

CONNECT_TIMEOUT = "10s"


class DaskExecutor(LocalExecutor):
    """Chunks on the cluster of ``address`` (or of a connected ``client``), at most
    ``window`` in flight (default: twice the cluster's worker threads)."""

    def __init__(
        self, address: str | None = None, *, client: Client | None = None, window: int | None = None
    ) -> None:
        self._owned = client is None
        self.client = client or Client(address, timeout=CONNECT_TIMEOUT)
        threads = max(1, sum(self.client.nthreads().values()))
        super().__init__(threads, submit=self._send, window=window or 2 * threads)

    def _send(self, fn: Callable[..., Any], *args: Any) -> Future:
        remote = self.client.submit(fn, *args, pure=False)
        local = _RemoteChunk(remote)
        remote.add_done_callback(local.settle)
        return local

    def close(self) -> None:
        """Disconnect from the cluster (if this executor connected to it)."""
        if self._owned:
            self.client.close()


class _RemoteChunk(Future):
    """A local future that mirrors a chunk on the cluster; cancelling it cancels that too."""

    def __init__(self, remote: RemoteFuture) -> None:
        super().__init__()
        self._remote = remote
        self._cancelling = threading.Lock()

    def cancel(self) -> bool:
        self._remote.cancel()
        return self._cancel_here()

    def _cancel_here(self) -> bool:
        with self._cancelling:  # from the map's thread and from distributed's, at once
            if self.cancelled():
                return True
            if not super().cancel():
                return False
            self.set_running_or_notify_cancel()  # so that wait() counts it as done
            return True

    def settle(self, remote: RemoteFuture) -> None:
        """Called by ``distributed`` when the chunk has ended on the cluster."""
        with suppress(InvalidStateError):  # cancelled here meanwhile
            if remote.status == "finished":
                self.set_result(remote.result())
            elif remote.status == "cancelled":
                self._cancel_here()
            else:
                self.set_exception(remote.exception())
