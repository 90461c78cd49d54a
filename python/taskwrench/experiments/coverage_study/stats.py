"""The statistics of the coverage study, on plain arrays (no simulator): the task's fitted force
budget, each grasp's numbers at the common scale s0, and the within- and across-grasp rank
correlations with seeded bootstrap intervals (Table 1's :func:`bootstrap_spearman` and
:func:`partial_spearman`).

Definitions (the report states them):

* **Fitted budget c (N).** If the metric is right, s_i* = c / g(w_i) for one factor c, the hand's
  effective force budget. Per task, c is fitted over every wrench of every grasp executed as
  planned whose breaking scale is bracketed (finite upper end), positive, with a finite positive
  gauge: least squares in log space, ``log c = mean(log s_i* + log g_i)`` (a geometric mean).
  The per-grasp c of :class:`~taskwrench.validation.coverage.GraspCoverage` is the same rule on
  one grasp.
* **The common scale s0.** Q(k0) counts the wrenches with g_i <= k0; under s* = c / g that is
  the wrenches with s_i* >= c / k0. So ``s0 = c_task / k0`` (one per task, the same for every
  grasp), and the measured coverage of a grasp is ``Q_sim(s0)`` = share of its wrenches with
  s_i* >= s0.
* **Predictions at s0**, on the same N wrenches: ``Q(k0)`` = share with g_i <= k0; the hand-aware
  ``q_hand(s0)`` = share with s0 g_hand(w_i) <= F (F the fingertip force, :func:`hand_gauges`:
  the hand holds s w iff s g_hand(w) <= F, with no fitted factor); epsilon of the grasp.
* **k_m.** Measured: min_i s_i*, the smallest breaking scale. Predicted: 1 / max_i g_i (the
  paper's Q_m = 1 / k_m, eq. 6, on the N wrenches) and F / max_i g_hand(w_i).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from scipy.stats import rankdata

from taskwrench.experiments.table1.stats import bootstrap_spearman, partial_spearman

__all__ = [
    "PREDICTORS",
    "across",
    "fit_budget",
    "grasp_numbers_at",
    "inverse_ranks",
    "within",
]

#: The across-grasp predictors of Q_sim(s0), in the order the report shows them.
PREDICTORS = ("q", "q_hand", "epsilon")


def inverse_ranks(g: Any) -> np.ndarray:
    """Ranks of 1 / g for gauges g >= 0 (inf allowed: 1 / inf ranks lowest, 1 / 0 highest):
    Spearman's rho is a function of ranks, so rho(s, 1 / g) = rho(s, inverse_ranks(g))."""
    return rankdata(-np.asarray(g, dtype=float))


def fit_budget(scales: Any, gauges: Any, upper: Any = None) -> float:
    """c (N) of s* = c / g, least squares in log space over the usable wrenches.

    Parameters
    ----------
    scales : (n,) float
        Breaking scales s_i* (NaN: not measured).
    gauges : (n,) float, N
        Predicted gauges g_i (inf: outside the GWS).
    upper : (n,) float, optional
        The brackets' upper ends; a wrench held at the largest scale tried (inf) is censored
        and left out.

    Returns
    -------
    float
        ``exp(mean(log s_i* + log g_i))`` over wrenches with s_i* > 0, finite g_i > 0 and a
        finite upper end; NaN when none.
    """
    s, g = np.asarray(scales, dtype=float), np.asarray(gauges, dtype=float)
    ok = np.isfinite(s) & (s > 0) & np.isfinite(g) & (g > 0)
    if upper is not None:
        ok &= np.isfinite(np.asarray(upper, dtype=float))
    if not ok.any():
        return math.nan
    return float(np.exp(np.mean(np.log(s[ok]) + np.log(g[ok]))))


def grasp_numbers_at(
    scales: Any,
    gauges: Any,
    hand_gauges: Any,
    *,
    k0: float,
    budget: float,
    fingertip_force: float,
) -> dict[str, Any]:
    """One grasp's across-grasp numbers at the task's common scale ``s0 = budget / k0``.

    Parameters
    ----------
    scales : (n,) float
        Measured s_i*.
    gauges, hand_gauges : (n,) float, N
        Predicted g(w_i) and g_hand(w_i) of the same wrenches.
    k0 : float, N
        The task's scale (eq. 10).
    budget : float, N
        The task's fitted c (:func:`fit_budget`).
    fingertip_force : float, N
        F of the hand prediction.

    Returns
    -------
    dict
        ``s0``; ``q_sim`` (share with s_i* >= s0), ``q`` (share with g_i <= k0), ``q_hand``
        (share with s0 g_hand_i <= F); ``min_scale`` (min s_i*), ``k_m`` (max g_i, N; None when
        infinite), ``k_m_hand`` (max g_hand_i, N; None when infinite), ``q_m`` = 1 / k_m and
        ``q_m_hand`` = F / k_m_hand (0 when k_m is infinite); ``hand_ratio`` (median of
        s_i* g_hand_i / F over finite positive g_hand: how far the hand LP's absolute scale is
        from the measured one, 1 = exact).
    """
    s = np.asarray(scales, dtype=float)
    g = np.asarray(gauges, dtype=float)
    gh = np.asarray(hand_gauges, dtype=float)
    s0 = float(budget) / float(k0)
    km, kh = float(np.max(g)), float(np.max(gh))
    ok = np.isfinite(gh) & (gh > 0) & np.isfinite(s)
    ratio = float(np.median(s[ok] * gh[ok] / fingertip_force)) if ok.any() else None
    return {
        "s0": s0,
        "q_sim": float(np.mean(s >= s0)),
        "q": float(np.mean(g <= k0)),
        "q_hand": float(np.mean(s0 * gh <= fingertip_force)),
        "min_scale": float(np.min(s)),
        "k_m": km if math.isfinite(km) else None,
        "k_m_hand": kh if math.isfinite(kh) else None,
        "q_m": 1.0 / km if km > 0 else math.inf,
        "q_m_hand": fingertip_force / kh if kh > 0 else math.inf,
        "hand_ratio": ratio,
    }


