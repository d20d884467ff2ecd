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

Below that directory the cache goes into a folder named for a digest of the package's
compiled sources (every module that mentions numba). numba checks a cached function against
its own file's time stamp only, not the files of the compiled functions it calls: editing
``controllers/swingup.py`` alone would leave ``simulator._closed_loop`` compiled with the
old law. A new digest starts an empty cache instead; digests unused for
:data:`UNUSED_FOR` are removed. numba keeps one subfolder per source directory in it, so
several installs never collide.
"""

from __future__ import annotations

import hashlib
import os
import shutil
import sys
import tempfile
import time
from collections.abc import Mapping, MutableMapping
from pathlib import Path

APP = "cartpole-ftc"
VARIABLE = "NUMBA_CACHE_DIR"
PACKAGE = Path(__file__).resolve().parent
UNUSED_FOR = 7 * 24 * 3600.0  # s: a compiled-sources folder left this long is removed


def sources_digest(package: Path = PACKAGE) -> str:
    """A digest of the package's modules that use numba (their paths and contents)."""
    digest = hashlib.sha256()
    for path in sorted(package.rglob("*.py")):
        text = path.read_bytes()
        if b"numba" in text:
            digest.update(path.relative_to(package).as_posix().encode() + b"\0" + text)
    return digest.hexdigest()[:16]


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


def cache_dir(environ: Mapping[str, str] = os.environ, package: Path = PACKAGE) -> Path | None:
    """The cache directory of these compiled sources in the first usable base (created if
    need be); None if the user set one or none can be written."""
    if environ.get(VARIABLE):
        return None
    for base in candidates(environ):
        if writable(base):
            chosen = base / sources_digest(package)
            if writable(chosen):
                os.utime(chosen)  # in use: kept by prune()
                prune(base, keep=chosen)
                return chosen
    return None


def prune(base: Path, keep: Path, unused_for: float = UNUSED_FOR) -> None:
    """Remove the folders in ``base`` other than ``keep`` not touched for ``unused_for`` s
    (the caches of sources since edited, or of installs since removed)."""
    oldest = time.time() - unused_for
    for folder in base.iterdir():
        try:
            if folder != keep and folder.is_dir() and folder.stat().st_mtime < oldest:
                shutil.rmtree(folder, ignore_errors=True)
        except OSError:  # another process removed it first
            continue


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
