"""Facts about importing the app: it does not pay for what only a search needs."""

from __future__ import annotations

import subprocess
import sys

# A fresh interpreter, so that no test of this process has imported cma already.
PROBE = """
import sys
import cartpole_ftc.service.app, cartpole_ftc.cli
from cartpole_ftc.analysis.tune import TuneBest, TuneResult, TuneSpec
TuneSpec().prepare()  # a job is validated, and its cost checked, without a search
print(sorted(name for name in ("cma", "cartpole_ftc.analysis.tune") if name in sys.modules))
"""


def test_importing_the_app_and_the_cli_and_preparing_a_tune_does_not_import_cma():
    done = subprocess.run(
        [sys.executable, "-c", PROBE], capture_output=True, text=True, timeout=120, check=True
    )
    # cma takes seconds to import: the search imports it where it runs.
    assert done.stdout.split("\n")[0] == "['cartpole_ftc.analysis.tune']"
