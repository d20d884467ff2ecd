"""Where jobs are kept: one SQLite file (WAL mode), so results outlive the process.

A row per job: its kind, spec, status, progress (runs done of total and, for a job that
searches, its best answer so far as a small JSON text of at most :data:`MAX_BEST` characters),
times (Unix seconds), and, once done, its result as JSON text. The process running a job
writes its progress and a heartbeat a few times a second; a job left ``queued`` or
``running`` whose heartbeat has stopped for :data:`STALE_AFTER` seconds belonged to a process
that is gone, and is reported ``interrupted`` from then on, never silently lost. Several
processes may share the file (WAL lets readers and one writer work at once). Finished jobs
expire by age and by the total size of the kept results, oldest first.

The file's version is SQLite's ``user_version`` (:data:`VERSION`). Opening a file of an
older version adds the columns it lacks (:data:`ADDED`, empty in the old rows) inside one
write transaction, so it opens with its jobs intact whichever process gets there first; the
columns are named in every query, so an older program still reads a newer file.
"""

from __future__ import annotations

import sqlite3
import threading
import time
import uuid
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

ACTIVE = ("queued", "running")
FINISHED = ("done", "failed", "cancelled", "interrupted")
STALE_AFTER = 10.0  # s without a heartbeat before an active job counts as interrupted
MAX_BEST = 2000  # characters of a job's best so far (a few numbers: far more than needed)
VERSION = 2  # 1: the first file; 2: adds ``best``
ADDED = {"best": "TEXT"}  # columns added since version 1, with their types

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
    best TEXT
);
CREATE INDEX IF NOT EXISTS jobs_created ON jobs (created);
"""

_COLUMNS = "id, kind, client, status, spec, total, done, created, started, finished, error, best"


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
        self._db = sqlite3.connect(path, check_same_thread=False, isolation_level=None)
        self._db.execute("PRAGMA journal_mode=WAL")
        self._db.execute("PRAGMA busy_timeout=5000")
        self._db.executescript(_SCHEMA)
        self._migrate()

    def add(self, kind: str, spec: str, total: int, client: str = "") -> JobRecord:
        """A new queued job; returns its record."""
        now = time.time()
        job_id = uuid.uuid4().hex
        with self._write() as db:
            db.execute(
                "INSERT INTO jobs (id, kind, client, status, spec, total, created, heartbeat)"
                " VALUES (?, ?, ?, 'queued', ?, ?, ?, ?)",
                (job_id, kind, client, spec, total, now, now),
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
        """The job has ended with ``status`` (one of FINISHED); its last progress is kept."""
        assert status in FINISHED
        _check_best(best)
        now = time.time()
        with self._write() as db:
            db.execute(
                "UPDATE jobs SET status = ?, finished = ?, heartbeat = ?, result = ?, error = ?,"
                " size = ?, done = COALESCE(?, done), best = COALESCE(?, best)"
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

    def result(self, job_id: str) -> str | None:
        """The finished job's result as JSON text, or None."""
        with self._lock:
            row = self._db.execute("SELECT result FROM jobs WHERE id = ?", (job_id,)).fetchone()
        return row[0] if row else None

    def list(self, limit: int = 100) -> list[JobRecord]:
        """The newest jobs first."""
        self._mark_stale()
        with self._lock:
            rows = self._db.execute(
                f"SELECT {_COLUMNS} FROM jobs ORDER BY created DESC LIMIT ?", (limit,)
            ).fetchall()
        return [JobRecord(*row) for row in rows]

    def expire(self, max_age: float, max_bytes: int) -> int:
        """Delete finished jobs older than ``max_age`` s, then the oldest until the results
        kept total at most ``max_bytes``; returns how many were deleted."""
        with self._write() as db:
            cutoff = time.time() - max_age
            deleted = db.execute(
                f"DELETE FROM jobs WHERE status IN {FINISHED} AND finished < ?", (cutoff,)
            ).rowcount
            total = db.execute("SELECT COALESCE(SUM(size), 0) FROM jobs").fetchone()[0]
            rows = db.execute(
                f"SELECT id, size FROM jobs WHERE status IN {FINISHED} ORDER BY finished"
            ).fetchall()
            for job_id, size in rows:
                if total <= max_bytes:
                    break
                db.execute("DELETE FROM jobs WHERE id = ?", (job_id,))
                total -= size
                deleted += 1
        return deleted

    def close(self) -> None:
        """Close the file."""
        with self._lock:
            self._db.close()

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


def _check_best(best: str | None) -> None:
    if best is not None and len(best) > MAX_BEST:
        raise ValueError(f"a best so far of {len(best)} characters; at most {MAX_BEST} are kept")
