"""The bulk process: a child of the server that runs the pool's bulk calls.

A batch's runs are validated and its answer encoded in Python, which holds the interpreter
lock while it runs. On the server's own interpreter that lock is the event loop's too: under
the classroom load, ten maximal batches kept it busy enough that health waited 256 ms
(p99) with the machine's cores not all in use. Here they run in one child process with an
interpreter of its own, ``nice`` steps nicer than the server, on one thread per call the
pool's bulk lanes send at a time (the compiled loop releases the lock, so these still run in
parallel). One process, not one per thread: each costs about 200 MB (RSS; 125 MB of it its
own). With it, ``spawn`` starts multiprocessing's resource tracker, a process of 13 MB.

The child is a :class:`multiprocessing.managers.BaseManager` server: each calling thread
speaks to it on a connection of its own, served by a thread of its own. Calls and their
results travel pickled, so a bulk call is a module-level function (or a ``partial`` of one)
of picklable arguments, as for the Dask executor; an exception raised in the child is raised
again in the caller. The child starts with the first call (about a second, loading the
compiled loop; ``serve`` starts it with the server instead), ends with
:meth:`BulkProcess.close` or with its parent, however the parent ends, and is started again if
it was lost (a call under way when it ends is answered 503). ``_manager._process`` is
BaseManager's own child process; the standard library gives no public name for it.
"""

from __future__ import annotations

import multiprocessing
import os
import pickle
import threading
import traceback
from collections.abc import Callable
from contextlib import suppress
from functools import lru_cache
from multiprocessing.managers import BaseManager
from typing import Any, Generic, TypeVar

from cartpole_ftc.executors import WorkersLostError
from cartpole_ftc.service.pool import PoolFullError

T = TypeVar("T")

RETRY_AFTER = 1  # s: the next call starts another child


class BulkProcessLostError(PoolFullError, WorkersLostError):
    """The bulk process ended during a call (killed, out of memory), or is closed: 503 (a
    job it was running is interrupted)."""

    def __init__(self, message: str) -> None:
        super().__init__(f"{message}; retry after {RETRY_AFTER} s", RETRY_AFTER)


class _Runner:
    """Lives in the child: runs what it is sent, and returns its exception rather than
    raising it, so that the caller tells the call's errors from a lost connection."""

    def run(self, fn: Callable[..., T], args: tuple[Any, ...]) -> tuple[bool, Any]:
        try:
            return True, fn(*args)
        except Exception as error:
            error.add_note(f"raised in the bulk process:\n{traceback.format_exc()}")
            return False, error


class _Manager(BaseManager):
    pass


_Manager.register("Runner", _Runner)


class BulkProcess:
    """One child process running calls on a thread per caller, ``nice`` steps nicer than
    the server (where the system has niceness)."""

    def __init__(self, nice: int = 0) -> None:
        self.nice = nice
        self._lock = threading.Lock()
        self._manager: _Manager | None = None
        self._runner: Any = None
        self._closed = False

    def run(self, fn: Callable[..., T], args: tuple[Any, ...]) -> T:
        """``fn(*args)`` in the child (started if need be); BulkProcessLostError if the child
        ends meanwhile."""
        manager = None
        try:
            manager, runner = self._started()
            done, value = runner.run(fn, args)
        except (EOFError, OSError) as error:  # the connection broke: the child has ended
            if manager is not None:
                self._forget(manager)
            raise BulkProcessLostError("the bulk process ended during the call") from error
        if not done:
            raise value
        return value

    def start(self) -> None:
        """Start the child now rather than with the first call (about a second)."""
        with suppress(BulkProcessLostError):  # closed meanwhile: nothing to start
            self._started()

    @property
    def alive(self) -> bool:
        """Whether the child is running (False too once it has ended, until replaced)."""
        with self._lock:
            return self._manager is not None and self._manager._process.is_alive()

    @property
    def pid(self) -> int | None:
        """The child's process id, if it is running."""
        with self._lock:
            return None if self._manager is None else self._manager._process.pid

    def close(self) -> None:
        """End the child (calls still running in it are cut off); later calls fail."""
        with self._lock:
            self._closed = True
            manager, self._manager, self._runner = self._manager, None, None
        if manager is not None:
            manager.shutdown()

    def _started(self) -> tuple[_Manager, Any]:
        with self._lock:
            if self._closed:
                raise BulkProcessLostError("the bulk process is closed")
            if self._manager is not None and not self._manager._process.is_alive():
                self._end(self._manager)  # lost while idle: replaced before a call fails
                self._manager = self._runner = None
            if self._manager is None:
                # spawn: a fresh interpreter; forking a process with threads is unsafe.
                manager = _Manager(ctx=multiprocessing.get_context("spawn"))
                manager.start(_prepare_child, (self.nice,))
                self._manager, self._runner = manager, manager.Runner()
            return self._manager, self._runner

    def _forget(self, manager: _Manager) -> None:
        with self._lock:
            if self._manager is not manager:
                return  # another caller has already started a new one
            self._manager, self._runner = None, None
        self._end(manager)

    @staticmethod
    def _end(manager: _Manager) -> None:
        with suppress(Exception):  # it may be gone already
            manager.shutdown()


class Packed(Generic[T]):
    """An argument sent to the bulk process call after call (a batch, with each of its
    chunks): pickled once here and unpickled once there, not once a call. Its ``value`` is
    the object itself on either side. A 10,000-run batch pickles to ~370 kB: ~3 ms of this
    process's lock and ~6 ms of the child's, which would otherwise be paid for every chunk."""

    def __init__(self, value: T) -> None:
        self.value = value
        self._data: bytes | None = None

    def __reduce__(self) -> tuple[Callable[[bytes], Packed[T]], tuple[bytes]]:
        if self._data is None:
            self._data = pickle.dumps(self.value, protocol=pickle.HIGHEST_PROTOCOL)
        return _unpacked, (self._data,)


@lru_cache(maxsize=8)  # the batches under way at once, about; a miss costs one unpickling
def _unpacked(data: bytes) -> Packed[Any]:
    return Packed(pickle.loads(data))


def call_packed(fn: Callable[..., T], packed: Packed[Any], *args: Any) -> T:
    """``fn(packed.value, *args)``: a bulk call whose first argument is sent packed."""
    return fn(packed.value, *args)


def _prepare_child(nice: int) -> None:
    """In the child, before it serves: lower its priority, end with the parent, and load the
    compiled loop so that the first call is as fast as the next."""
    if nice > 0 and hasattr(os, "nice"):
        with suppress(OSError):
            os.nice(nice)
    parent = multiprocessing.parent_process()
    if parent is not None:
        threading.Thread(target=_end_with, args=(parent,), daemon=True).start()
    from cartpole_ftc.results import warm_up

    warm_up()


def _end_with(parent: Any) -> None:
    parent.join()  # returns when the parent has ended, even by SIGKILL (its pipe closes)
    os._exit(0)
