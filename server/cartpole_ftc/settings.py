"""Limits and service settings, in one object, overridable by environment variables.

Every field can be set as ``CARTPOLE_FTC_<NAME>`` (for instance
``CARTPOLE_FTC_MAX_BATCH_RUNS=2000``). They are read once, when the package is imported.
The limits of one request (duration, steps, samples, batch runs) are fixed then, in the
schema; the service's own fields (workers, per-client limits, batch cost, body, header and
message sizes, streams, proxies and origins) are read by ``create_app`` and ``serve`` from
the settings they are given, so a test may pass other values.
"""

from __future__ import annotations

import os
from functools import lru_cache
from pathlib import Path

from pydantic import Field
from pydantic_settings import BaseSettings, SettingsConfigDict


class Settings(BaseSettings):
    """What a run, a batch and the service may cost."""

    model_config = SettingsConfigDict(env_prefix="CARTPOLE_FTC_", extra="ignore")

    max_duration: float = Field(600.0, gt=0, description="longest simulated run, s")
    max_control_steps: int = Field(
        2_000_000, gt=0, description="most control periods in one run (duration / Ts)"
    )
    max_output_samples: int = Field(200_001, gt=0, description="most samples returned per run")
    max_batch_runs: int = Field(10_000, gt=0, description="most runs in one batch request")
    max_tune_runs: int = Field(
        100_000, gt=0, description="most runs one tuning search may spend (its budget)"
    )
    workers: int = Field(2, gt=0, description="threads that run simulations")
    worker_nice: int = Field(
        10,
        ge=0,
        le=19,
        description="bulk work (batches' and jobs' chunks) runs in a child process of its own, "
        "on as many threads again as 'workers', this much nicer than the server (niceness): "
        "when the cores are short, answers, health checks, the page's frames and the runs "
        "someone is waiting for go first",
    )
    max_client_jobs: int = Field(
        10,
        gt=0,
        description="requests of one client (an address) being served at once, running or "
        "waiting for a worker; beyond it that client gets 503",
    )
    max_client_queue: int = Field(
        32,
        gt=0,
        description="calls one client may have waiting for a worker through the pool's "
        "submit (the page's runs, jobs' chunks); beyond it that client gets 503",
    )
    max_batch_steps: int = Field(
        400_000_000,
        gt=0,
        description="most control periods summed over a batch's runs (10,000 runs of 40 s "
        "at Ts = 1 ms), about a minute of one core",
    )
    max_batch_samples: int = Field(
        500_000,
        gt=0,
        description="most output samples summed over a batch's runs when it returns "
        "trajectories (about 100 MB of JSON)",
    )
    retry_after: int = Field(
        1, gt=0, description="seconds a client is told to wait (Retry-After) after a 503"
    )
    max_body_bytes: int = Field(
        2 * 1024 * 1024,
        gt=0,
        description="largest request body, bytes; larger gets 413 (a batch of 10,000 runs "
        "each overriding six numbers at full precision is about 1.2 MB)",
    )
    max_header_bytes: int = Field(
        32 * 1024,
        ge=1024,
        description="largest request line plus headers, bytes; larger gets 400",
    )
    header_timeout: float = Field(
        10.0,
        gt=0,
        description="s a connection has to send its request line and headers (after it "
        "opens, or after its previous answer); slower ones are closed unanswered",
    )
    keep_alive_timeout: float = Field(
        5.0, gt=0, description="s an idle connection is kept open after an answer"
    )
    max_message_bytes: int = Field(
        64 * 1024,
        ge=1024,
        description="largest websocket message from a browser or client, bytes (a start "
        "message is about 1 kB); larger closes the socket (1009)",
    )
    max_streams: int = Field(64, gt=0, description="concurrent websocket streams")
    max_client_streams: int = Field(
        4, gt=0, description="concurrent websocket streams of one client (an address)"
    )
    stream_idle_timeout: float = Field(
        300.0,
        gt=0,
        description="s a stream may stay silent with nothing playing before it is closed",
    )
    trusted_proxies: str = Field(
        "",
        description="comma-separated addresses of reverse proxies whose X-Forwarded-For "
        "and X-Forwarded-Proto are believed; empty: none (a client is its own address)",
    )
    allowed_origins: str = Field(
        "",
        description="comma-separated origins (https://name[:port]) whose pages may open "
        "the websockets besides the server's own, e.g. behind a reverse proxy",
    )
    stream_fps: float = Field(30.0, gt=0, le=240, description="frames messages per second")
    max_tabs: int = Field(
        50,
        gt=0,
        description="browser tabs the page holds at once; a further one is told the class is full",
    )
    frame_rate: float = Field(
        60.0, gt=0, le=240, description="the page's poses per second per playing tab, at most"
    )
    page_processes: int = Field(
        1,
        ge=0,
        le=16,
        description="processes that draw the page's tabs: 1 draws them in the server's own "
        "process; more start that many page processes behind the one port and spread the "
        "tabs across them; 0 starts one per core (what the container does)",
    )
    frame_budget: float = Field(
        0.5,
        gt=0,
        le=1,
        description="share of one core the page's frames may take, in each page process; past "
        "it the playing tabs' frame rate drops evenly",
    )
    data_dir: Path | None = Field(
        None,
        description="where finished jobs are kept (a SQLite file); unset: "
        "$XDG_DATA_HOME/cartpole-ftc or ~/.local/share/cartpole-ftc",
    )
    max_queued_jobs: int = Field(
        8, ge=0, description="background jobs that may wait to start before POST /api/jobs is 503"
    )
    running_jobs: int = Field(1, gt=0, description="background jobs that run at the same time")
    max_client_active_jobs: int = Field(
        3,
        gt=0,
        description="background jobs one client (an address, or a page's tab) may have queued "
        "or running; beyond it that client gets 503 (a client with none is admitted even when "
        "the queue is full of others' jobs)",
    )
    job_max_seconds: float = Field(
        1800.0,
        gt=0,
        description="longest a background job may run, s (of any kind); past it the job is "
        "stopped and reported failed",
    )
    job_max_age_days: float = Field(
        7.0, gt=0, description="finished jobs older than this are deleted, days"
    )
    job_store_max_mb: float = Field(
        256.0,
        gt=0,
        description="the kept jobs' total size (specs and results) above which the oldest of "
        "the client keeping the most go first, MB",
    )
    job_client_store_mb: float = Field(
        128.0,
        gt=0,
        description="most one client may keep (its jobs' specs and results), MB; past it its "
        "oldest go; a job whose trajectories would surely be larger is refused 413, and one "
        "whose result alone turns out larger fails",
    )
    job_expiry_period: float = Field(
        600.0, gt=0, description="s between two expiries of old or excess jobs"
    )
    dask_scheduler: str | None = Field(
        None,
        description="address of a Dask scheduler (tcp://host:8786) to run jobs on; unset: "
        "the local worker threads",
    )

    @property
    def data_path(self) -> Path:
        """The folder of the job store: ``data_dir``, else the user's data directory."""
        if self.data_dir is not None:
            return self.data_dir
        base = os.environ.get("XDG_DATA_HOME") or str(Path.home() / ".local" / "share")
        return Path(base) / "cartpole-ftc"

    def page_process_count(self) -> int:
        """How many processes draw the page's tabs (``page_processes``, 0: one per core)."""
        return self.page_processes or os.cpu_count() or 1

    def proxies(self) -> list[str]:
        """The trusted reverse proxies' addresses."""
        return _items(self.trusted_proxies)

    def origins(self) -> list[str]:
        """The allowed origins besides the server's own."""
        return [origin.rstrip("/") for origin in _items(self.allowed_origins)]


def _items(text: str) -> list[str]:
    return [item.strip() for item in text.split(",") if item.strip()]


@lru_cache
def get_settings() -> Settings:
    """The process's settings, read from the environment once."""
    return Settings()
