"""What the coverage study runs: the tasks, the sizes, and the protocol parameters changed after
seeing results (none)."""

from __future__ import annotations

from dataclasses import asdict, dataclass, replace
from typing import Any

from taskwrench.experiments.common import FULL, QUICK, Settings

__all__ = ["CHANGED_AFTER_RESULTS", "SEARCH", "SIZES", "TASKS", "Sizes"]

#: The three Table 1 tasks plus pencil writing and hammer striking (``taskwrench.demos.TASKS``).
TASKS = ("mouse_sliding", "plug_insertion", "bulb_screwing", "pencil_writing", "hammer_striking")

#: Protocol parameters changed after seeing results, each ``{"parameter", "from", "to", "why"}``.
#: The study runs the coverage protocol's native defaults (``_core.CoverageRequest``,
#: ``_core.ExecutionRequest``); nothing was changed after seeing its numbers.
CHANGED_AFTER_RESULTS: tuple[dict[str, str], ...] = ()


#: The search the study's grasps come from: the experiments' grid (``common.QUICK`` / ``FULL``)
#: with pitches every 5 degrees and a 5-value preshape grid, on a seeded subset of 600 (quick) or
#: 6,000 (full) candidates. Table 1's search (3,000 candidates, 5 pitches, 3-value preshapes)
#: leaves the plug with 6 force-closure grasps and the bulb with 16, short of the 30 the study
#: needs; this one gives 58 and 46 (mouse 66). Table 1 again uses Table 1's own search.
SEARCH: dict[bool, Settings] = {
    quick: replace(
        base,
        pitches_deg=tuple(float(p) for p in range(-30, 31, 5)),
        n_free=5,
        n_thumb=5,
        n_synergy=5,
        max_candidates=600 if quick else 6000,
    )
    for quick, base in ((True, QUICK), (False, FULL))
}


@dataclass(frozen=True)
class Sizes:
    """How much the coverage study measures.

    Attributes
    ----------
    tasks : tuple of str
        The tasks, in order.
    grasps : int
        Force-closure grasps per task measured in MuJoCo, stratified over Q and epsilon.
    bullet_grasps : int
        Of those, how many (again stratified) are measured in Bullet too: Bullet's holds are
        several times slower than MuJoCo's.
    wrenches : int
        Task wrenches N per grasp (stratified draw from the held-out demonstration).
    table1_trials : int
        Trials per Table 1 cell, for both hands and both simulators.
    convergence_grasps, convergence_wrenches : int
        The convergence check (first task): grasps and wrenches re-measured with the internal
        step halved and the hold time doubled (0: no check).
    bootstrap : int
        Bootstrap resamples of the grasps for every interval.
    """

    tasks: tuple[str, ...]
    grasps: int
    bullet_grasps: int
    wrenches: int
    table1_trials: int
    convergence_grasps: int
    convergence_wrenches: int
    bootstrap: int

    def to_dict(self) -> dict[str, Any]:
        return asdict(self)


SIZES = {
    True: Sizes(TASKS[:3], 6, 1, 8, 3, 0, 0, 200),
    False: Sizes(TASKS, 30, 4, 12, 20, 3, 8, 2000),
}
