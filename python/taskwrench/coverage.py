"""Task coverage over many grasps: the Python front of the native batch evaluator."""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from typing import Any

import numpy as np

from taskwrench import _core

__all__ = ["evaluate_grasps", "format_report", "grasp_report", "q_k_curve"]


def _as_contacts(item: Any, index: int) -> _core.Contacts:
    if isinstance(item, _core.Contacts):
        return item
    if isinstance(item, (tuple, list)) and len(item) in (2, 3):
        try:
            return _core.Contacts(*item)
        except ValueError as error:
            raise ValueError(f"contact_sets[{index}]: {error}") from None
    raise ValueError(
        f"contact_sets[{index}]: expected a Contacts or a (points, normals[, friction]) tuple, "
        f"got {type(item).__name__}"
    )


def evaluate_grasps(
    contact_sets: Iterable[Any],
    disturbances: Any,
    k: float | Sequence[float],
    threads: int | None = None,
    *,
    progress: bool = False,
    center: Sequence[float] = (0.0, 0.0, 0.0),
    torque_scale: float | None = None,
    cone_edges: int = 8,
    norm: str = "L1",
    max_minkowski_points: int = 200_000,
) -> dict[str, Any]:
    """Evaluate many grasps against one task, over a pool of native threads.

    Each contact set gets its own UGWS (Qhull) and the gauge of every disturbance; the GIL is
    released throughout, and results do not depend on the thread count.

    Parameters
    ----------
    contact_sets : iterable of Contacts or (points, normals[, friction]) tuples
        One entry per grasp (G in all).
    disturbances : (L, 6) float or Disturbances
        Task disturbance wrenches, N and N*m about ``center``.
    k : float or sequence of float
        Contact-force scale(s) > 0 at which Q is reported (e.g. ``select_k``, eq. 10).
    threads : int, optional
        Worker threads; default all cores.
    progress : bool, default False
        Show a tqdm progress bar. Ctrl-C stops the workers and raises KeyboardInterrupt.
    center, torque_scale, cone_edges, norm, max_minkowski_points
        As for :class:`GraspWrenchSpace`. When ``torque_scale`` is None, ONE torque scale is used
        for the whole batch (the largest center-to-contact distance over all sets), so that
        epsilon and volume compare across grasps; Q and k_m do not depend on it.

    Returns
    -------
    dict
        ``Q`` : (G,) float, or (G, len(k)) when k is a sequence — task coverage (eq. 9);
        ``epsilon``, ``volume``, ``k_m`` : (G,) float; ``force_closure`` : (G,) bool;
        ``rank``, ``facets`` : (G,) int; ``torque_scale`` : float (rho used, metres);
        ``k`` : the scales; ``threads`` : workers used.
    """
    sets = [_as_contacts(item, i) for i, item in enumerate(contact_sets)]
    if not sets:
        raise ValueError("contact_sets: expected at least one contact set, got 0")
    scalar_k = np.ndim(k) == 0
    ks = np.atleast_1d(np.asarray(k, dtype=float))
    if ks.ndim != 1 or ks.size == 0:
        raise ValueError(f"k: expected a scalar or a non-empty 1-D sequence, got shape {ks.shape}")
    if threads is None:
        threads = 0
    elif not isinstance(threads, (int, np.integer)) or threads < 1:
        raise ValueError(f"threads: expected an integer >= 1 or None, got {threads!r}")

    bar = None
    on_progress = None
    if progress:
        from tqdm.auto import tqdm

        bar = tqdm(total=len(sets), desc="evaluate_grasps", unit="grasp")

        def on_progress(done: int) -> None:
            bar.update(done - bar.n)

    try:
        out = _core._evaluate_grasps(
            sets,
            disturbances,
            ks,
            int(threads),
            center=center,
            torque_scale=torque_scale,
            cone_edges=cone_edges,
            norm=norm,
            max_minkowski_points=max_minkowski_points,
            on_progress=on_progress,
        )
    finally:
        if bar is not None:
            bar.close()
    if scalar_k:
        out["Q"] = out["Q"][:, 0]
    out["k"] = float(ks[0]) if scalar_k else ks
    return out


