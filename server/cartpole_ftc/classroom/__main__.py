"""``python -m cartpole_ftc.classroom [--tabs N] ...``: the same as ``cartpole-ftc classroom``."""

import sys

from cartpole_ftc.cli import main

if __name__ == "__main__":  # not when a member process started by spawn imports it
    sys.exit(main(["classroom", *sys.argv[1:]]))
