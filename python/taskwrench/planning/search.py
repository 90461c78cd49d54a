"""The search (paper section 2.6): exhaustive over the thumb-constrained candidate grid, or a
seeded differential-evolution optimiser over the same parameters. Both run the native planner
over threads with the GIL released and return a :class:`PlanResult`."""

from __future__ import annotations

import math
import time
import warnings
from collections.abc import Callable, Sequence
from dataclasses import replace
from typing import Any

import numpy as np

from taskwrench import _core
from taskwrench.planning.models import default_preshapes, hand_files
from taskwrench.planning.request import PlanRequest
from taskwrench.planning.result import GraspResult, PlanResult
from taskwrench.planning.task_frame import REFERENCE_TOLERANCE, resolve_task

__all__ = ["REFERENCE_TOLERANCE", "optimize", "plan", "rank_order", "rerank", "resolve_task"]


def _native_request(hand: _core.HandModel, request: PlanRequest) -> _core.PlanRequest:
    """The native request, with the hand's default preshapes when the request has none: the
    planner's own default (``_core.resolve_preshapes`` does the same with the request's seed),
    filled in here so that the result records them and the count warning reaches the caller."""
    native = request.native()
    if native.preshapes is None:
        native.preshapes = default_preshapes(hand, seed=native.seed)
    return native


def rank_order(objective: str) -> Callable[[Any], tuple]:
    """Sort key (ascending = best first) of the native planner's ranking: ``_core.rank_key``
    (larger is better), then the lower candidate index, so the ranking never depends on the
    thread count. Works on native and Python grasp results alike (``q``, ``k_m``, ``epsilon``,
    ``volume``, ``candidate_index``, and for the robust objectives ``robust_q``,
    ``robust_q_p10``, ``robust_fc``, ``robust_epsilon``: None, a grasp not re-closed, counts as
    0 as natively)."""

    def key(g: Any) -> tuple:
        native = _core.rank_key(objective, g.q, g.k_m, g.epsilon, g.volume, *_robust_scores(g))
        return (*(-v for v in native), g.candidate_index)

    return key


def _summed(counts: Any) -> dict[str, int]:
    """Counts per key, summed over dicts."""
    out: dict[str, int] = {}
    for c in counts:
        for key, value in c.items():
            out[key] = out.get(key, 0) + int(value)
    return out


def _robust_scores(g: Any) -> tuple[float, float, float, float]:
    """(robust_q, robust_q_p10, robust_fc, robust_epsilon) of a native or Python grasp, 0 where
    unset (``_core.rank_key``'s order)."""
    return tuple(float(getattr(g, name) or 0.0) for name in _ROBUST_FIELDS)  # type: ignore[return-value]


_ROBUST_FIELDS = ("robust_q", "robust_q_p10", "robust_fc", "robust_epsilon")


def rerank(result: PlanResult, objective: str, top: int | None = None) -> PlanResult:
    """The same grasps ranked by another objective (every grasp carries every metric).

    Only the grasps the result kept are ranked, so plan with ``top=0`` to rank the whole search
    both ways from one run (as the demo compares coverage- and epsilon-optimal grasps). The
    ranking is the native planner's (:func:`rank_order`).

    Parameters
    ----------
    result : PlanResult
    objective : {"coverage", "epsilon", "volume", "km"}
    top : int, optional
        Grasps kept (default: all).
    """
    request = PlanRequest.from_dict({**result.request, "objective": objective, "top": top or 0})
    ranked = sorted(result.grasps, key=rank_order(objective))
    if top:
        ranked = ranked[:top]
    grasps = [
        replace(
            g,
            position=i + 1,
            score=float(
                _core.objective_score(
                    objective, g.q, g.k_m, g.epsilon, g.volume, *_robust_scores(g)
                )
            ),
        )
        for i, g in enumerate(ranked)
    ]
    doc = request.to_dict()
    doc["preshapes"] = result.request.get("preshapes")
    # The lists of the other searched objectives stay; the old ranking becomes one of them.
    tops = {o: gs for o, gs in result.tops.items() if o != objective}
    if result.tops:
        tops[result.objective] = result.grasps
    return replace(result, grasps=grasps, objective=objective, request=doc, tops=tops)