def q_k_curve(
    gws: _core.GraspWrenchSpace,
    disturbances: Any,
    ks: Sequence[float] | None = None,
    *,
    weights: Any = None,
    points: int = 100,
) -> tuple[np.ndarray, np.ndarray]:
    """The Q-k curve of one grasp (paper Fig. 7, 10(f)) on a sensible grid.

    Parameters
    ----------
    gws : GraspWrenchSpace
    disturbances : (L, 6) float or Disturbances
    ks : (K,) float, optional
        Scales > 0. Default: ``points`` values from k_m / points to k_m (or, when some
        disturbance is never covered, to twice the largest finite gauge).
    weights : (L,) float, optional

    Returns
    -------
    ks : (K,) float, N
    q : (K,) float in [0, 1]
    """
    if ks is None:
        gamma = gws.gauge(disturbances)
        finite = gamma[np.isfinite(gamma)]
        top = finite.max() if finite.size else 1.0
        if finite.size < gamma.size:
            top *= 2.0
        top = top if top > 0 else 1.0
        ks = np.linspace(top / points, top, points)
    ks = np.asarray(ks, dtype=float)
    return ks, gws.coverage_curve(disturbances, ks, weights=weights)


def grasp_report(
    gws: _core.GraspWrenchSpace,
    disturbances: Any,
    k: float,
    curve_points: int = 10,
) -> dict[str, Any]:
    """Every metric of one grasp against one task, as plain Python values (JSON-ready).

    Returns
    -------
    dict
        contacts, rank, force_closure, epsilon, volume, facets, torque_scale (m), k (N),
        Q (at k), k_m (None when some disturbance is never covered), Q_m = 1 / k_m, and
        ``curve``: {"k": [...], "Q": [...]} on ``curve_points`` scales up to max(k, k_m).
    """
    gamma = gws.gauge(disturbances)
    k_m = float(gamma.max())
    finite = gamma[np.isfinite(gamma)]
    top = max(k, float(finite.max()) if finite.size else k)
    ks = np.linspace(top / curve_points, top, curve_points)
    return {
        "contacts": len(gws.contacts),
        "rank": gws.rank,
        "force_closure": bool(gws.force_closure),
        "epsilon": float(gws.epsilon),
        "volume": float(gws.volume),
        "facets": int(len(gws.facet_offsets)),
        "torque_scale": float(gws.torque_scale),
        "k": float(k),
        "Q": float(gws.coverage(disturbances, k)),
        "k_m": k_m if np.isfinite(k_m) else None,
        "Q_m": 1.0 / k_m if np.isfinite(k_m) and k_m > 0 else 0.0,
        "curve": {"k": ks.tolist(), "Q": gws.coverage_curve(disturbances, ks).tolist()},
    }


def format_report(report: dict[str, Any], title: str = "grasp") -> str:
    """A short text table of :func:`grasp_report`'s output."""
    k_m = report["k_m"]
    lines = [
        f"{title}",
        f"  contacts       {report['contacts']}",
        f"  rank           {report['rank']}",
        f"  force closure  {'yes' if report['force_closure'] else 'no'}",
        f"  epsilon        {report['epsilon']:.6g}",
        f"  volume         {report['volume']:.6g}",
        f"  facets         {report['facets']}",
        f"  torque scale   {report['torque_scale']:.6g} m",
        f"  k              {report['k']:.6g} N",
        f"  Q(k)           {report['Q']:.4f}",
        f"  k_m            {'inf (some disturbance is never covered)' if k_m is None else f'{k_m:.6g} N'}",
        "  Q-k curve:  " + "  ".join(f"{k:6.3g}" for k in report["curve"]["k"]),
        "              " + "  ".join(f"{q:6.3f}" for q in report["curve"]["Q"]),
    ]
    return "\n".join(lines)
