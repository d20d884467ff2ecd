"""Facts about whose a job is: a fresh secret token, kept as a hash, held by who presents it."""

from __future__ import annotations

import dataclasses

from cartpole_ftc.jobs.owner import Caller, new_token, token_hash
from cartpole_ftc.jobs.store import JobRecord

RECORD = JobRecord("id", "map", "10.0.0.2", "done", "{}", 1, 1, 0.0, 0.0, 0.0, None)


def test_tokens_are_fresh_and_long_and_kept_as_their_hash():
    tokens = {new_token() for _ in range(100)}
    assert len(tokens) == 100 and min(len(token) for token in tokens) >= 32
    token = next(iter(tokens))
    assert token_hash(token) == token_hash(token) != token and len(token_hash(token)) == 64


def test_only_a_caller_presenting_the_token_holds_the_job():
    token = new_token()
    record = dataclasses.replace(RECORD, owner=token_hash(token))
    assert Caller("anywhere", ("other", token)).holds(record)
    assert not Caller("10.0.0.2").holds(record)  # its address alone is not enough
    assert not Caller("10.0.0.2", (token_hash(token),)).holds(record)  # nor the stored hash
    assert not Caller("x", (token,)).holds(RECORD)  # a job without a token is nobody's
