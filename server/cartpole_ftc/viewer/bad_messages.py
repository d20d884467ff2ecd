"""A tab's malformed message, logged in one line rather than a traceback each time.

viser decodes each message a tab sends (msgpack, then its message classes); one it cannot
decode ends that tab's connection (1011), and the websocket server logs the decoding error
with its full traceback, ``connection handler failed``: a client sending garbage in a loop
would fill the log. :class:`OneLine` keeps the record (it is worth knowing) but as one line
naming the error, without the traceback; any other failure keeps its traceback.
"""

from __future__ import annotations

import logging

import msgspec

SERVER_LOGGER = "websockets.server"  # the logger of the websocket server viser runs
MALFORMED = (msgspec.DecodeError, msgspec.ValidationError)


class OneLine(logging.Filter):
    """Turns a record of a malformed message's traceback into one warning line."""

    def filter(self, record: logging.LogRecord) -> bool:
        error = record.exc_info[1] if record.exc_info else None
        if isinstance(error, MALFORMED):
            record.msg = "a tab sent a malformed message (%s); its connection was closed"
            record.args = (error,)
            record.levelno, record.levelname = logging.WARNING, "WARNING"
            record.exc_info = record.exc_text = None
        return True


def install() -> None:
    """Put :class:`OneLine` on the websocket server's logger (once)."""
    logger = logging.getLogger(SERVER_LOGGER)
    if not any(isinstance(f, OneLine) for f in logger.filters):
        logger.addFilter(OneLine())
