"""The ``taskwrench`` command line. Each subcommand lives in its own module with a ``register``
function that adds its parser; ``main`` dispatches to the chosen one.

Errors the user can fix (bad files, bad values) print one line ``taskwrench: error: ...`` and exit
with status 2; no traceback.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence

from taskwrench import __version__
from taskwrench._core import TaskwrenchError
from taskwrench.cli import demo, hand, plan, quality, record, reproduce, sweep, twc, validate

# Subcommand modules, in the order `taskwrench --help` lists them.
SUBCOMMANDS = [quality, plan, hand, demo, twc, record, validate, reproduce, sweep]


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="taskwrench",
        description="Task-oriented grasp planning by task coverage (Lin & Sun, IJRR 2015).",
    )
    parser.add_argument("--version", action="version", version=f"taskwrench {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for module in SUBCOMMANDS:
        module.register(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if not getattr(args, "run", None):
        parser.print_help()
        return 0
    try:
        return int(args.run(args) or 0)
    except (ValueError, FileNotFoundError, TaskwrenchError) as error:
        print(f"taskwrench: error: {error}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
