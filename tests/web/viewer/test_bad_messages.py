"""Facts about the log of a tab's malformed message: one line, not a traceback."""

from __future__ import annotations

import logging
import sys

import msgspec

from cartpole_ftc.viewer.bad_messages import OneLine


def failed(error: Exception) -> logging.LogRecord:
    """The record the websocket server logs when its handler raises ``error``."""
    try:
        raise error
    except Exception:
        info = sys.exc_info()
    return logging.LogRecord(
        "websockets.server", logging.ERROR, "", 0, "connection handler failed", (), info
    )


def test_a_malformed_message_is_one_warning_line():
    try:
        msgspec.msgpack.decode(b"\x93garbage")
    except msgspec.DecodeError as error:
        record = failed(error)
    assert OneLine().filter(record)
    text = logging.Formatter().format(record)
    assert record.levelname == "WARNING" and "\n" not in text
    assert text.startswith("a tab sent a malformed message (MessagePack data is malformed")


def test_any_other_failure_keeps_its_traceback():
    record = failed(RuntimeError("a bug"))
    assert OneLine().filter(record)
    text = logging.Formatter().format(record)
    assert record.levelname == "ERROR" and "Traceback" in text and "RuntimeError: a bug" in text
