"""The ``taskwrench`` command line. Each subcommand lives in its own module with a ``register``
function that adds its parser; ``main`` dispatches to the chosen one.

Exit codes, the same for every command: 0 done; 1 the work ran but some of it failed (the command
prints a summary), or an internal error; 2 bad input or usage, or a missing optional extra, with
one line ``taskwrench: error: ...`` and no traceback; 130 interrupted by Ctrl-C (one line; work
that keeps partial results has written them). Set ``TASKWRENCH_DEBUG=1`` to see the traceback of an
internal error.
"""

from __future__ import annotations

import argparse
import os
import sys
import warnings
from collections.abc import Sequence

from taskwrench import __version__
from taskwrench._core import Cancelled, TaskwrenchError
from taskwrench._extras import MissingExtraError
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


EXIT_OK, EXIT_FAILED, EXIT_USAGE, EXIT_INTERRUPTED = 0, 1, 2, 130


def _one_line(error: BaseException) -> str:
    text = " ".join(str(error).split())
    return text if len(text) <= 2000 else text[:2000] + " ..."


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit code (see the module docstring)."""
    # A warning prints as one line, "taskwrench: warning: ...", without the source line that
    # Python's default format adds (it points into the library, not at the user's input).
    formatwarning = warnings.formatwarning
    warnings.formatwarning = _warning_line
    try:
        return _main(argv)
    finally:
        warnings.formatwarning = formatwarning


def _warning_line(message, category, filename, lineno, line=None) -> str:  # noqa: ARG001
    return f"taskwrench: warning: {_one_line(message)}\n"


def _main(argv: Sequence[str] | None) -> int:
    try:
        parser = build_parser()
        args = parser.parse_args(argv)
        if not getattr(args, "run", None):
            parser.print_help()
            return EXIT_OK
        return int(args.run(args) or 0)
    except (KeyboardInterrupt, Cancelled):
        print("taskwrench: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED
    except (ValueError, OSError, TaskwrenchError, MissingExtraError) as error:
        # OSError covers a missing, unreadable or unwritable file (it names the path);
        # MissingExtraError says which extra to install (taskwrench._extras).
        print(f"taskwrench: error: {_one_line(error)}", file=sys.stderr)
        return EXIT_USAGE
    except SystemExit:
        raise
    except Exception as error:
        if os.environ.get("TASKWRENCH_DEBUG"):
            raise
        print(
            f"taskwrench: internal error: {type(error).__name__}: {_one_line(error)} "
            "(TASKWRENCH_DEBUG=1 shows the traceback)",
            file=sys.stderr,
        )
        return EXIT_FAILED


if __name__ == "__main__":
    sys.exit(main())
