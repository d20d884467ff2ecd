"""A progress bar for long work on the command line: drawn on a terminal, silent when piped."""

from __future__ import annotations

import sys
import threading
from collections.abc import Callable, Iterator
from contextlib import contextmanager

from tqdm import tqdm


@contextmanager
def progress_bar(total: int, label: str) -> Iterator[Callable[..., None]]:
    """Yields ``advance(n, note=None)``, to call as n more of ``total`` runs finish (from any
    thread); a ``note`` (e.g. the best so far) is shown after the bar.

    The bar goes to stderr, and only when stderr is a terminal.
    """
    lock = threading.Lock()
    with tqdm(
        total=total, desc=label, unit="run", disable=not sys.stderr.isatty(), file=sys.stderr
    ) as bar:

        def advance(runs: int, note: str | None = None) -> None:
            with lock:
                if note is not None:
                    bar.set_postfix_str(note, refresh=False)
                bar.update(runs)

        yield advance
