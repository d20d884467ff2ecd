"""Where jobs are kept: one SQLite file (WAL mode), so results outlive the process.

A row per job: its kind, spec, status, progress (runs done of total and, for a job that
searches, its best answer so far as a small JSON text of at most :data:`MAX_BEST` characters),
times (Unix seconds), the hash of its owner's token (:mod:`cartpole_ftc.jobs.owner`) and
the address it came from, and, once done, its result as JSON text. The process running a job
writes its progress and a heartbeat a few times a second; a job left ``queued`` or
``running`` whose heartbeat has stopped for :data:`STALE_AFTER` seconds belonged to a process
that is gone, and is reported ``interrupted`` from then on, never silently lost. Several
processes may share the file (WAL lets readers and one writer work at once). Finished jobs
expire by age and by size: a job's size is its spec's and its result's characters together
(a cancelled job's spec counts too), each client may keep at most so many, and when all the
kept jobs together are over the store's limit, the oldest jobs of the client keeping the most
go first, so that one client's results never push out another's while it has any left.

A file SQLite cannot read (truncated, garbled) is moved aside by :func:`open_store`, kept for
inspection and named in the log, and a fresh one takes its place: the jobs are lost, the
service is not.

The file's version is SQLite's ``user_version`` (:data:`VERSION`). Opening a file of an
older version adds the columns it lacks (:data:`ADDED`, empty in the old rows) inside one
write transaction, so it opens with its jobs intact whichever process gets there first; the
columns are named in every query, so an older program still reads a newer file.
"""

from __future__ import annotations

import logging
import sqlite3
import threading
import time
import uuid
from collections import defaultdict, deque
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

log = logging.getLogger(__name__)

ACTIVE = ("queued", "running")
FINISHED = ("done", "failed", "cancelled", "interrupted")
STALE_AFTER = 10.0  # s without a heartbeat before an active job counts as interrupted
BUSY_TIMEOUT = 5.0  # s a statement waits for another process's write before it fails
RESULT_CHUNK = 1 << 20  # bytes of a result read at a time when it is served
MAX_BEST = 2000  # characters of a job's best so far (a few numbers: far more than needed)
VERSION = 3  # 1: the first file; 2: adds ``best``; 3: adds ``owner``
ADDED = {"best": "TEXT", "owner": "TEXT"}  # columns added since version 1, with their types

_SCHEMA = """
CREATE TABLE IF NOT EXISTS jobs (
    id TEXT PRIMARY KEY,
    kind TEXT NOT NULL,
    client TEXT NOT NULL,
    status TEXT NOT NULL,
    spec TEXT NOT NULL,
    total INTEGER NOT NULL,
    done INTEGER NOT NULL DEFAULT 0,
    created REAL NOT NULL,
    started REAL,
    finished REAL,
    heartbeat REAL NOT NULL,
    cancel INTEGER NOT NULL DEFAULT 0,
    error TEXT,
    result TEXT,
    size INTEGER NOT NULL DEFAULT 0,
    best TEXT,
    owner TEXT
);
CREATE INDEX IF NOT EXISTS jobs_created ON jobs (created);
"""

_COLUMNS = (
    "id, kind, client, status, spec, total, done, created, started, finished, error, best, owner"
)


class DamagedStoreError(sqlite3.DatabaseError):
    """The store's file is damaged (SQLite's quick check found faults)."""


DAMAGED = (sqlite3.SQLITE_CORRUPT, sqlite3.SQLITE_NOTADB)  # SQLite's codes of a damaged file


@dataclass(frozen=True)
class JobRecord:
    """One job as stored, without its result (times in Unix seconds)."""

    id: str
    kind: str
    client: str
    status: str
    spec: str
    total: int
    done: int
    created: float
    started: float | None
    finished: float | None
    error: str | None
    best: str | None = None  # JSON text: the best answer so far of a job that searches
    owner: str | None = None  # the hash of its owner's token (None: a job of an older file)

    @property
    def elapsed(self) -> float:
        """Seconds the job has run (0 while queued)."""
        if self.started is None:
            return 0.0
        return max(0.0, (self.finished or time.time()) - self.started)


