"""Facts about what the installable package holds: the product and none of its instruments.

The benchmarks and what they share with the tests live in tests/; the runtime package
``cartpole_ftc`` imports none of it, holds no benchmark, ships every one of its packages,
and each of its dependencies is imported by its own code (none is there for a benchmark).
"""

from __future__ import annotations

import ast
import re
import runpy
import subprocess
import sys
import tomllib
from collections.abc import Iterator
from importlib.metadata import packages_distributions
from pathlib import Path

import pytest

import cartpole_ftc

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = Path(cartpole_ftc.__file__).parent
PYPROJECT = tomllib.loads((ROOT / "pyproject.toml").read_text())
BIN = Path(sys.executable).parent


def modules() -> list[Path]:
    """Every Python file of the runtime package."""
    return sorted(PACKAGE.rglob("*.py"))


def imported(path: Path) -> Iterator[str]:
    """The names of the modules a file imports (its relative imports are its package's)."""
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            yield from (alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            yield node.module


def top_level_imports() -> set[str]:
    return {name.split(".")[0] for path in modules() for name in imported(path)}


def test_no_module_of_the_package_imports_the_tests_or_their_benchmarks():
    offenders = [
        f"{path.relative_to(PACKAGE)}: {name}"
        for path in modules()
        for name in imported(path)
        if name.split(".")[0] == "tests"
    ]
    assert not offenders


def test_the_package_holds_no_benchmark():
    assert modules(), f"no modules found in {PACKAGE}"
    assert not [path for path in modules() if "bench" in path.stem]


def test_every_folder_of_the_package_is_a_package_it_ships():
    shipped = set(PYPROJECT["tool"]["setuptools"]["packages"])
    folders = {  # a folder without __init__.py is a namespace package, shipped only if listed
        ".".join(("cartpole_ftc", *path.parent.relative_to(PACKAGE).parts)) for path in modules()
    }
    assert "cartpole_ftc.classroom" in folders
    assert folders <= shipped, folders - shipped


def test_every_runtime_dependency_is_imported_by_the_package_itself():
    providers = packages_distributions()  # import name -> distributions providing it
    used = {normalised(dist) for name in top_level_imports() for dist in providers.get(name, [])}
    declared = [re.split(r"[\[<>=!~; ]", spec, maxsplit=1)[0] for spec in dependencies()]
    assert declared, "no dependencies read from pyproject.toml"
    assert not [dist for dist in declared if normalised(dist) not in used]


def dependencies() -> list[str]:
    return PYPROJECT["project"]["dependencies"]


def normalised(name: str) -> str:
    """A distribution's name as PEP 503 compares them."""
    return re.sub(r"[-_.]+", "-", name).lower()


def test_the_classroom_command_is_installed_with_the_package_and_explains_itself(
    monkeypatch, capsys
):
    script = [str(BIN / "cartpole-ftc"), "classroom", "--help"]
    done = subprocess.run(script, capture_output=True, text=True, timeout=120, check=False)
    assert done.returncode == 0, done.stderr
    monkeypatch.setattr(sys, "argv", ["-m", "--help"])
    with pytest.raises(SystemExit) as module_exit:  # python -m cartpole_ftc.classroom --help
        runpy.run_module("cartpole_ftc.classroom", run_name="__main__")
    assert module_exit.value.code == 0
    for shown in (done.stdout, capsys.readouterr().out):
        assert shown.startswith("usage: cartpole-ftc classroom")
        for option in ("--tabs", "--users", "--seconds", "--url", "--pid"):
            assert option in shown
