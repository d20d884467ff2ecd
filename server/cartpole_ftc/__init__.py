"""Finite-time stabilisation of the cart–pole: simulation core.

``simulate(request)`` runs the chapter's controller (or a baseline) on the cart–pole and
returns a :class:`~cartpole_ftc.schema.SimulationResult`. This package knows nothing of HTTP or 3D.
"""

from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("cartpole-ftc")
except PackageNotFoundError:  # running from a source tree that was not installed
    __version__ = "0.0.0"

from cartpole_ftc import numba_cache

# Before anything imports numba: its cache goes to a per-user directory, not into this package.
numba_cache.configure()

from cartpole_ftc.results import simulate  # noqa: E402

__all__ = ["__version__", "simulate"]
