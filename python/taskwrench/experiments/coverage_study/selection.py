"""Which grasps the coverage study measures: force-closure grasps spread over the search's range
of Q AND of epsilon, not only its top."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from scipy.stats import rankdata

__all__ = ["stratified"]


def _unit_ranks(v: np.ndarray) -> np.ndarray:
    """Ranks scaled to [0, 1] (ties at mid-rank; a single value at 0.5)."""
    if v.size == 1:
        return np.array([0.5])
    return (rankdata(v) - 1.0) / (v.size - 1.0)


def stratified(q: Any, eps: Any, n: int, bins: int | None = None) -> list[int]:
    """Indices of ``n`` grasps spread over the joint range of (Q, epsilon), deterministic.

    1. The extremes: the lowest and highest Q and the lowest and highest epsilon (ties broken by
       index), so both ranges are covered end to end.
    2. A ``bins x bins`` grid of quantile bins (the ranks of Q and of epsilon, each scaled to
       [0, 1]); from every occupied bin, in row-major order, the grasp nearest the bin's centre
       in rank space (Q and epsilon are correlated, so many bins are empty).
    3. Fill to ``n`` by farthest-point sampling in rank space: repeatedly the grasp farthest from
       every grasp chosen so far (ties: the lowest index).

    Parameters
    ----------
    q, eps : (m,) float
        Q(k0) and epsilon of the candidate grasps (finite).
    n : int >= 1
        Grasps wanted; all ``m`` (in index order) when ``m <= n``.
    bins : int >= 1, optional
        Quantile bins per axis (default ``floor(sqrt(n))``, so the grid has at most ``n`` cells).

    Returns
    -------
    list of int
        ``min(n, m)`` distinct indices into ``q``, sorted ascending.

    Raises
    ------
    ValueError
        ``q`` and ``eps`` of different shapes or not finite, ``n < 1``, ``bins < 1``.
    """
    qv, ev = np.asarray(q, dtype=float), np.asarray(eps, dtype=float)
    if qv.ndim != 1 or qv.shape != ev.shape:
        raise ValueError(
            f"q, eps: expected two (m,) arrays of one shape, got {qv.shape} and {ev.shape}"
        )
    if not (np.all(np.isfinite(qv)) and np.all(np.isfinite(ev))):
        raise ValueError("q, eps: expected finite values, got NaN or inf")
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 1:
        raise ValueError(f"n: expected an integer >= 1, got {n!r}")
    m = qv.size
    if m <= n:
        return list(range(m))
    b = max(1, math.isqrt(int(n))) if bins is None else bins
    if isinstance(b, bool) or not isinstance(b, (int, np.integer)) or b < 1:
        raise ValueError(f"bins: expected an integer >= 1, got {bins!r}")
    pts = np.column_stack([_unit_ranks(qv), _unit_ranks(ev)])
    idx = np.arange(m)
    chosen: list[int] = []

    def take(i: int) -> None:
        if i not in chosen and len(chosen) < n:
            chosen.append(int(i))

    # lexsort: last key is primary; ties broken by index.
    for key in (qv, ev):
        take(int(np.lexsort((idx, key))[0]))
        take(int(np.lexsort((idx, -key))[0]))
    cell = np.minimum((pts * b).astype(int), b - 1)
    for r in range(b):
        for c in range(b):
            inside = np.flatnonzero((cell[:, 0] == r) & (cell[:, 1] == c))
            if inside.size == 0:
                continue
            centre = (np.array([r, c]) + 0.5) / b
            d = np.linalg.norm(pts[inside] - centre, axis=1)
            take(int(inside[np.lexsort((inside, d))[0]]))
    dist = np.min(np.linalg.norm(pts[:, None, :] - pts[chosen][None, :, :], axis=2), axis=1)
    while len(chosen) < n:
        dist[chosen] = -1.0
        i = int(np.flatnonzero(dist == dist.max())[0])
        take(i)
        dist = np.minimum(dist, np.linalg.norm(pts - pts[i], axis=1))
    return sorted(chosen)