def _ci(values: np.ndarray, n: int, seed: int) -> list[float] | None:
    if values.size < 2:
        return None
    rng = np.random.default_rng(seed)
    means = [float(np.mean(values[rng.integers(0, values.size, values.size)])) for _ in range(n)]
    return [float(np.percentile(means, 2.5)), float(np.percentile(means, 97.5))]


def within(rhos: Any, n: int, seed: int) -> dict[str, Any]:
    """Summary of within-grasp rank correlations over grasps (NaN entries left out).

    Returns
    -------
    dict
        ``n`` grasps, ``mean`` with a percentile bootstrap 95 % ``ci`` (resampling grasps, ``n``
        resamples from ``seed``; None below 2 grasps), ``sd``, ``median``, ``min``, ``max``,
        ``share_at_least_0_85``; None values when no grasp has one.
    """
    r = np.asarray(rhos, dtype=float)
    r = r[np.isfinite(r)]
    if r.size == 0:
        return {
            "n": 0,
            "mean": None,
            "ci": None,
            "sd": None,
            "median": None,
            "min": None,
            "max": None,
            "share_at_least_0_85": None,
        }
    return {
        "n": int(r.size),
        "mean": float(np.mean(r)),
        "ci": _ci(r, n, seed),
        "sd": float(np.std(r, ddof=1)) if r.size > 1 else 0.0,
        "median": float(np.median(r)),
        "min": float(np.min(r)),
        "max": float(np.max(r)),
        "share_at_least_0_85": float(np.mean(r >= 0.85)),
    }


def _named(d: dict[str, Any], measured: str) -> dict[str, Any]:
    """Table 1's notes name its variables (the metric, the success rate): name ours."""
    note = d.get("note") or ""
    note = note.replace("the success rate", measured).replace("the metric", "the predictor")
    d["note"] = note.replace("success, Q or epsilon", f"{measured}, the predictor or epsilon")
    return d


def across(rows: list[dict[str, Any]], n: int, seed: int) -> dict[str, Any]:
    """Across-grasp rank correlations over the rows of :func:`grasp_numbers_at` (plus
    ``epsilon``), with bootstrap 95 % intervals (resampling grasps; ``n`` resamples, seeds
    ``seed`` + 0, 1, ...).

    Returns
    -------
    dict
        ``q_sim``: {``q``, ``q_hand``, ``epsilon``}: Spearman of Q_sim(s0) with each predictor;
        ``partial_q_given_epsilon`` and ``partial_q_hand_given_epsilon``: partial rank
        correlations of Q_sim with Q (q_hand) given epsilon; ``k_m``: {``q``, ``q_hand``,
        ``epsilon``}: Spearman of min s* with 1 / k_m, F / k_m_hand and epsilon. Each entry has
        ``rho``, ``ci``, ``n``, ``note`` (why undefined).
    """
    qs = [r["q_sim"] for r in rows]
    ms = [r["min_scale"] for r in rows]
    eps = [r["epsilon"] for r in rows]
    pred = {"q": [r["q"] for r in rows], "q_hand": [r["q_hand"] for r in rows], "epsilon": eps}
    # 1 / k_m as ranks of k_m reversed (k_m may be infinite).
    km_pred = {
        "q": inverse_ranks([math.inf if r["k_m"] is None else r["k_m"] for r in rows]),
        "q_hand": inverse_ranks(
            [math.inf if r["k_m_hand"] is None else r["k_m_hand"] for r in rows]
        ),
        "epsilon": eps,
    }
    out: dict[str, Any] = {"q_sim": {}, "k_m": {}}
    for j, name in enumerate(PREDICTORS):
        out["q_sim"][name] = _named(bootstrap_spearman(pred[name], qs, n, seed + j), "Q_sim")
        out["k_m"][name] = _named(bootstrap_spearman(km_pred[name], ms, n, seed + 10 + j), "min s*")
    out["partial_q_given_epsilon"] = _named(
        partial_spearman(qs, pred["q"], eps, n, seed + 20), "Q_sim"
    )
    out["partial_q_hand_given_epsilon"] = _named(
        partial_spearman(qs, pred["q_hand"], eps, n, seed + 21), "Q_sim"
    )
    return out