def _grasp(
    native: Any,
    position: int,
    hand: _core.HandModel,
    obj: _core.PlanningObject,
    preshapes: np.ndarray,
    k: float,
    ks: np.ndarray,
    rho: float,
    seed: int,
    friction: float,
    candidate: Any = None,
) -> GraspResult:
    # For the optimiser, `candidate` carries the preshape's index over all generations, which
    # also serves as the candidate's index over the whole run.
    cand = native.candidate if candidate is None else candidate
    index = int(native.candidate_index) if candidate is None else int(cand.preshape)
    c = native.contacts
    links = np.array(native.contact_links, dtype=int)

    def ro(a: Any) -> np.ndarray:
        arr = np.array(a, dtype=float)
        arr.setflags(write=False)
        return arr

    links.setflags(write=False)
    robust = int(native.robust_samples) > 0
    return GraspResult(
        position=position,
        candidate_index=index,
        thumb_vertex=int(cand.vertex),
        thumb_site=ro(obj.mesh.vertices[int(cand.vertex)]),
        thumb_direction=ro(cand.direction),
        pitch=float(cand.pitch),
        preshape=ro(preshapes[int(cand.preshape)]),
        wrist=ro(native.wrist),
        dofs=ro(native.dofs),
        joints=ro(native.joints),
        contact_points=ro(c.points).reshape(-1, 3),
        contact_normals=ro(c.normals).reshape(-1, 3),
        contact_links=links,
        contact_link_names=tuple(hand.link_names[i] for i in links),
        contact_depths=ro(native.contact_depths),
        friction=float(friction),
        q=float(native.q),
        epsilon=float(native.epsilon),
        volume=float(native.volume),
        k_m=float(native.k_m),
        force_closure=bool(native.force_closure),
        gws_rank=int(native.rank),
        score=float(native.score),
        curve_ks=ro(ks),
        curve_q=ro(native.coverage),
        rho=float(rho),
        k=float(k),
        center=ro(obj.center),
        seed=int(seed),
        hand=hand.name,
        object=obj.mesh.source,
        contact_margin=float(native.contact_margin),
        robust_q=float(native.robust_q) if robust else None,
        robust_q_p10=float(native.robust_q_p10) if robust else None,
        robust_fc=float(native.robust_fc) if robust else None,
        robust_epsilon=float(native.robust_epsilon) if robust else None,
        robust_samples=int(native.robust_samples),
    )


class _Bar:
    """A tqdm bar driven by the native on_progress(done, total) callback: created once the
    search knows its total, shown after 1 s only."""

    def __init__(self, desc: str) -> None:
        self.desc = desc
        self.bar = None

    def __call__(self, done: int, total: int) -> None:
        if self.bar is None and total > 0:
            from tqdm.auto import tqdm

            self.bar = tqdm(total=int(total), desc=self.desc, unit="grasp", delay=1.0, leave=False)
        if self.bar is not None:
            self.bar.update(max(0, int(done) - self.bar.n))

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()


def plan(
    hand: _core.HandModel,
    obj: _core.PlanningObject,
    task: Any,
    request: PlanRequest | None = None,
) -> PlanResult:
    """Exhaustive thumb-constrained search for the best grasps of a task (paper 2.6).

    Candidates put the thumb on every painted site (thinned to ``request.site_spacing``), along
    every direction its region allows, at every pitch and preshape; the wrist follows from the
    thumb's forward kinematics, the other fingers close until contact (auto-grasp), and each
    grasp is scored by task coverage Q at k (eq. 9), epsilon, volume and k_m (eq. 6).

    Parameters
    ----------
    hand : HandModel
        From :func:`load_hand`.
    obj : PlanningObject
        From :func:`load_object`.
    task : TaskWrenchCluster, TWC path, Disturbances or (L, 6) float
        Disturbances (N, N*m) in the object frame about ``obj.center`` (see :func:`resolve_task`).
    request : PlanRequest, optional
        Default ``PlanRequest()``.

    Returns
    -------
    PlanResult
        The ranked grasps (best first) and the search's counts and timing.

    Warns
    -----
    UserWarning
        When interrupted (Ctrl-C): the result then holds the best grasps of the candidates
        evaluated so far and ``cancelled`` is True.

    Raises
    ------
    ValueError
        Bad task (frame, reference point, shape), k0 = 0 without an explicit k, a grasp type
        the hand's sidecar does not define, preshapes of the wrong width.
    """
    request = PlanRequest() if request is None else request
    if not isinstance(request, PlanRequest):
        raise ValueError(f"request: expected a PlanRequest, got {type(request).__name__}")
    dist, _ = resolve_task(task, obj)
    native = _native_request(hand, request)
    preshapes = np.asarray(native.preshapes, dtype=float)
    start = time.perf_counter()
    bar = _Bar("planning")
    try:
        raw = _core._plan(hand, obj, dist, native, on_progress=bar if request.progress else None)
    finally:
        bar.close()
    wall = time.perf_counter() - start
    return _finish(
        [raw],
        hand,
        obj,
        request,
        preshapes,
        float(raw.k),
        np.array(raw.ks, dtype=float),
        wall,
        len(dist),
        "exhaustive",
        candidates=raw.candidates,
    )


