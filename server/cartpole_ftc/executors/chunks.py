"""Cutting a list of runs into the executor's chunks: about 50 ms of one core each.

A chunk is counted in control periods (a run of 40 s at Ts = 1 ms is 40,000): short enough
that other work interleaves and a cancel takes effect quickly, long enough that handing
a chunk to a worker costs nothing by comparison.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Iterator
from typing import TypeVar

T = TypeVar("T")

CHUNK_STEPS = 250_000  # control periods per chunk: about 50 ms of one core


def chunked(
    items: Iterable[T], steps_of: Callable[[T], int], steps: int = CHUNK_STEPS
) -> Iterator[list[T]]:
    """Consecutive items grouped into chunks of at least ``steps`` control periods (the last
    may hold fewer); ``steps_of(item)`` is an item's cost."""
    chunk: list[T] = []
    total = 0
    for item in items:
        chunk.append(item)
        total += steps_of(item)
        if total >= steps:
            yield chunk
            chunk, total = [], 0
    if chunk:
        yield chunk
