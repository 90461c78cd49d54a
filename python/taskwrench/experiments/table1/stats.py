"""The statistics of Table 1: per-cell tallies, the overall rates with Fisher's exact test, and
the rank correlations of success with Q and epsilon (Spearman, bootstrap intervals, partial)."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from scipy import stats

from taskwrench import _core
from taskwrench.experiments.table1.config import TASKS

__all__ = [
    "bootstrap_spearman",
    "cell",
    "correlations",
    "failures",
    "overall",
    "partial_spearman",
    "spearman",
]


def spearman(x: Any, y: Any) -> dict[str, Any]:
    """Spearman's rank correlation, or the reason it is undefined.

    Returns
    -------
    dict
        ``rho`` and ``p`` (None when undefined), ``n``, and ``note`` explaining an undefined value
        (fewer than 3 grasps, or a constant variable: rank correlation needs variation in both).
    """
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    n = int(x.size)
    if n < 3:
        return {"rho": None, "p": None, "n": n, "note": f"undefined: only {n} grasps"}
    for name, v in (("the metric", x), ("the success rate", y)):
        if np.ptp(v) == 0:
            return {
                "rho": None,
                "p": None,
                "n": n,
                "note": f"undefined: {name} is the same ({v[0]:.3g}) for every grasp",
            }
    r = stats.spearmanr(x, y)
    return {"rho": float(r.statistic), "p": float(r.pvalue), "n": n, "note": ""}


def bootstrap_spearman(x: Any, y: Any, n: int, seed: int) -> dict[str, Any]:
    """:func:`spearman` with a percentile bootstrap 95 % interval (resampling the grasps).

    Resamples where either variable is constant are skipped (rank correlation is undefined
    there); ``ci`` is None when fewer than half of them were usable.
    """
    out = spearman(x, y)
    out["ci"] = None
    if out["rho"] is None:
        return out
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    rng = np.random.default_rng(seed)
    rhos = []
    for _ in range(n):
        i = rng.integers(0, x.size, x.size)
        if np.ptp(x[i]) == 0 or np.ptp(y[i]) == 0:
            continue
        rhos.append(stats.spearmanr(x[i], y[i]).statistic)
    if len(rhos) >= n / 2:
        out["ci"] = [float(np.percentile(rhos, 2.5)), float(np.percentile(rhos, 97.5))]
    return out


def _partial(r_sq: float, r_se: float, r_qe: float) -> float | None:
    d = (1 - r_se**2) * (1 - r_qe**2)
    return None if d <= 1e-12 else float((r_sq - r_se * r_qe) / math.sqrt(d))


def partial_spearman(success: Any, q: Any, eps: Any, n: int, seed: int) -> dict[str, Any]:
    """Partial rank correlation of success with Q given epsilon, with a bootstrap 95 % interval.

    The ranks' Pearson correlations r(s, q), r(s, e), r(q, e) give
    ``(r_sq - r_se r_qe) / sqrt((1 - r_se^2)(1 - r_qe^2))``: what Q says about success that
    epsilon does not. None (with a ``note``) when a variable is constant.
    """
    s, qv, ev = (np.asarray(v, dtype=float) for v in (success, q, eps))
    if s.size < 4:
        return {
            "rho": None,
            "ci": None,
            "n": int(s.size),
            "note": f"undefined: only {s.size} grasps",
        }

    def one(i: np.ndarray) -> float | None:
        if min(np.ptp(s[i]), np.ptp(qv[i]), np.ptp(ev[i])) == 0:
            return None
        r = np.corrcoef([stats.rankdata(s[i]), stats.rankdata(qv[i]), stats.rankdata(ev[i])])
        return _partial(r[0, 1], r[0, 2], r[1, 2])

    rho = one(np.arange(s.size))
    if rho is None:
        return {
            "rho": None,
            "ci": None,
            "n": int(s.size),
            "note": "undefined: success, Q or epsilon is constant",
        }
    rng = np.random.default_rng(seed)
    boots = [v for v in (one(rng.integers(0, s.size, s.size)) for _ in range(n)) if v is not None]
    ci = (
        [float(np.percentile(boots, 2.5)), float(np.percentile(boots, 97.5))]
        if len(boots) >= n / 2
        else None
    )
    return {"rho": rho, "ci": ci, "n": int(s.size), "note": ""}


def failures(trials: list[Any]) -> dict[str, int]:
    """Failed trials by phase (``_core.protocol.FAILURE_PHASES``: ``closing``, ``settle``,
    ``disturbance``) of a list of trial results."""
    out = dict.fromkeys(_core.protocol.FAILURE_PHASES, 0)
    for t in trials:
        if not t.success:
            out[t.failure] = out.get(t.failure, 0) + 1
    return out


def cell(gv: Any) -> dict[str, Any]:
    """One Table 1 cell (a grasp's trials in one simulator): rate, successes, failures by phase
    and the median of the trials' largest slip (mm)."""
    return {
        "success_rate": float(gv.success_rate),
        "successes": int(gv.successes),
        "failures": failures(gv.trials),
        "median_max_slip_mm": float(1000 * np.median([t.max_slip_distance for t in gv.trials])),
    }


def overall(tasks: dict[str, Any], sim: str, n: int) -> dict[str, Any]:
    """The two arms over every task in one simulator (``n`` trials per cell): rates, successes,
    Fisher's exact p of coverage against epsilon, failures by phase."""
    cs = sum(tasks[t]["cells"][sim]["coverage"]["successes"] for t in TASKS)
    es = sum(tasks[t]["cells"][sim]["epsilon"]["successes"] for t in TASKS)
    total = n * len(TASKS)
    fisher = stats.fisher_exact([[cs, total - cs], [es, total - es]]).pvalue
    failed = dict.fromkeys(_core.protocol.FAILURE_PHASES, 0)
    for t in TASKS:
        for arm in ("coverage", "epsilon"):
            for k, c in tasks[t]["cells"][sim][arm]["failures"].items():
                failed[k] = failed.get(k, 0) + c
    return {
        "coverage_rate": cs / total,
        "epsilon_rate": es / total,
        "coverage_successes": cs,
        "epsilon_successes": es,
        "trials_per_arm": total,
        "trials_per_grasp": n,
        "fisher_p": float(fisher) if math.isfinite(fisher) else None,
        "failures": failed,
    }


def correlations(rows: list[dict[str, Any]], sim: str, n: int, seed: int) -> dict[str, Any]:
    """Success against Q and epsilon over the correlation grasps that ran in ``sim``: both
    Spearman rhos and Q's partial rho given epsilon, ``n`` bootstrap resamples from ``seed``."""
    rows = [r for r in rows if sim in r["success_rate"]]
    rate = [r["success_rate"][sim] for r in rows]
    return {
        "q": bootstrap_spearman([r["q"] for r in rows], rate, n, seed),
        "epsilon": bootstrap_spearman([r["epsilon"] for r in rows], rate, n, seed + 1),
        "partial_q_given_epsilon": partial_spearman(
            rate, [r["q"] for r in rows], [r["epsilon"] for r in rows], n, seed + 2
        ),
    }