def _finish(
    raws: Sequence[Any],
    hand: _core.HandModel,
    obj: _core.PlanningObject,
    request: PlanRequest,
    preshapes: np.ndarray,
    k: float,
    ks: np.ndarray,
    wall: float,
    n_dist: int,
    method: str,
    candidates: int,
    candidate_lists: Sequence[Sequence[Any]] | None = None,
) -> PlanResult:
    rho = float(raws[0].torque_scale) if raws else float(obj.torque_scale)

    def ranked(objective: str, which: int) -> list[GraspResult]:
        # The best of every run's list `which` (0: the request's objective, the native order).
        pool: list[tuple[Any, Any, int]] = []
        for j, raw in enumerate(raws):
            for g in raw.tops[which] if raw.tops else raw.grasps:
                cand = None if candidate_lists is None else candidate_lists[j][g.candidate_index]
                pool.append((g, cand, j))
        key = rank_order(objective)
        pool.sort(key=lambda item: (key(item[0]), item[2]))
        if method != "exhaustive":
            # The optimiser revisits points: keep the first of identical grasps.
            seen, unique = set(), []
            for item in pool:
                g = item[0]
                sig = (np.round(np.asarray(g.wrist), 9).tobytes(), np.round(g.dofs, 9).tobytes())
                if sig not in seen:
                    seen.add(sig)
                    unique.append(item)
            pool = unique
        if request.top > 0:
            pool = pool[: request.top]
        return [
            _grasp(g, i + 1, hand, obj, preshapes, k, ks, rho, request.seed, request.friction, cand)
            for i, (g, cand, _) in enumerate(pool)
        ]

    grasps = ranked(request.objective, 0)
    objectives = list(raws[0].objectives) if raws else [request.objective]
    tops = {o: ranked(o, i) for i, o in enumerate(objectives) if i > 0}
    rejected: dict[str, int] = {}
    for raw in raws:
        for reason, count in raw.rejected.items():
            rejected[reason] = rejected.get(reason, 0) + int(count)
    cancelled = any(raw.cancelled for raw in raws)
    evaluated = sum(int(r.evaluated) for r in raws)
    if cancelled:
        warnings.warn(
            f"planning interrupted: returning the best of {evaluated} of {candidates} candidates",
            stacklevel=3,
        )
    req = request.to_dict()
    req["preshapes"] = preshapes.tolist()
    return PlanResult(
        grasps=grasps,
        candidates=int(candidates),
        evaluated=evaluated,
        valid=sum(int(r.valid) for r in raws),
        rejected=rejected,
        contact_seconds=sum(float(r.contact_seconds) for r in raws),
        hull_seconds=sum(float(r.hull_seconds) for r in raws),
        coverage_seconds=sum(float(r.coverage_seconds) for r in raws),
        screened=sum(int(r.screened) for r in raws),
        screen_seconds=sum(float(r.screen_seconds) for r in raws),
        wall_seconds=float(wall),
        threads=int(raws[0].threads) if raws else 1,
        cancelled=cancelled,
        rho=rho,
        k=float(k),
        ks=np.array(ks, dtype=float),
        seed=int(request.seed),
        objective=request.objective,
        method=method,
        hand=hand.name,
        object=obj.mesh.source,
        center=np.array(obj.center, dtype=float),
        n_disturbances=int(n_dist),
        request=req,
        tops=tops,
        hand_files=hand_files(hand),
        robust_grasps=sum(int(r.robust_grasps) for r in raws),
        robust_seconds=sum(float(r.robust_seconds) for r in raws),
        robust_rejected=_summed(dict(r.robust_rejected) for r in raws),
    )