class JobStore:
    """The jobs of ``path`` (created with its folder if missing)."""

    def __init__(self, path: Path) -> None:
        path.parent.mkdir(parents=True, exist_ok=True)
        self.path = path
        self._lock = threading.Lock()
        self._stale_checked = 0.0
        # The busy timeout from the first statement on: another process may be writing.
        self._db = sqlite3.connect(
            path, timeout=BUSY_TIMEOUT, check_same_thread=False, isolation_level=None
        )
        self._db.execute("PRAGMA journal_mode=WAL")
        self._db.executescript(_SCHEMA)
        self._migrate()

    def add(
        self, kind: str, spec: str, total: int, client: str = "", owner: str | None = None
    ) -> JobRecord:
        """A new queued job of ``client`` (an address), ``owner`` the hash of its token;
        returns its record."""
        now = time.time()
        job_id = uuid.uuid4().hex
        with self._write() as db:
            db.execute(
                "INSERT INTO jobs (id, kind, client, status, spec, total, created, heartbeat,"
                " size, owner) VALUES (?, ?, ?, 'queued', ?, ?, ?, ?, ?, ?)",
                (job_id, kind, client, spec, total, now, now, len(spec), owner),
            )
        record = self.get(job_id)
        assert record is not None
        return record

    def start(self, job_id: str) -> bool:
        """The job begins running; False if it is no longer queued (cancelled meanwhile)."""
        now = time.time()
        with self._write() as db:
            changed = db.execute(
                "UPDATE jobs SET status = 'running', started = ?, heartbeat = ?"
                " WHERE id = ? AND status = 'queued'",
                (now, now, job_id),
            ).rowcount
        return changed == 1

    def beat(self, job_id: str, done: int, best: str | None = None) -> bool:
        """Record progress (and the best so far, when given) and that the job is alive; True
        if a cancel was asked for."""
        _check_best(best)
        with self._write() as db:
            db.execute(
                "UPDATE jobs SET done = ?, best = COALESCE(?, best), heartbeat = ? WHERE id = ?",
                (done, best, time.time(), job_id),
            )
            row = db.execute("SELECT cancel FROM jobs WHERE id = ?", (job_id,)).fetchone()
        return bool(row and row[0])

    def request_cancel(self, job_id: str) -> JobRecord | None:
        """Ask for the job to stop (whichever process runs it); a queued job is cancelled now."""
        with self._write() as db:
            db.execute("UPDATE jobs SET cancel = 1 WHERE id = ?", (job_id,))
            db.execute(
                "UPDATE jobs SET status = 'cancelled', finished = ?"
                " WHERE id = ? AND status = 'queued'",
                (time.time(), job_id),
            )
        return self.get(job_id)

    def finish(
        self,
        job_id: str,
        status: str,
        *,
        done: int | None = None,
        result: str | None = None,
        error: str | None = None,
        best: str | None = None,
    ) -> None:
        """The job has ended with ``status`` (one of FINISHED); its last progress is kept, and
        its size becomes its spec's and its result's characters."""
        assert status in FINISHED
        _check_best(best)
        now = time.time()
        with self._write() as db:
            db.execute(
                "UPDATE jobs SET status = ?, finished = ?, heartbeat = ?, result = ?, error = ?,"
                " size = LENGTH(spec) + ?, done = COALESCE(?, done), best = COALESCE(?, best)"
                " WHERE id = ? AND status IN (?, ?)",
                (status, now, now, result, error, len(result or ""), done, best, job_id, *ACTIVE),
            )

    def get(self, job_id: str) -> JobRecord | None:
        """The job's record, or None if there is none (active jobs of a gone process are
        marked interrupted first)."""
        self._mark_stale()
        with self._lock:
            row = self._db.execute(
                f"SELECT {_COLUMNS} FROM jobs WHERE id = ?", (job_id,)
            ).fetchone()
        return JobRecord(*row) if row else None

    def get_many(self, job_ids: Sequence[str]) -> dict[str, JobRecord]:
        """The records of those of ``job_ids`` that exist, by id, in one query."""
        self._mark_stale()
        marks = ", ".join("?" * len(job_ids))
        with self._lock:
            rows = self._db.execute(
                f"SELECT {_COLUMNS} FROM jobs WHERE id IN ({marks})", tuple(job_ids)
            ).fetchall()
        return {row[0]: JobRecord(*row) for row in rows}

    def result(self, job_id: str) -> str | None:
        """The finished job's result as JSON text, or None."""
        with self._lock:
            row = self._db.execute("SELECT result FROM jobs WHERE id = ?", (job_id,)).fetchone()
        return row[0] if row else None

    def result_chunks(self, job_id: str, size: int = RESULT_CHUNK) -> Iterator[bytes] | None:
        """The finished job's result as UTF-8 bytes, ``size`` at a time, or None if it has
        none: read through a connection of its own, in one read transaction (the row as it
        was when the reading began, whatever is written meanwhile), so that a result of
        hundreds of MB is never whole in memory nor holds the store's lock."""
        db = sqlite3.connect(f"file:{self.path}?mode=ro", uri=True, check_same_thread=False)
        try:
            db.execute("BEGIN")
            row = db.execute(
                "SELECT rowid FROM jobs WHERE id = ? AND result IS NOT NULL", (job_id,)
            ).fetchone()
            blob = None if row is None else db.blobopen("jobs", "result", row[0], readonly=True)
        except BaseException:
            db.close()
            raise
        if blob is None:
            db.close()
            return None
        return _read(db, blob, size)

    def list(
        self, limit: int = 100, client: str | None = None, owners: Sequence[str] = ()
    ) -> list[JobRecord]:
        """The newest jobs first: all of them, or with ``client`` or ``owners`` given only
        those of that client (an address) or of those owners (token hashes)."""
        self._mark_stale()
        where, args = "", ()
        if client is not None or owners:
            marks = ", ".join("?" * len(owners))
            where, args = f"WHERE client = ? OR owner IN ({marks})", (client, *owners)
        with self._lock:
            rows = self._db.execute(
                f"SELECT {_COLUMNS} FROM jobs {where} ORDER BY created DESC LIMIT ?",
                (*args, limit),
            ).fetchall()
        return [JobRecord(*row) for row in rows]

    def delete(self, job_id: str) -> bool:
        """Delete a finished job and its result; False if there is no such finished job."""
        with self._write() as db:
            deleted = db.execute(
                f"DELETE FROM jobs WHERE id = ? AND status IN {FINISHED}", (job_id,)
            ).rowcount
        return deleted == 1

    def expire(self, max_age: float, max_bytes: int, client_bytes: int | None = None) -> int:
        """Delete finished jobs older than ``max_age`` s, then each client's oldest until it
        keeps at most ``client_bytes``, then, while all the jobs kept total more than
        ``max_bytes``, the oldest of the client keeping the most; returns how many were
        deleted (sizes in characters of spec and result)."""
        with self._write() as db:
            cutoff = time.time() - max_age
            deleted = db.execute(
                f"DELETE FROM jobs WHERE status IN {FINISHED} AND finished < ?", (cutoff,)
            ).rowcount
            kept = _Kept(db.execute("SELECT client, size FROM jobs").fetchall())
            finished = db.execute(
                f"SELECT id, client, size FROM jobs WHERE status IN {FINISHED} ORDER BY finished"
            ).fetchall()
            for job_id in kept.victims(finished, max_bytes, client_bytes):
                db.execute("DELETE FROM jobs WHERE id = ?", (job_id,))
                deleted += 1
        return deleted

    def stored(self, client: str) -> int:
        """The characters (specs and results) the store keeps of ``client``."""
        with self._lock:
            row = self._db.execute(
                "SELECT COALESCE(SUM(size), 0) FROM jobs WHERE client = ?", (client,)
            ).fetchone()
        return row[0]

    def close(self) -> None:
        """Close the file."""
        with self._lock:
            self._db.close()

    def check(self) -> None:
        """Raise DamagedStoreError if the file is damaged (SQLite's quick check)."""
        with self._lock:
            verdict = self._db.execute("PRAGMA quick_check").fetchone()[0]
        if verdict != "ok":
            raise DamagedStoreError(f"{self.path}: {verdict}")

    def _migrate(self) -> None:
        """Bring a file of an older version up to :data:`VERSION`."""
        with self._write() as db:
            if db.execute("PRAGMA user_version").fetchone()[0] >= VERSION:
                return
            present = {row[1] for row in db.execute("PRAGMA table_info(jobs)")}
            for name, kind in ADDED.items():
                if name not in present:
                    db.execute(f"ALTER TABLE jobs ADD COLUMN {name} {kind}")
            db.execute(f"PRAGMA user_version = {VERSION}")

    def _mark_stale(self) -> None:
        now = time.time()
        if now - self._stale_checked < 1.0:  # a write per read would be wasteful
            return
        self._stale_checked = now
        cutoff = now - STALE_AFTER
        with self._write() as db:
            db.execute(
                "UPDATE jobs SET status = 'interrupted', finished = heartbeat,"
                " error = 'the server stopped while the job was queued or running'"
                " WHERE status IN (?, ?) AND heartbeat < ?",
                (*ACTIVE, cutoff),
            )

    @contextmanager
    def _write(self) -> Iterator[sqlite3.Connection]:
        with self._lock:
            self._db.execute("BEGIN IMMEDIATE")
            try:
                yield self._db
            except BaseException:
                self._db.execute("ROLLBACK")
                raise
            self._db.execute("COMMIT")


