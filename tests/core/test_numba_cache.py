"""Facts about where numba's cache goes: a per-user directory, never the installed package."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import sysconfig
import tempfile
import time
from pathlib import Path

import httpx
import pytest

from cartpole_ftc import numba_cache

SOURCE_TREE = Path(__file__).resolve().parents[2]


def test_the_users_numba_cache_dir_is_left_alone(tmp_path):
    environ = {"NUMBA_CACHE_DIR": str(tmp_path / "mine"), "HOME": str(tmp_path)}
    assert numba_cache.configure(environ) == str(tmp_path / "mine")
    assert environ["NUMBA_CACHE_DIR"] == str(tmp_path / "mine")
    assert not (tmp_path / ".cache").exists()


DIGEST = numba_cache.sources_digest()


def test_xdg_cache_home_comes_first(tmp_path):
    environ = {"XDG_CACHE_HOME": str(tmp_path / "xdg"), "HOME": str(tmp_path / "home")}
    chosen = tmp_path / "xdg" / "cartpole-ftc" / "numba" / DIGEST
    assert numba_cache.configure(environ) == str(chosen)
    assert chosen.is_dir()


def test_without_xdg_it_is_under_the_home_cache(tmp_path):
    environ = {"XDG_CACHE_HOME": "relative/is/ignored", "HOME": str(tmp_path)}
    chosen = tmp_path / ".cache" / "cartpole-ftc" / "numba" / DIGEST
    assert numba_cache.configure(environ) == str(chosen)


def package_copy(tmp_path: Path) -> Path:
    """A copy of the package's sources, to edit."""
    copy = tmp_path / "cartpole_ftc"
    shutil.copytree(Path(numba_cache.__file__).parent, copy, ignore=shutil.ignore_patterns("*.pyc"))
    return copy


def test_editing_a_compiled_helper_gives_a_cache_of_its_own_and_other_edits_do_not(tmp_path):
    # numba checks a cached loop against its own file only: an edit of a helper it calls
    # (the swing-up law) must not find the loop compiled with the old helper.
    package = package_copy(tmp_path)
    before = numba_cache.sources_digest(package)
    assert before == DIGEST
    (package / "viewer" / "outcome.py").write_text("# no compiled code here\n", "utf-8")
    assert numba_cache.sources_digest(package) == before
    helper = package / "controllers" / "swingup.py"
    helper.write_text(helper.read_text("utf-8") + "\n# edited\n", "utf-8")
    assert numba_cache.sources_digest(package) != before


def test_caches_of_other_sources_are_removed_once_unused_for_a_week(tmp_path):
    base = tmp_path / ".cache" / "cartpole-ftc" / "numba"
    stale, recent, legacy = base / "0123456789abcdef", base / "fedcba9876543210", base / "old"
    for folder in (stale, recent, legacy):
        (folder / "cartpole_ftc_x").mkdir(parents=True)
    week_ago = time.time() - numba_cache.UNUSED_FOR - 60
    for folder in (stale, legacy):
        os.utime(folder, (week_ago, week_ago))
    chosen = Path(numba_cache.configure({"HOME": str(tmp_path)}))
    assert chosen == base / DIGEST
    assert sorted(base.iterdir()) == sorted([chosen, recent])


def test_an_unusable_home_falls_back_to_the_temporary_directory(tmp_path):
    blocker = tmp_path / "a-file"
    blocker.write_text("not a directory")
    environ = {"XDG_CACHE_HOME": str(blocker), "HOME": str(blocker)}
    chosen = Path(numba_cache.configure(environ))
    assert chosen.parent.parent.parent == Path(tempfile.gettempdir())
    assert chosen.parent.name == "numba" and chosen.name == DIGEST and chosen.is_dir()


def test_the_loaded_package_caches_outside_its_folder():
    from numba.core import config

    package = Path(numba_cache.__file__).parent
    assert config.CACHE_DIR
    assert package not in Path(config.CACHE_DIR).resolve().parents


@pytest.mark.timeout(240)
@pytest.mark.slow  # builds and installs the package into a fresh environment
def test_an_installed_package_never_writes_into_its_folder(tmp_path, cli_server):
    """A non-editable install into a fresh venv (reusing this venv's dependencies, offline):
    a simulation and a server start leave its folder exactly as pip wrote it."""
    venv = tmp_path / "venv"
    python = _venv_with_our_dependencies(venv)
    pip = [str(python), "-m", "pip", "install", "-q", "--no-deps", "--no-build-isolation"]
    subprocess.run([*pip, "--no-index", str(SOURCE_TREE)], check=True, cwd=tmp_path)
    package = Path(_run(python, "import cartpole_ftc; print(cartpole_ftc.__file__)")).parent
    assert venv in package.parents  # the installed copy, not the source tree
    before = _files(package)

    home = tmp_path / "home"
    env = {**_clean_environ(), "HOME": str(home)}
    run = "from cartpole_ftc import simulate; print(simulate({'preset': 'paper-gains'}).status)"
    assert _run(python, run, env=env) == "diverged"
    with cli_server([str(venv / "bin" / "cartpole-ftc")], env=env, cwd=tmp_path) as url:
        response = httpx.post(f"{url}/api/simulate", json={"preset": "scenario-1"}, timeout=60)
        assert response.status_code == 200
        assert httpx.get(url, timeout=30).status_code == 200
        assert httpx.get(f"{url}/guide/rest-api", timeout=30).status_code == 200  # shipped

    assert _files(package) == before
    assert list((home / ".cache" / "cartpole-ftc" / "numba").rglob("*.nbi"))


def _venv_with_our_dependencies(venv: Path) -> Path:
    """A venv without pip whose site-packages lists this venv's: the dependencies (and pip,
    setuptools) come from here, but not this venv's editable install of the package, since
    a .pth file in a listed directory is not processed."""
    subprocess.run([sys.executable, "-m", "venv", "--without-pip", str(venv)], check=True)
    python = venv / "bin" / "python"
    ours = sysconfig.get_path("purelib")
    theirs = _run(python, "import sysconfig; print(sysconfig.get_path('purelib'))")
    (Path(theirs) / "dependencies.pth").write_text(ours + "\n")
    return python


def _clean_environ() -> dict[str, str]:
    unset = {"NUMBA_CACHE_DIR", "XDG_CACHE_HOME", "PYTHONPATH", "VIRTUAL_ENV"}
    return {key: value for key, value in os.environ.items() if key not in unset}


def _run(python: Path, code: str, env: dict[str, str] | None = None) -> str:
    done = subprocess.run(
        [str(python), "-c", code],
        capture_output=True,
        text=True,
        env=env or _clean_environ(),
        cwd=python.parent,  # not the source tree, which would be importable from the cwd
        timeout=180,
    )
    assert done.returncode == 0, done.stderr
    return done.stdout.strip()


def _files(folder: Path) -> set[str]:
    return {str(path.relative_to(folder)) for path in folder.rglob("*")}
