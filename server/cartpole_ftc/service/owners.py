"""Who asks about a job: the client's address and the job tokens it presents.

A token comes in the ``X-Job-Token`` header (several: repeated, or comma-separated) or in
``?token=`` (a link, or a browser's websocket, which cannot set headers). Tokens are secrets:
:class:`RedactTokens` blanks them out of uvicorn's access log, which writes every request's
path with its query.
"""

from __future__ import annotations

import logging
import re

from starlette.requests import HTTPConnection

from cartpole_ftc.jobs.owner import Caller
from cartpole_ftc.service.clients import client_of

TOKEN_HEADER = "x-job-token"
TOKEN_PARAMETER = "token"
_IN_QUERY = re.compile(r"([?&]token=)[^&\s\"]*")


def caller_of(connection: HTTPConnection) -> Caller:
    """The client asking and the tokens it presents."""
    tokens = [
        token.strip()
        for value in connection.headers.getlist(TOKEN_HEADER)
        for token in value.split(",")
    ]
    tokens += connection.query_params.getlist(TOKEN_PARAMETER)
    return Caller(client_of(connection), tuple(token for token in tokens if token))


def redacted(text: str) -> str:
    """``text`` with the value of every ``token=`` of a query replaced by ``***``."""
    return _IN_QUERY.sub(r"\1***", text)


class RedactTokens(logging.Filter):
    """Blanks job tokens out of a log record's message and arguments (uvicorn's access
    log passes the path with its query as an argument)."""

    def filter(self, record: logging.LogRecord) -> bool:
        if isinstance(record.args, tuple):
            record.args = tuple(
                redacted(arg) if isinstance(arg, str) else arg for arg in record.args
            )
        if isinstance(record.msg, str):
            record.msg = redacted(record.msg)
        return True


def redact_access_log() -> None:
    """Install :class:`RedactTokens` on uvicorn's access log (once)."""
    logger = logging.getLogger("uvicorn.access")
    if not any(isinstance(f, RedactTokens) for f in logger.filters):
        logger.addFilter(RedactTokens())
