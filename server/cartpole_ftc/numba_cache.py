"""Where numba keeps the compiled loop: a per-user cache directory, never the package's folder.

numba's default (``cache=True``) writes ``.nbi``/``.nbc`` files into a ``__pycache__`` beside
each source file, i.e. inside the installed package. Those files are not in the install's
record, so ``pip uninstall`` leaves the folder behind, and a ``cartpole_ftc/`` folder left in
``site-packages`` shadows a later editable install of the source tree. So, before numba is
first imported, :func:`configure` points ``NUMBA_CACHE_DIR`` at, in this order:

1. ``$NUMBA_CACHE_DIR`` as the user set it (left alone);
2. ``$XDG_CACHE_HOME/cartpole-ftc/numba``, or ``~/.cache/cartpole-ftc/numba``;
3. ``<temporary directory>/cartpole-ftc-<uid>/numba``, when 2 cannot be created or written
   (a read-only home): the loop is then compiled again after the temporary files are cleared.

numba keeps one subfolder per source directory in it, so several installs never collide.
"""

from __future__ import annotations

import os
import sys
import tempfile
from collections.abc import Mapping, MutableMapping
from pathlib import Path

APP = "cartpole-ftc"
VARIABLE = "NUMBA_CACHE_DIR"


def candidates(environ: Mapping[str, str]) -> list[Path]:
    """The directories to try for the cache, best first (the user's own setting aside)."""
    found = []
    xdg = environ.get("XDG_CACHE_HOME", "")
    if os.path.isabs(xdg):  # the XDG spec: a relative value is ignored
        found.append(Path(xdg) / APP / "numba")
    else:
        home = environ.get("HOME") or _home()
        if home:
            found.append(Path(home) / ".cache" / APP / "numba")
    uid = os.getuid() if hasattr(os, "getuid") else "user"  # Windows: the temp dir is per user
    found.append(Path(tempfile.gettempdir()) / f"{APP}-{uid}" / "numba")
    return found


def cache_dir(environ: Mapping[str, str] = os.environ) -> Path | None:
    """The first usable cache directory (created if need be); None if the user set one or
    none can be written."""
    if environ.get(VARIABLE):
        return None
    for path in candidates(environ):
        if writable(path):
            return path
    return None


def configure(environ: MutableMapping[str, str] = os.environ) -> str | None:
    """Set ``NUMBA_CACHE_DIR`` (and numba's config, if numba was imported before us).

    Returns the directory numba will cache in, or None when it is left to numba.
    """
    path = cache_dir(environ)
    if path is not None:
        environ[VARIABLE] = str(path)
    chosen = environ.get(VARIABLE) or None
    numba_config = sys.modules.get("numba.core.config")
    if chosen and numba_config is not None:  # numba read its environment already
        numba_config.CACHE_DIR = chosen
    return chosen


def writable(path: Path) -> bool:
    """Whether ``path`` exists as a directory (made if missing) in which files can be made."""
    try:
        path.mkdir(parents=True, exist_ok=True)
        tempfile.TemporaryFile(dir=path).close()
    except OSError:
        return False
    return True


def _home() -> str | None:
    try:
        return str(Path.home())
    except (RuntimeError, KeyError):  # no HOME and no password entry
        return None
