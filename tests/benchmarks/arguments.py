"""The command line every benchmark starts from: its name as it is run, its docstring (what
it measures, against what goal) as its help. A helper of the benchmarks, not one itself."""

from __future__ import annotations

import argparse


def benchmark_parser(module: str, doc: str | None) -> argparse.ArgumentParser:
    """The parser of ``python -m <module>`` (e.g. ``tests.benchmarks.tabs``), its ``doc``
    shown as written under the usage line."""
    return argparse.ArgumentParser(
        prog=f"python -m {module}",
        description=doc,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
