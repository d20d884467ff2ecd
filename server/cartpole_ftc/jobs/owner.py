"""Whose a job is: the holder of its secret token, and, for a listing, the address it came from.

Submitting a job (any kind) gives its submitter a token, :func:`new_token`, of
:data:`TOKEN_BYTES` random bytes; the store keeps only its SHA-256 (:func:`token_hash`), so
the file, a backup of it or a log of its rows gives no one the right to a job. Reading,
cancelling, deleting and following a job need the token (:meth:`Caller.holds`, a
constant-time comparison); a listing shows the jobs whose tokens the caller presents and
those it submitted from its own address, never another's. A job of a file older than tokens
has none, and nobody holds it. A page's tab is a caller like any other: the address of its
jobs is the tab's (``page:<id>``) and their tokens are kept by the tab.
"""

from __future__ import annotations

import hashlib
import hmac
import secrets
from dataclasses import dataclass

from cartpole_ftc.jobs.store import JobRecord

TOKEN_BYTES = 24  # 192 bits: no guessing


def new_token() -> str:
    """A fresh secret token (URL-safe text)."""
    return secrets.token_urlsafe(TOKEN_BYTES)


def token_hash(token: str) -> str:
    """What the store keeps of a token: its SHA-256, in hex."""
    return hashlib.sha256(token.encode()).hexdigest()


@dataclass(frozen=True)
class Caller:
    """Who asks about jobs: the client's address and the tokens it presents."""

    address: str
    tokens: tuple[str, ...] = ()

    def owners(self) -> list[str]:
        """The hashes of the tokens presented (for a listing)."""
        return [token_hash(token) for token in self.tokens]

    def holds(self, record: JobRecord) -> bool:
        """Whether the caller presents the job's token."""
        if not record.owner:
            return False
        return any(hmac.compare_digest(owner, record.owner) for owner in self.owners())
