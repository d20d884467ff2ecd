"""A progress bar for long work on the command line: drawn on a terminal, silent when piped."""

from __future__ import annotations

import sys
import threading
from collections.abc import Callable, Iterator
from contextlib import contextmanager

from tqdm import tqdm


@contextmanager
def progress_bar(total: int, label: str) -> Iterator[Callable[[int], None]]:
    """Yields ``advance(n)``, to call as n more of ``total`` runs finish (from any thread).

    The bar goes to stderr, and only when stderr is a terminal.
    """
    lock = threading.Lock()
    with tqdm(
        total=total, desc=label, unit="run", disable=not sys.stderr.isatty(), file=sys.stderr
    ) as bar:

        def advance(runs: int) -> None:
            with lock:
                bar.update(runs)

        yield advance