class _Kept:
    """What each client keeps (characters), and who must lose what to fit the limits."""

    def __init__(self, rows: Sequence[tuple[str, int]]) -> None:
        self.by_client: dict[str, int] = defaultdict(int)
        for client, size in rows:
            self.by_client[client] += size
        self.total = sum(self.by_client.values())

    def victims(
        self, finished: Sequence[tuple[str, str, int]], max_bytes: int, client_bytes: int | None
    ) -> list[str]:
        """The ids to delete among ``finished`` (id, client, size; oldest first)."""
        queues: dict[str, deque[tuple[str, int]]] = defaultdict(deque)
        for job_id, client, size in finished:
            queues[client].append((job_id, size))
        victims = []
        for client, queue in queues.items():
            while client_bytes is not None and queue and self.by_client[client] > client_bytes:
                victims.append(self._drop(client, queue))
        while self.total > max_bytes and any(queues.values()):
            largest = max((c for c, q in queues.items() if q), key=self.by_client.__getitem__)
            victims.append(self._drop(largest, queues[largest]))
        return victims

    def _drop(self, client: str, queue: deque[tuple[str, int]]) -> str:
        job_id, size = queue.popleft()
        self.by_client[client] -= size
        self.total -= size
        return job_id


def _read(db: sqlite3.Connection, blob: sqlite3.Blob, size: int) -> Iterator[bytes]:
    """The blob's bytes, ``size`` at a time; its connection closed at the end."""
    try:
        while data := blob.read(size):
            yield data
    finally:
        blob.close()
        db.close()


