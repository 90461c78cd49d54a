"""The statistics of Table 1: per-cell tallies, the overall rates with Fisher's exact test, and
the rank correlations of success with Q and epsilon (Spearman, bootstrap intervals, partial)."""

from __future__ import annotations

import math
from collections.abc import Sequence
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


def _row_pearson(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Pearson correlation of each row of ``a`` with the same row of ``b`` ((n, m) each)."""
    a = a - a.mean(axis=1, keepdims=True)
    b = b - b.mean(axis=1, keepdims=True)
    return (a * b).sum(axis=1) / np.sqrt((a * a).sum(axis=1) * (b * b).sum(axis=1))


def _resamples(size: int, n: int, seed: int) -> np.ndarray:
    """(n, size) bootstrap indices: the same draws as ``n`` calls of
    ``rng.integers(0, size, size)`` in turn."""
    return np.random.default_rng(seed).integers(0, size, (n, size))


def _varied(*rows: np.ndarray) -> np.ndarray:
    """Rows where every one of ``rows`` ((n, m) each) varies."""
    return np.logical_and.reduce([np.ptp(r, axis=1) > 0 for r in rows])


def bootstrap_spearman(x: Any, y: Any, n: int, seed: int) -> dict[str, Any]:
    """:func:`spearman` with a percentile bootstrap 95 % interval (resampling the grasps).

    Resamples where either variable is constant are skipped (rank correlation is undefined
    there); ``ci`` is None when fewer than half of them were usable. The resamples are ranked
    and correlated all at once (Spearman's rho is Pearson's on mid-ranks).
    """
    out = spearman(x, y)
    out["ci"] = None
    if out["rho"] is None:
        return out
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    i = _resamples(x.size, n, seed)
    xs, ys = x[i], y[i]
    keep = _varied(xs, ys)
    rhos = _row_pearson(stats.rankdata(xs[keep], axis=1), stats.rankdata(ys[keep], axis=1))
    if rhos.size >= n / 2:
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

    def many(i: np.ndarray) -> np.ndarray:
        """The partial rho of each resample (rows of ``i``); NaN where undefined."""
        ss, qq, ee = s[i], qv[i], ev[i]
        out = np.full(i.shape[0], np.nan)
        keep = _varied(ss, qq, ee)
        if not keep.any():
            return out
        rs, rq, re = (stats.rankdata(v[keep], axis=1) for v in (ss, qq, ee))
        r_sq, r_se, r_qe = _row_pearson(rs, rq), _row_pearson(rs, re), _row_pearson(rq, re)
        d = (1 - r_se**2) * (1 - r_qe**2)
        with np.errstate(divide="ignore", invalid="ignore"):
            p = np.where(d > 1e-12, (r_sq - r_se * r_qe) / np.sqrt(np.maximum(d, 1e-300)), np.nan)
        out[keep] = p
        return out

    rho = many(np.arange(s.size)[None, :])[0]
    if not np.isfinite(rho):
        return {
            "rho": None,
            "ci": None,
            "n": int(s.size),
            "note": "undefined: success, Q or epsilon is constant",
        }
    boots = many(_resamples(s.size, n, seed))
    boots = boots[np.isfinite(boots)]
    ci = (
        [float(np.percentile(boots, 2.5)), float(np.percentile(boots, 97.5))]
        if boots.size >= n / 2
        else None
    )
    return {"rho": float(rho), "ci": ci, "n": int(s.size), "note": ""}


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


def overall(
    tasks: dict[str, Any], sim: str, n: int, names: Sequence[str] = TASKS
) -> dict[str, Any]:
    """The two arms over the tasks ``names`` (default Table 1's) in one simulator (``n`` trials
    per cell): rates, successes, Fisher's exact p of coverage against epsilon, failures by
    phase."""
    cs = sum(tasks[t]["cells"][sim]["coverage"]["successes"] for t in names)
    es = sum(tasks[t]["cells"][sim]["epsilon"]["successes"] for t in names)
    total = n * len(names)
    fisher = stats.fisher_exact([[cs, total - cs], [es, total - es]]).pvalue
    failed = dict.fromkeys(_core.protocol.FAILURE_PHASES, 0)
    for t in names:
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
