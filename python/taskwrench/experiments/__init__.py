"""The paper's experiments (Lin & Sun, IJRR 2015, sec. 3), reproduced on the bundled tasks.

* :mod:`~taskwrench.experiments.figs10_12` - pencil, knife (cutting, spreading) and hammer: TWC
  projections, Barrett (and Shadow, hammer) grasps, Q-k curves with k0 (eq. 10);
* :mod:`~taskwrench.experiments.fig14` - mouse, plug, bulb: Q-optimal against epsilon-optimal
  grasps, coverage-coloured TWCs, Q-k curves;
* :mod:`~taskwrench.experiments.table1` - Table 1 in simulation: the grasps executed under a
  held-out demonstration, success rates and rank correlations;
* :mod:`~taskwrench.experiments.coverage_study` - measured task coverage (issue 23): breaking
  scales of a force-limited hand against Q, q_hand and epsilon, within and across grasps, and
  Table 1 again with the force-limited hand;
* :func:`~taskwrench.experiments.report.reproduce` - all of them, one HTML report.

Each experiment is ``run(out_dir, quick=False, seed=0, *, advance=None)``: it writes PNG figures
and ``<name>.json`` into ``out_dir`` and returns that document. Seeded runs repeat their numbers
exactly (``timing`` excepted).
"""

from __future__ import annotations

from taskwrench.experiments import coverage_study, fig14, figs10_12, table1
from taskwrench.experiments.registry import EXPERIMENTS, check_names, run_experiment
from taskwrench.experiments.report import reproduce

__all__ = [
    "EXPERIMENTS",
    "check_names",
    "coverage_study",
    "fig14",
    "figs10_12",
    "reproduce",
    "run_experiment",
    "table1",
]
