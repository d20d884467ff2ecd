"""The test suite (pytest collects ``test_*.py``), its shared helpers (``support/``) and the
benchmarks (``benchmarks/``, run by hand from the repository's root as
``python -m tests.benchmarks.<name>``; pytest does not collect them).

A regular package, so that ``tests`` from the repository's root is this folder, whatever
else is installed: a package of the same name elsewhere on the path cannot take its place.
"""
