"""Table 1 in simulation (paper sec. 3.2): coverage planning against epsilon planning, executed
in Bullet and in MuJoCo.

For mouse sliding, plug insertion and bulb screwing, the Barrett is planned on the task's
planning demonstrations (every recorded demonstration but the last). The best grasp by Q(k0) and
the best by epsilon are taken from that one search; when one grasp is best by both, the epsilon
arm is the best-epsilon grasp among those with a lower Q, so the two arms are always different
grasps. Each is executed (:func:`taskwrench.validation.validate`) under the HELD-OUT
demonstration, applied over time, with seeded pose and friction perturbations that are the same
in both simulators. Success: the object stays within the slip thresholds relative to the hand.

Beside it: planner-execution consistency (the share of trials of the top-5 force-closure grasps
that survive settling under gravity), and the correlation study: per task, grasps spread over
the whole range of Q of the search (not only its top), a few trials each, the Spearman rank
correlation of success with Q and with epsilon with bootstrap 95 % intervals, and the partial
rank correlation of success with Q given epsilon (does Q predict what epsilon does not?). The
interpretation is generated from the numbers; nothing in it is fixed in advance.

One module per concept: :mod:`.config` (tasks, the paper's rates, thresholds, sizes),
:mod:`.stats` (tallies, Fisher's test, rank correlations), :mod:`.diagnosis` (why settle drops
dropped), :mod:`.interpretation`, :mod:`.tables`, :mod:`.plots` and :mod:`.experiment` (the run).
"""

from __future__ import annotations

from taskwrench.experiments.table1.config import (
    PAPER,
    PAPER_OVERALL,
    SIZES,
    SLIP_DEG,
    SLIP_MM,
    TASKS,
    Sizes,
)
from taskwrench.experiments.table1.experiment import run, steps
from taskwrench.experiments.table1.stats import bootstrap_spearman, partial_spearman, spearman

__all__ = [
    "PAPER",
    "PAPER_OVERALL",
    "SIZES",
    "SLIP_DEG",
    "SLIP_MM",
    "TASKS",
    "Sizes",
    "bootstrap_spearman",
    "partial_spearman",
    "run",
    "spearman",
    "steps",
]
