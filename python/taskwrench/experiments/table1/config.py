"""What Table 1 runs: the tasks, the paper's rates beside it, the slip thresholds and the sizes."""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from typing import Any

from taskwrench import _core

__all__ = [
    "PAPER",
    "PAPER_OVERALL",
    "ROBUST_SAMPLES",
    "SIZES",
    "SLIP_DEG",
    "SLIP_MM",
    "TASKS",
    "Sizes",
]

TASKS = ("mouse_sliding", "plug_insertion", "bulb_screwing")
# The paper's Table 1 (real Barrett, 10 trials each): success of coverage / epsilon planning.
PAPER = {"mouse_sliding": (0.6, 0.4), "plug_insertion": (0.8, 0.7), "bulb_screwing": (0.7, 0.2)}
PAPER_OVERALL = (0.7, 0.433)
# The slip thresholds of success: the native execution defaults (10 mm, 10 degrees), in the units
# that `validate` takes and the JSON records.
SLIP_MM = 1000.0 * _core.ExecutionRequest().slip_distance
SLIP_DEG = math.degrees(_core.ExecutionRequest().slip_angle)
#: Table 1 with robust ranking: each arm is the best grasp by the robust score of its own metric
#: (robust_q against robust_epsilon), re-closed on this many object-pose perturbations (the
#: robust-ranking issue's ``--robust 8``; the perturbation scales are the native defaults).
ROBUST_SAMPLES = 8


@dataclass(frozen=True)
class Sizes:
    """How much Table 1 executes (beside the search sizes of :class:`common.Settings`).

    Attributes
    ----------
    trials : int
        Trials per Table 1 cell (grasp x simulator).
    consistency_grasps, consistency_trials : int
        Top force-closure grasps (by Q) per task and trials each for the settle figure.
    correlation_grasps, correlation_trials : int
        Grasps per task spread over the range of Q, and trials each, for the correlation study.
    correlation_sequence : int
        Samples of the held-out demonstration the correlation trials apply (the first ones).
    bullet_correlation_grasps : int
        Of those grasps, how many (evenly spread in Q) also run in Bullet: Bullet's trials are
        about ten times slower than MuJoCo's, and the full run must stay within 20 minutes.
    bootstrap : int
        Bootstrap resamples of the grasps for the confidence intervals.
    """

    trials: int
    consistency_grasps: int
    consistency_trials: int
    correlation_grasps: int
    correlation_trials: int
    correlation_sequence: int
    bullet_correlation_grasps: int
    bootstrap: int

    def to_dict(self) -> dict[str, Any]:
        return asdict(self)


SIZES = {
    True: Sizes(3, 5, 1, 8, 1, 30, 4, 200),
    False: Sizes(20, 5, 5, 60, 5, 100, 10, 2000),
}
