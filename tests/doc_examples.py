"""The fenced blocks of a Markdown document, each run as written or listed as not runnable.

The README and every guide of ``web/docs/`` are held to one rule: each fenced block is
either run (by a function of that document's test, against a live ``cartpole-ftc serve``
that all of them share, in one working folder per document, in the document's order) or
listed in its ``not_runnable`` with the reason. A block that is neither fails, and so does
an entry that matches no block. A test knows a block by its first line. The one rewrite of
a block is its port: ``127.0.0.1:8000`` becomes the live server's.

Blocks run in this process where that is the same thing: a line that is a plain
``cartpole-ftc …`` command (no pipe, redirection, variable or glob) calls the console
script's own function, ``cartpole_ftc.cli:main``, with the words the shell would pass it,
and a Python block is executed as a fresh ``__main__``; each in the document's folder,
its output captured. That spares the package's import (seconds) per line, and nothing
else: the console script itself is what starts the live server. Anything else (curl, a
pipe, an environment variable) runs in ``bash``.
"""

from __future__ import annotations

import contextlib
import io
import json
import os
import re
import shlex
import subprocess
import sys
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
BIN = Path(sys.executable).parent
DOCUMENTED_PORT = "127.0.0.1:8000"
CLI = "cartpole-ftc"
SHELL_ONLY = re.compile(r"[|&;<>$`*?~]")  # what only a shell would make of a line


@dataclass(frozen=True)
class Block:
    """A fenced block: its language, its text and the line it starts on."""

    language: str
    text: str
    line: int

    @property
    def key(self) -> str:
        """Its first line, by which a test knows it."""
        return self.text.splitlines()[0].strip()


def blocks(path: Path) -> list[Block]:
    """Every fenced block of a Markdown file, in order."""
    found, inside, language, lines, start = [], False, "", [], 0
    for number, line in enumerate(path.read_text().splitlines(), start=1):
        fence = re.match(r"^```(\w*)\s*$", line)
        if fence and not inside:
            inside, language, lines, start = True, fence.group(1), [], number
        elif line.rstrip() == "```" and inside:
            inside = False
            found.append(Block(language, "\n".join(lines) + "\n", start))
        elif inside:
            lines.append(line)
    assert not inside, f"{path.name}: the block opened on line {start} is never closed"
    return found


@dataclass
class Context:
    """Where a document's blocks run: the live server's port (None for blocks that need
    none) and one working folder."""

    port: int | None
    folder: Path

    def rewrite(self, text: str) -> str:
        """The documented port replaced by the live server's: the one rewrite allowed."""
        if DOCUMENTED_PORT not in text:
            return text
        assert self.port is not None, "a block that calls the server, run without one"
        return text.replace(DOCUMENTED_PORT, f"127.0.0.1:{self.port}")

    def environ(self) -> dict[str, str]:
        return {**os.environ, "PATH": f"{BIN}{os.pathsep}{os.environ['PATH']}"}

    def sh(self, text: str, check: bool = True) -> subprocess.CompletedProcess[str]:
        """A shell text: its ``cartpole-ftc`` commands in this process, one after the other
        until one fails (as ``bash -e``), or the whole text in bash."""
        commands = cli_commands(self.rewrite(text))
        if commands is None:
            return self._run(["bash", "-euo", "pipefail", "-c", self.rewrite(text)], check)
        out, err, code = [], [], 0
        for argv in commands:
            done = self._cli(argv)
            out.append(done.stdout)
            err.append(done.stderr)
            if (code := done.returncode) != 0:
                break
        done = subprocess.CompletedProcess([CLI], code, "".join(out), "".join(err))
        if check:
            assert code == 0, f"exit {code}:\n{done.stdout}\n{done.stderr}"
        return done

    def python(self, text: str) -> str:
        """A Python block run as ``__main__`` in the folder; what it printed."""
        out = io.StringIO()
        with contextlib.chdir(self.folder), contextlib.redirect_stdout(out):
            exec(compile(self.rewrite(text), "<block>", "exec"), {"__name__": "__main__"})
        return out.getvalue()

    def _cli(self, argv: list[str]) -> subprocess.CompletedProcess[str]:
        from cartpole_ftc.cli import main

        out, err = io.StringIO(), io.StringIO()
        with (
            contextlib.chdir(self.folder),
            contextlib.redirect_stdout(out),
            contextlib.redirect_stderr(err),
        ):
            try:
                code = main(argv)
            except SystemExit as exit_:  # argparse's refusals
                code = exit_.code if isinstance(exit_.code, int) else 1
        return subprocess.CompletedProcess([CLI, *argv], code, out.getvalue(), err.getvalue())

    def _run(self, argv: list[str], check: bool) -> subprocess.CompletedProcess[str]:
        done = subprocess.run(
            argv,
            cwd=self.folder,
            env=self.environ(),
            capture_output=True,
            text=True,
            timeout=120,
        )
        if check:
            assert done.returncode == 0, f"exit {done.returncode}:\n{done.stdout}\n{done.stderr}"
        return done


def cli_commands(text: str) -> list[list[str]] | None:
    """The arguments of each ``cartpole-ftc`` command of a shell text, a line each (a
    backslash continues a line); None unless every line is such a plain command."""
    commands = []
    for line in text.replace("\\\n", " ").splitlines():
        if not line.strip() or line.lstrip().startswith("#"):
            continue
        if line.split()[0] != CLI or SHELL_ONLY.search(line):
            return None
        commands.append(shlex.split(line, comments=True)[1:])
    return commands


Runner = Callable[[Block, Context], None]


@dataclass(frozen=True)
class Examples:
    """A document's blocks and how its test treats each: run by a runner, or not runnable
    for a stated reason."""

    path: Path
    runners: Mapping[str, Runner] = field(default_factory=dict)
    not_runnable: Mapping[str, str] = field(default_factory=dict)

    def assert_claimed(self) -> None:
        """Every block is run or listed; every entry names a block; no two blocks start
        alike (the first line is how they are told apart)."""
        found = blocks(self.path)
        keys = [block.key for block in found]
        claimed = {**self.runners, **self.not_runnable}
        unclaimed = [f"line {b.line}: {b.key}" for b in found if b.key not in claimed]
        assert unclaimed == [], f"{self.path.name}: blocks neither run nor listed as not runnable"
        assert len(keys) == len(set(keys)), f"{self.path.name}: two blocks start alike"
        stale = [key for key in [*self.runners, *self.not_runnable] if key not in keys]
        assert stale == [], f"{self.path.name}: entries that match no block"
        assert not set(self.runners) & set(self.not_runnable)

    def assert_run(self, url: str | None, folder: Path) -> None:
        """Run every runnable block, in order, in ``folder`` against the server at ``url``
        (None: the blocks need none); every runner's failure is reported, not only the
        first."""
        ctx = Context(port=None if url is None else int(url.rsplit(":", 1)[1]), folder=folder)
        runnable = [block for block in blocks(self.path) if block.key in self.runners]
        failures = []
        for block in runnable:
            try:
                self.runners[block.key](block, ctx)
            except AssertionError as error:
                failures.append(f"{self.path.name} line {block.line} ({block.key}): {error}")
        assert failures == []
        assert len(runnable) == len(self.runners)


def json_values(text: str) -> list:
    """The JSON values printed one after another, as several curl calls print them."""
    decoder, values, index = json.JSONDecoder(), [], 0
    while index < len(text.rstrip()):
        value, index = decoder.raw_decode(text, index)
        values.append(value)
        while index < len(text) and text[index].isspace():
            index += 1
    return values
