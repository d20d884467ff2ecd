"""The classroom guide (web/docs/classroom.md): its blocks, and its limits table, which is
the settings' own: every field of ``Settings`` with its variable, default and description.

When a setting is added or changed, this test fails and prints the table to paste under
the guide's "Limits" heading.
"""

from __future__ import annotations

from typing import Any

from cartpole_ftc.batch import MAX_GRID_AXES, MAX_OVERRIDES
from cartpole_ftc.bounds import MAX_ERRORS
from cartpole_ftc.schema import MAX_KICK_DURATION, MAX_KICK_FORCE, MAX_KICKS
from cartpole_ftc.settings import Settings
from tests.doc_examples import ROOT, Examples

GUIDE = ROOT / "web" / "docs" / "classroom.md"
EXAMPLES = Examples(
    GUIDE,
    not_runnable={
        "docker build -t cartpole-ftc .": "needs Docker, and the base image from the internet",
        "CARTPOLE_FTC_TRUSTED_PROXIES=127.0.0.1 \\": (
            "`serve` itself, behind a reverse proxy with a public name; the two settings are "
            "tested by the service's tests of clients and origins"
        ),
        "location / {": "an nginx configuration, not a command: it needs nginx and a TLS name",
        "one process (CARTPOLE_FTC_PAGE_PROCESSES=1)": (
            "what the many-tab benchmark printed: output, not a command"
        ),
        "python -m tests.benchmarks.tabs --tabs 1,25,50 --idle 300": (
            "a benchmark of minutes that loads the whole machine; run by hand, not in tests"
        ),
    },
)


def test_every_block_is_run_or_listed_as_not_runnable():
    EXAMPLES.assert_claimed()


def limits_table() -> str:
    """The table of every setting, from ``Settings``: variable, default, description."""
    prefix = Settings.model_config["env_prefix"]
    rows = ["| environment variable | default | what it sets |", "|---|---|---|"]
    for name, field in Settings.model_fields.items():
        variable = f"`{prefix}{name.upper()}`"
        rows.append(f"| {variable} | {shown(name, field.default)} | {field.description} |")
    return "\n".join(rows)


def shown(name: str, default: Any) -> str:
    """A default as the table shows it: sizes in bytes in KiB or MiB, thousands grouped."""
    if default is None:
        return "unset"
    if default == "":
        return "none"
    if isinstance(default, float):
        return f"{default:g}"
    for unit, size in (("MiB", 1024**2), ("KiB", 1024)):
        if name.endswith("_bytes") and default % size == 0:
            return f"{default // size} {unit}"
    return f"{default:,}"


def test_the_limits_table_is_every_setting_with_its_default():
    section = GUIDE.read_text().split("\n## Limits\n")[1].split("\n## ")[0]
    table = limits_table()
    assert table in section, f"paste this table under '## Limits' in {GUIDE.name}:\n{table}"
    assert len(table.splitlines()) == 2 + len(Settings.model_fields)


def test_the_defaults_are_shown_in_their_units():
    assert shown("max_body_bytes", 2 * 1024 * 1024) == "2 MiB"
    assert shown("max_header_bytes", 32 * 1024) == "32 KiB"
    assert shown("max_batch_steps", 400_000_000) == "400,000,000"
    assert shown("max_duration", 600.0) == "600" and shown("frame_budget", 0.5) == "0.5"
    assert shown("trusted_proxies", "") == "none" and shown("data_dir", None) == "unset"


def test_the_limits_fixed_by_the_schema_are_the_schemas():
    text = " ".join(GUIDE.read_text().split())
    assert (
        f"a run holds at most {MAX_KICKS} `kicks`, each at most {MAX_KICK_DURATION:g} s long "
        f"and 10⁴ N strong" in text
    )
    assert MAX_KICK_FORCE == 1e4
    overrides = f"a run's overrides at most {MAX_OVERRIDES} fields"
    assert f"{overrides}, a grid at most {MAX_GRID_AXES} axes" in text
    assert f"an answer lists at most {MAX_ERRORS} errors" in text
