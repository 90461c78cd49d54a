"""Command-line options that several subcommands declare the same way."""

from __future__ import annotations

import argparse
from collections.abc import Sequence

__all__ = ["add_point_option"]


def add_point_option(
    parser: argparse.ArgumentParser,
    flag: str,
    help: str,
    default: Sequence[float] | None = None,
) -> None:
    """A point or vector given as three numbers, ``FLAG X Y Z`` (metres where it is a point).

    Parameters
    ----------
    parser : argparse.ArgumentParser
    flag : str
        The option, e.g. ``"--center"``.
    help : str
        Its help text (say the unit and the default).
    default : (3,) float, optional
        None: the option is absent unless given.
    """
    parser.add_argument(
        flag, type=float, nargs=3, default=default, metavar=("X", "Y", "Z"), help=help
    )
