"""Who asks about a job: the tokens it presents, read from the header or the query, and
kept out of the access log."""

from __future__ import annotations

import logging

from starlette.requests import Request

from cartpole_ftc.service.owners import RedactTokens, caller_of, redacted


def request(query: str = "", headers: list[tuple[bytes, bytes]] | None = None) -> Request:
    scope = {
        "type": "http",
        "query_string": query.encode(),
        "headers": headers or [],
        "client": ("10.0.0.2", 1),
    }
    return Request(scope)


def test_tokens_come_from_the_header_repeated_or_listed_and_from_the_query():
    headers = [(b"x-job-token", b"a, b"), (b"x-job-token", b"c")]
    caller = caller_of(request("token=d&token=", headers))
    assert caller.address == "10.0.0.2" and caller.tokens == ("a", "b", "c", "d")
    assert caller_of(request()).tokens == ()


def test_a_token_in_a_logged_path_is_blanked_out():
    assert redacted("/api/jobs/1/events?token=s3cr3t&x=1") == "/api/jobs/1/events?token=***&x=1"
    assert redacted("/api/jobs?a=1&token=s3cr3t") == "/api/jobs?a=1&token=***"
    record = logging.LogRecord(
        "uvicorn.access", logging.INFO, "", 0, '%s - "%s %s"', ("1.2.3.4", "GET", "/?token=k"), None
    )
    assert RedactTokens().filter(record) and "k" not in record.getMessage().split("token=")[1]
