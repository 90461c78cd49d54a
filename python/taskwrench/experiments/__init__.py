"""The paper's experiments (Lin & Sun, IJRR 2015, sec. 3), reproduced on the bundled tasks.

* :mod:`~taskwrench.experiments.figs10_12` - pencil, knife (cutting, spreading) and hammer: TWC
  projections, Barrett (and Shadow, hammer) grasps, Q-k curves with k0 (eq. 10);
* :mod:`~taskwrench.experiments.fig14` - mouse, plug, bulb: Q-optimal against epsilon-optimal
  grasps, coverage-coloured TWCs, Q-k curves;
* :mod:`~taskwrench.experiments.table1` - Table 1 in simulation: the grasps executed under a
  held-out demonstration, success rates and rank correlations;
* :func:`~taskwrench.experiments.report.reproduce` - all of them, one HTML report.

Each experiment is ``run(out_dir, quick=False, seed=0, *, advance=None)``: it writes PNG figures
and ``<name>.json`` into ``out_dir`` and returns that document. Seeded runs repeat their numbers
exactly (``timing`` excepted).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from taskwrench.experiments import fig14, figs10_12, table1

__all__ = ["EXPERIMENTS", "fig14", "figs10_12", "reproduce", "run_experiment", "table1"]

# Name -> module, in the order the report shows them.
EXPERIMENTS = {"figs10_12": figs10_12, "fig14": fig14, "table1": table1}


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


def reproduce(out_dir: str | Path, quick: bool = False, seed: int = 0, **kwargs: Any) -> Path:
    """Every experiment and one HTML report; see :func:`taskwrench.experiments.report.reproduce`."""
    from taskwrench.experiments.report import reproduce as _reproduce

    return _reproduce(out_dir, quick=quick, seed=seed, **kwargs)