def open_store(path: Path) -> JobStore:
    """The store of ``path``; a file SQLite cannot read is moved aside (kept, its new name
    logged) and a fresh store opened in its place."""
    store = None
    try:
        store = JobStore(path)
        store.check()
        return store
    except sqlite3.DatabaseError as error:
        if store is not None:
            store.close()
        if not _damaged(error):
            raise  # a busy or unreadable file is not a damaged one: leave it be
        aside = path.with_name(f"{path.name}.corrupt-{time.strftime('%Y%m%dT%H%M%S')}")
        for suffix in ("", "-wal", "-shm"):  # the journal belongs to the damaged file
            part = Path(f"{path}{suffix}")
            if part.exists():
                part.replace(Path(f"{aside}{suffix}"))
        log.error("the job store %s could not be read (%s); moved aside to %s", path, error, aside)
        return JobStore(path)


def _damaged(error: sqlite3.DatabaseError) -> bool:
    """Whether ``error`` says the file is damaged (not busy, locked or out of reach)."""
    return isinstance(error, DamagedStoreError) or error.sqlite_errorcode in DAMAGED


def _check_best(best: str | None) -> None:
    if best is not None and len(best) > MAX_BEST:
        raise ValueError(f"a best so far of {len(best)} characters; at most {MAX_BEST} are kept")
