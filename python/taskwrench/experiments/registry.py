"""The experiments by name, in the order the report shows them, and the check of a name list.

A leaf below the package's ``__init__`` so that :mod:`~taskwrench.experiments.report` can use it
without importing the package that re-exports the report (no import circle).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from taskwrench.experiments import coverage_study, fig14, figs10_12, table1

__all__ = ["EXPERIMENTS", "check_names", "run_experiment"]

# Name -> module, in the order the report shows them.
EXPERIMENTS = {
    "figs10_12": figs10_12,
    "fig14": fig14,
    "table1": table1,
    "coverage": coverage_study,
}


def check_names(names: Any) -> list[str]:
    """The experiment names, checked (ValueError naming the unknown one)."""
    if names is None:
        return list(EXPERIMENTS)
    if isinstance(names, str):
        names = [names]
    names = list(names)
    for n in names:
        if n not in EXPERIMENTS:
            raise ValueError(f"experiment: expected one of {', '.join(EXPERIMENTS)}, got {n!r}")
    if not names:
        raise ValueError("experiments: expected at least one experiment name, got none")
    return names


def run_experiment(
    name: str, out_dir: str | Path, quick: bool = False, seed: int = 0, **kwargs: Any
) -> dict[str, Any]:
    """Run one experiment by name (see :data:`EXPERIMENTS`); returns its JSON document."""
    (name,) = check_names([name])
    return EXPERIMENTS[name].run(out_dir, quick=quick, seed=seed, **kwargs)
