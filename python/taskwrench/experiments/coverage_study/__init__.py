"""The coverage study (issue 23, sec. 2): does Q(k) predict, wrench by wrench and grasp by grasp,
what a force-limited hand resists in simulation?

For mouse sliding, plug insertion, bulb screwing, pencil writing and hammer striking the Barrett
is planned on the task's planning demonstrations (Table 1's split); force-closure grasps spread
over the search's range of Q and of epsilon (a 2-D grid of quantile bins, then farthest-point
fill) are measured with the coverage protocol (:func:`taskwrench.validation.measure_coverage`)
on N wrenches drawn from the held-out demonstration: MuJoCo for every grasp, Bullet for a
stratified subset. Beside the paper's gauge g(w) stands the hand-aware one, g_hand(w)
(:func:`taskwrench.planning.hand_coverage.hand_gauges`). Per task and pooled, with seeded
bootstrap 95 % intervals: the within-grasp rank correlation of s* with 1/g, and across grasps the
rank correlation of measured Q_sim(s0) with Q(k0), q_hand and epsilon at the task's common scale
s0 = c / k0 (c the task's fitted force budget), the partial correlation given epsilon, and the
smallest breaking scale against k_m. Table 1 runs again with the force-limited hand. The
interpretation is generated from the numbers.

One module per concept: :mod:`.config` (tasks, sizes, parameters changed after results),
:mod:`.selection` (the stratified grasps), :mod:`.stats`, :mod:`.interpretation`,
:mod:`.tables`, :mod:`.plots` and :mod:`.experiment` (the run).
"""

from __future__ import annotations

from taskwrench.experiments.coverage_study.config import (
    CHANGED_AFTER_RESULTS,
    SIZES,
    TASKS,
    Sizes,
)
from taskwrench.experiments.coverage_study.experiment import convergence, run, steps
from taskwrench.experiments.coverage_study.interpretation import (
    best_predictor,
    goal_met,
    interpretation,
    verdict,
)
from taskwrench.experiments.coverage_study.selection import stratified
from taskwrench.experiments.coverage_study.stats import (
    across,
    fit_budget,
    grasp_numbers_at,
    within,
)

__all__ = [
    "CHANGED_AFTER_RESULTS",
    "SIZES",
    "TASKS",
    "Sizes",
    "across",
    "best_predictor",
    "convergence",
    "fit_budget",
    "goal_met",
    "grasp_numbers_at",
    "interpretation",
    "run",
    "steps",
    "stratified",
    "verdict",
    "within",
]