def _site_directions(
    obj: _core.PlanningObject, base: _core.PlanRequest, preshape: np.ndarray
) -> list[tuple[int, list]]:
    """Thumb sites (thinned as the exhaustive grid thins them), each with its allowed directions,
    ordered along the object's principal axis so that neighbouring indices are neighbours."""
    req = _core.PlanRequest(base)
    req.preshapes = preshape[None, :]
    req.pitches = [0.0]
    req.max_candidates = 0
    by_site: dict[int, list] = {}
    for c in _core._enumerate_candidates(obj, req):
        by_site.setdefault(int(c.vertex), []).append(np.asarray(c.direction, dtype=float))
    if not by_site:
        raise ValueError("object: no thumb site to search (no painted vertex)")
    verts = np.asarray(obj.mesh.vertices)
    centred = verts - verts.mean(axis=0)
    axis = np.linalg.svd(centred, full_matrices=False)[2][0]
    order = sorted(by_site, key=lambda v: (float(verts[v] @ axis), v))
    return [(v, by_site[v]) for v in order]


def optimize(
    hand: _core.HandModel,
    obj: _core.PlanningObject,
    task: Any,
    request: PlanRequest | None = None,
    iterations: int = 20,
    population: int = 32,
    seed: int | None = None,
) -> PlanResult:
    """Seeded differential evolution over the same space as :func:`plan`, continuous where it can.

    Parameters: the thumb site (integer index into the thinned sites, ordered along the object's
    principal axis), the direction slot (integer; taken modulo the site's allowed directions),
    the pitch (continuous over ``[min, max]`` of ``request.pitches``) and the preshape: the first
    two synergy coefficients for a hand with synergies, else the free DOFs over their ranges and
    the thumb DOFs over 0.2 to 0.55 of their ranges, the other DOFs at the grid's starting
    posture (the box of :func:`default_preshapes`, ``_core.preshape_box``). Every
    generation is one threaded native call (``vectorized=True``). The cost is -score (k_m for
    "km"), an invalid candidate costs more than any valid one, and for "coverage" ties are broken
    by a small k_m term, as :func:`plan` breaks them.

    Parameters
    ----------
    hand, obj, task, request
        As for :func:`plan` (``request.preshapes``, ``max_candidates`` are not used).
    iterations : int >= 1, default 20
        Generations (scipy's ``maxiter``).
    population : int >= 5, default 32
        Individuals per generation (the population is this many, not scipy's multiplier).
    seed : int, optional
        Seed of the optimiser; default ``request.seed`` (recorded in the result).

    Returns
    -------
    PlanResult
        ``method = "differential_evolution"``; ``candidates`` and ``evaluated`` count every
        candidate evaluated over all generations.
    """
    from scipy.optimize import differential_evolution

    request = PlanRequest() if request is None else request
    if request.robust_samples > 0:
        raise ValueError(
            "request: robust ranking (robust_samples > 0) re-closes the kept grasps of an "
            f"exhaustive search; use plan() for it, got robust_samples={request.robust_samples}"
        )
    if seed is not None:
        request = request.replace(seed=seed)
    for name, value, low in (("iterations", iterations, 1), ("population", population, 5)):
        if int(value) != value or value < low:
            raise ValueError(f"{name}: expected an integer >= {low}, got {value!r}")
    dist, _ = resolve_task(task, obj)
    base = _native_request(hand, request)
    k, ks = _core.plan_scales(base, dist)
    ks = np.array(ks, dtype=float)
    # Every generation uses these scales: no top cut, no screening (every grasp's score feeds
    # the optimiser).
    base.k, base.ks, base.top = k, list(ks), 0
    basis = np.asarray(hand.synergy_basis)
    if basis.shape[0] > 0:
        dims = min(2, basis.shape[0])
        pre_bounds = [(-1.0, 1.0)] * dims

        def posture(p: np.ndarray) -> np.ndarray:
            return np.asarray(hand.synergy_posture(p))
    else:
        # The box the default preshapes span (free DOFs over their ranges, thumb DOFs over
        # THUMB_FRACTIONS of theirs) and the posture the other DOFs keep: the native rule's.
        box = _core.preshape_box(hand)
        idx = list(box["dofs"])
        pre_bounds = list(zip(box["lower"].tolist(), box["upper"].tolist()))
        base_posture = np.asarray(box["base"])

        def posture(p: np.ndarray) -> np.ndarray:
            q = base_posture.copy()
            q[idx] = p
            return q

    mid = posture(np.array([(x + y) / 2 for x, y in pre_bounds]))
    sites = _site_directions(obj, base, mid)
    max_dirs = max(len(d) for _, d in sites)
    bounds = [
        (0, len(sites) - 1),
        (0, max_dirs - 1),
        (min(request.pitches), max(request.pitches)),
        *pre_bounds,
    ]
    # A bound of zero width is legal for scipy only when it is not integral; widen pitch a hair.
    if bounds[2][0] == bounds[2][1]:
        bounds[2] = (bounds[2][0] - 1e-9, bounds[2][1] + 1e-9)
    integrality = np.array([True, True] + [False] * (len(bounds) - 2))
    if len(sites) == 1:
        bounds[0], integrality[0] = (-0.5, 0.5), False
    if max_dirs == 1:
        bounds[1], integrality[1] = (-0.5, 0.5), False
    raws: list[Any] = []
    lists: list[list[Any]] = []
    pres: list[np.ndarray] = []
    offset = [0]
    start = time.perf_counter()
    penalty = 1e3

    def cost(x: np.ndarray) -> np.ndarray:
        x = np.asarray(x, dtype=float).reshape(len(bounds), -1)
        n = x.shape[1]
        shapes = np.array([posture(x[3:, j]) for j in range(n)]).reshape(n, hand.n_dofs)
        cands, local = [], []
        for j in range(n):
            vertex, dirs = sites[int(np.clip(np.rint(x[0, j]), 0, len(sites) - 1))]
            slot = int(np.rint(x[1, j])) % len(dirs)
            # Candidates index this call's preshapes; the result records the global index.
            cands.append(_core.GraspCandidate(vertex, dirs[slot], float(x[2, j]), offset[0] + j))
            local.append(_core.GraspCandidate(vertex, dirs[slot], float(x[2, j]), j))
        pres.append(shapes)
        req = _core.PlanRequest(base)
        req.preshapes = shapes
        raw = _core._plan(hand, obj, dist, req, candidates=local)
        raws.append(raw)
        lists.append(cands)
        offset[0] += n
        out = np.full(n, penalty)
        for g in raw.grasps:
            if request.objective == "km":
                c = min(g.k_m, penalty / 2) if math.isfinite(g.k_m) else penalty / 2
            else:
                c = -g.score
                if request.objective == "coverage":
                    km = g.k_m if math.isfinite(g.k_m) else 100 * k
                    c += 1e-6 * min(km / k, 100.0)
            out[g.candidate_index] = c
        return out

    differential_evolution(
        cost,
        bounds,
        maxiter=int(iterations),
        popsize=max(1, int(population) // len(bounds)),
        init="latinhypercube",
        seed=int(request.seed),
        tol=0.0,
        polish=False,
        vectorized=True,
        updating="deferred",
        integrality=integrality,
    )
    wall = time.perf_counter() - start
    all_pre = np.concatenate(pres) if pres else np.zeros((0, hand.n_dofs))
    evaluated = sum(int(r.evaluated) for r in raws)
    return _finish(
        raws,
        hand,
        obj,
        request,
        all_pre,
        k,
        ks,
        wall,
        len(dist),
        "differential_evolution",
        candidates=evaluated,
        candidate_lists=lists,
    )
