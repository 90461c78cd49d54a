"""Resampling a task wrench cluster to L samples (paper sections 2.3.2 and 3.1).

The paper builds "a non-parametric statistical distribution of the disturbance" from the TWC and
draws a smaller set from it so that coverage is cheaper to evaluate. What matters for planning
is that the smaller set gives the same Q-k curves (eq. 9) as the full cluster. Two methods:

* ``"stratified"`` (the default): the cluster is cut into L cells of (nearly) equal size by a
  balanced k-d partition of its whitened 6-D wrenches, and one sample is drawn from each cell.
  Every region of the cluster keeps its share, so the Q-k curves of any grasp follow the full
  cluster's more closely than a plain random subsample's do, and no sample leaves the cluster
  (a kernel can push samples past the friction cone, changing coverage);
* ``"kde"``: a Gaussian KDE on the 6-D wrenches, for when new, smoothed samples are wanted:

* each component is standardised (weighted mean and spread), so newtons and newton-metres weigh
  alike; then the standardised data are whitened by their covariance, keeping only the
  directions with variance (a cluster whose torques are r x f of nearly one point spans fewer
  than 6 dimensions, and the kernel must not smear it off that subspace);
* the kernel is N(0, h^2 I) in whitened coordinates, i.e. h^2 times the data covariance in
  physical units, which is what ``scipy.stats.gaussian_kde`` does for full-rank data;
* h by Scott's rule, Silverman's rule, or leave-one-out likelihood cross-validation, by name,
  or a number.

:func:`faithfulness` measures how well a resample stands in for the full cluster where it
matters: the Q-k curves (eq. 9) of a few grasps, and the largest gap between them;
:func:`reference_grasps` gives a seeded set of grasps for it when no real ones are at hand, and
:func:`subsample_noise` the gaps plain random subsamples of the same size show, the level a
resample should not exceed.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np
from scipy import optimize, stats
from scipy.special import logsumexp

from taskwrench import _core
from taskwrench.tolerances import same_point
from taskwrench.twc.cluster import TaskWrenchCluster, as_wrench_array

__all__ = [
    "BANDWIDTHS",
    "METHODS",
    "WrenchKDE",
    "density_weights",
    "faithfulness",
    "reference_grasps",
    "resample",
    "stratified_subsample",
    "subsample",
    "subsample_noise",
]

BANDWIDTHS = ("scott", "silverman", "cv")
METHODS = ("stratified", "kde", "subsample")
_CHUNK = 512  # rows per block when evaluating kernel sums (bounds memory at ~_CHUNK * N)


class WrenchKDE:
    """A weighted Gaussian KDE of 6-D wrenches in standardised, whitened coordinates.

    Parameters
    ----------
    data : TaskWrenchCluster or (N, 6) float
        Wrenches, N and N*m. A cluster's weights are used unless ``weights`` is given.
    weights : (N,) float >= 0, optional
    bandwidth : "scott", "silverman", "cv" or float
        Kernel factor h (the kernel covariance is h^2 times the data covariance). Scott:
        n_eff^(-1/(d+4)); Silverman: (n_eff (d+2)/4)^(-1/(d+4)); "cv": maximises the
        leave-one-out log-likelihood; a float is used as h directly.
    cv_points : int
        Cross-validation uses at most this many samples (seeded), and rescales the chosen h
        to the full size by the n^(-1/(d+4)) law.
    seed : int
        Seed of that cross-validation subsample.
    rank_tol : float
        Directions whose standardised variance is below rank_tol times the largest are dropped.

    Attributes
    ----------
    factor : float
        h.
    dim : int
        Number of directions kept (6 unless the data are degenerate).
    n, n_effective : int, float
        Sample count and Kish effective size (sum w)^2 / sum w^2.
    """

    def __init__(
        self,
        data: Any,
        weights: Any = None,
        bandwidth: str | float = "scott",
        *,
        cv_points: int = 1500,
        seed: int = 0,
        rank_tol: float = 1e-10,
    ) -> None:
        w = as_wrench_array(data, "data")
        if weights is None and isinstance(data, TaskWrenchCluster):
            weights = data.weights
        n = w.shape[0]
        if n < 2:
            raise ValueError(f"data: expected at least 2 samples for a density, got {n}")
        if weights is None:
            p = np.full(n, 1.0 / n)
        else:
            p = np.asarray(weights, dtype=float)
            if p.shape != (n,) or not np.all(np.isfinite(p)) or np.any(p < 0) or p.sum() <= 0:
                raise ValueError(
                    f"weights: expected ({n},) finite values >= 0 with a positive "
                    f"sum, got shape {p.shape}"
                )
            p = p / p.sum()
        self.n = n
        self.n_effective = float(1.0 / np.sum(p**2))
        self._p = p
        self.mean = p @ w
        scale = np.sqrt(p @ (w - self.mean) ** 2)
        # A component that never varies (up to round-off in the mean) carries no shape: give it
        # scale 1 and zero standardised values so that it stays exactly constant.
        constant = scale <= 1e-12 * np.abs(w).max(axis=0)
        scale[constant] = 1.0
        self.scale = scale
        z = (w - self.mean) / scale
        z[:, constant] = 0.0
        cov = np.atleast_2d(np.cov(z.T, aweights=p, bias=False))
        evals, evecs = np.linalg.eigh(cov)
        keep = evals > rank_tol * max(evals.max(), 0.0)
        if not keep.any():
            raise ValueError("data: expected samples that vary, got identical wrenches")
        self.basis = evecs[:, keep]
        self.spread = np.sqrt(evals[keep])
        self.dim = int(keep.sum())
        self._y = (z @ self.basis) / self.spread
        self.bandwidth = bandwidth if isinstance(bandwidth, str) else "fixed"
        self.factor = self._choose_factor(bandwidth, cv_points, seed)
        self.cv_seed = seed

    # ------------------------------------------------------------------ bandwidth
    def _rule(self, method: str, n_eff: float) -> float:
        d = self.dim
        if method == "scott":
            return n_eff ** (-1.0 / (d + 4))
        return (n_eff * (d + 2) / 4.0) ** (-1.0 / (d + 4))

    def _choose_factor(self, bandwidth: str | float, cv_points: int, seed: int) -> float:
        if not isinstance(bandwidth, str):
            h = float(bandwidth)
            if not math.isfinite(h) or h <= 0:
                raise ValueError(
                    f"bandwidth: expected 'scott', 'silverman', 'cv' or a number "
                    f"> 0, got {bandwidth!r}"
                )
            return h
        if bandwidth in ("scott", "silverman"):
            return self._rule(bandwidth, self.n_effective)
        if bandwidth != "cv":
            raise ValueError(
                f"bandwidth: expected 'scott', 'silverman', 'cv' or a number > 0, got {bandwidth!r}"
            )
        if int(cv_points) < 10:
            raise ValueError(f"cv_points: expected an integer >= 10, got {cv_points}")
        idx = np.arange(self.n)
        if self.n > cv_points:
            idx = np.sort(np.random.default_rng(seed).choice(self.n, int(cv_points), replace=False))
        y = self._y[idx]
        p = self._p[idx] / self._p[idx].sum()
        sq = np.sum(y**2, axis=1)
        d2 = np.maximum(sq[:, None] + sq[None, :] - 2 * y @ y.T, 0.0)
        np.fill_diagonal(d2, np.inf)  # leave one out
        log_p = np.log(p)
        log_rest = np.log1p(-np.minimum(p, 1 - 1e-15))

        def neg_loo(log_h: float) -> float:
            h = math.exp(log_h)
            log_k = -d2 / (2 * h * h) - self.dim * (log_h + 0.5 * math.log(2 * math.pi))
            loo = logsumexp(log_k + log_p[None, :], axis=1) - log_rest
            return -float(p @ loo)

        n_eff_cv = float(1.0 / np.sum(p**2))
        h0 = self._rule("scott", n_eff_cv)
        grid = np.log(h0) + np.linspace(math.log(0.05), math.log(5.0), 21)
        values = np.array([neg_loo(g) for g in grid])
        best = int(np.argmin(values))
        lo, hi = grid[max(best - 1, 0)], grid[min(best + 1, grid.size - 1)]
        res = optimize.minimize_scalar(
            neg_loo, bounds=(lo, hi), method="bounded", options={"xatol": 1e-4}
        )
        h_cv = math.exp(res.x if res.fun <= values[best] else grid[best])
        # The optimal factor shrinks like n^(-1/(d+4)); carry the subsample's choice to all of N.
        self.cv_factor_subsample = h_cv
        return h_cv * (self.n_effective / n_eff_cv) ** (-1.0 / (self.dim + 4))

    # ------------------------------------------------------------------ density
    def _whiten(self, points: Any) -> np.ndarray:
        q = np.asarray(points, dtype=float)
        if q.ndim == 1:
            q = q[None, :]
        if q.ndim != 2 or q.shape[1] != 6 or not np.all(np.isfinite(q)):
            raise ValueError(f"points: expected finite (M, 6) wrenches, got shape {q.shape}")
        return (((q - self.mean) / self.scale) @ self.basis) / self.spread

    def _log_density_whitened(
        self, y: np.ndarray, leave_out: np.ndarray | None = None, progress: bool = False
    ) -> np.ndarray:
        h = self.factor
        const = -self.dim * (math.log(h) + 0.5 * math.log(2 * math.pi))
        log_p = np.log(self._p)
        out = np.empty(len(y))
        starts = range(0, len(y), _CHUNK)
        if progress:
            from tqdm.auto import tqdm

            starts = tqdm(starts, desc="kde density", unit="block")
        for s in starts:
            block = y[s : s + _CHUNK]
            d2 = (
                np.sum(block**2, axis=1)[:, None]
                + np.sum(self._y**2, axis=1)[None, :]
                - 2 * block @ self._y.T
            )
            log_k = -np.maximum(d2, 0.0) / (2 * h * h) + const + log_p[None, :]
            if leave_out is not None:
                rows = np.arange(block.shape[0])
                log_k[rows, leave_out[s : s + _CHUNK]] = -np.inf
            out[s : s + _CHUNK] = logsumexp(log_k, axis=1)
        return out

    def logpdf(self, points: Any) -> np.ndarray:
        """Log density at (M, 6) wrenches, in 1 / (N^3 (N*m)^3). Needs a full-rank cluster."""
        if self.dim < 6:
            raise ValueError(
                f"points: the cluster spans only {self.dim} of 6 dimensions, so it "
                "has no density in 6-D; use density_weights() for relative values"
            )
        log_jac = np.sum(np.log(self.scale)) + np.sum(np.log(self.spread))
        return self._log_density_whitened(self._whiten(points)) - log_jac

    def pdf(self, points: Any) -> np.ndarray:
        """Density at (M, 6) wrenches (see :meth:`logpdf`)."""
        return np.exp(self.logpdf(points))

    def density_weights(self, leave_one_out: bool = True, progress: bool = False) -> np.ndarray:
        """A weight per sample proportional to the KDE density there, mean 1. (N,)

        Leave-one-out by default, so a sample does not vote for itself. Coverage counted with
        these weights counts by density rather than by samples (an option beyond the paper).
        """
        leave = np.arange(self.n) if leave_one_out else None
        log_d = self._log_density_whitened(self._y, leave, progress=progress)
        w = np.exp(log_d - log_d.max())
        return w / w.mean()

    # ------------------------------------------------------------------ sampling
    def sample(self, size: int, seed: int = 0) -> tuple[np.ndarray, np.ndarray]:
        """Draw ``size`` wrenches from the KDE.

        Returns
        -------
        wrenches : (size, 6) float, N and N*m
        centres : (size,) int
            Index of the sample whose kernel each draw came from.
        """
        size = _count(size, "size")
        rng = np.random.default_rng(seed)
        centres = rng.choice(self.n, size=size, p=self._p)
        y = self._y[centres] + self.factor * rng.standard_normal((size, self.dim))
        w = self.mean + ((y * self.spread) @ self.basis.T) * self.scale
        return w, centres

    def covariance(self) -> np.ndarray:
        """(6, 6) covariance of the KDE itself (what a large resample converges to).

        The kernel centres carry the data's weighted covariance S_b (divided by the total
        weight) and each kernel adds h^2 S_u (the unbiased estimate the kernel is shaped by):
        S_b + h^2 S_u, with S_b = (1 - sum p^2) S_u for normalised weights p.
        """
        a = self.basis * self.spread  # (6, r): S_u = a a^T in standardised units
        shrink = 1.0 - float(np.sum(self._p**2))
        c = a @ a.T * (shrink + self.factor**2)
        return c * np.outer(self.scale, self.scale)


def resample(
    cluster: Any,
    size: int,
    seed: int = 0,
    bandwidth: str | float | None = None,
    method: str | None = None,
    **kde_options: Any,
) -> TaskWrenchCluster:
    """A seeded resample of ``size`` disturbances (paper 2.3.2) that keeps coverage.

    Parameters
    ----------
    cluster : TaskWrenchCluster or (N, 6) float
    size : int
        L, the number of samples wanted.
    seed : int
        Recorded in the result's ``metadata.seed``.
    bandwidth : "scott", "silverman", "cv" or float, optional
        KDE kernel factor (see :class:`WrenchKDE`); giving one selects ``method="kde"``.
    method : "stratified", "kde" or "subsample", optional
        Default "stratified" (see :func:`stratified_subsample`), or "kde" when a bandwidth is
        given. "subsample" is a plain random subsample.
    **kde_options
        See :class:`WrenchKDE` (KDE only).

    Returns
    -------
    TaskWrenchCluster
        The method and its parameters are in ``metadata.history[-1]``.

    Notes
    -----
    Scott's and Silverman's rules (and the likelihood-optimal h, which lands close to them on
    the pencil model) over-smooth a skewed, cone-shaped cluster for *coverage*: on the bundled
    writing model, L = 500 draws with Scott's h move Q(k0) of a pinch by about 0.15, while
    h = 0.1, a plain :func:`subsample` and the stratified default stay within sampling noise.
    Check a resample with :func:`faithfulness` before planning with it.
    """
    if method is None:
        method = "kde" if bandwidth is not None else "stratified"
    if method not in METHODS:
        raise ValueError(f"method: expected one of {', '.join(METHODS)}, got {method!r}")
    if method != "kde":
        if bandwidth is not None or kde_options:
            raise ValueError(
                f"bandwidth: a kernel bandwidth applies to method 'kde', got method {method!r}"
            )
        if method == "subsample":
            return subsample(cluster, size, seed=seed)
        return stratified_subsample(cluster, size, seed=seed)
    twc = cluster if isinstance(cluster, TaskWrenchCluster) else TaskWrenchCluster(cluster)
    kde = WrenchKDE(twc, bandwidth="scott" if bandwidth is None else bandwidth, **kde_options)
    w, centres = kde.sample(size, seed)
    meta = twc.metadata
    meta.history.append(
        {
            "step": "kde_resample",
            "size": int(size),
            "seed": int(seed),
            "bandwidth": kde.bandwidth,
            "factor": kde.factor,
            "dim": kde.dim,
            "from_n": len(twc),
        }
    )
    meta = meta.copy(
        seed=int(seed),
        **_not_a_series(meta),
        source=f"kde resample ({kde.bandwidth}, h={kde.factor:.4g}) of "
        f"{meta.source or 'a cluster'}",
    )
    labels = None if twc.labels is None else twc.labels[centres]
    return TaskWrenchCluster(w, labels=labels, metadata=meta)


def _not_a_series(meta: Any) -> dict[str, Any]:
    """Metadata changes of a resample: its samples are no longer a time series at the source's
    rate, so ``sample_rate`` is None; the source's rate stays in ``extra["source_sample_rate"]``.
    """
    extra = dict(meta.extra)
    if meta.sample_rate is not None:
        extra.setdefault("source_sample_rate", meta.sample_rate)
    return {"sample_rate": None, "extra": extra}


def _whitened(w: np.ndarray, p: np.ndarray) -> np.ndarray:
    # Standardise, then rotate onto the principal axes and scale each to unit spread, so that a
    # cut along any axis splits by the data's own shape, whatever the units.
    mean = p @ w
    z = w - mean
    scale = np.sqrt(p @ z**2)
    scale[scale <= 1e-12 * np.maximum(np.abs(w).max(axis=0), 1e-300)] = np.inf
    z = z / scale
    evals, evecs = np.linalg.eigh(np.atleast_2d(np.cov(z.T, aweights=p, bias=True)))
    keep = evals > 1e-10 * max(float(evals.max()), 0.0)
    if not keep.any():
        return np.zeros((w.shape[0], 1))
    return (z @ evecs[:, keep]) / np.sqrt(evals[keep])


def _strata(y: np.ndarray, cells: int) -> list[np.ndarray]:
    # A balanced k-d partition: split the widest axis at the count quantile that gives each
    # half its share of cells, until every cell is one stratum. Cells hold floor or ceil of
    # N / L samples.
    out: list[np.ndarray] = []
    stack = [(np.arange(y.shape[0]), cells)]
    while stack:
        idx, m = stack.pop()
        if m == 1:
            out.append(idx)
            continue
        sub = y[idx]
        axis = int(np.argmax(sub.max(axis=0) - sub.min(axis=0)))
        order = idx[np.argsort(sub[:, axis], kind="stable")]
        m1 = m // 2
        cut = (len(idx) * m1) // m
        stack.append((order[cut:], m - m1))
        stack.append((order[:cut], m1))
    return out


def stratified_subsample(cluster: Any, size: int, seed: int = 0) -> TaskWrenchCluster:
    """One sample from each of ``size`` equal cells of the cluster (the default resample).

    Parameters
    ----------
    cluster : TaskWrenchCluster or (N, 6) float
    size : int
        L. Up to N, a subsample without repeats; beyond N, every sample L // N times plus a
        stratified subsample of the rest.
    seed : int
        Chooses the sample within each cell; recorded in ``metadata.seed``.

    Returns
    -------
    TaskWrenchCluster
        Samples of the cluster itself (with their timestamps, in time order, and labels).
        Weighted clusters: the sample of a cell is drawn in proportion to weight and carries
        the cell's total weight, so weighted fractions (eq. 9) stay unbiased.

    Notes
    -----
    The cells come from a balanced k-d partition of the whitened wrenches (splits along the
    widest axis at count quantiles), so each holds floor or ceil of N / L samples of one
    region. Drawing one per cell is stratified sampling: every region keeps its share, and the
    Q-k curve of any grasp varies less between seeds than a plain random subsample's.
    """
    twc = cluster if isinstance(cluster, TaskWrenchCluster) else TaskWrenchCluster(cluster)
    size = _count(size, "size")
    n = len(twc)
    rng = np.random.default_rng(seed)
    weights = twc.weights
    p = np.full(n, 1.0 / n) if weights is None else weights / weights.sum()
    repeats, rest = divmod(size, n)
    picks = [np.repeat(np.arange(n), repeats)] if repeats else []
    new_weights = [np.repeat(weights, repeats)] if repeats and weights is not None else []
    if rest:
        y = _whitened(twc.wrenches, p)
        chosen, cell_w = [], []
        for cell in _strata(y, rest):
            if weights is None:
                chosen.append(cell[rng.integers(cell.size)])
            else:
                total = weights[cell].sum()
                q = weights[cell] / total if total > 0 else np.full(cell.size, 1.0 / cell.size)
                chosen.append(cell[rng.choice(cell.size, p=q)])
                cell_w.append(total)
        picks.append(np.asarray(chosen, dtype=np.int64))
        if weights is not None:
            new_weights.append(np.asarray(cell_w))
    idx = np.concatenate(picks)
    order = np.argsort(idx, kind="stable")
    idx = idx[order]
    out = twc.subset(idx)
    meta = out.metadata
    meta.history.append(
        {"step": "stratified_subsample", "size": size, "seed": int(seed), "from_n": n}
    )
    result = out.with_metadata(
        seed=int(seed),
        history=meta.history,
        **_not_a_series(meta),
        source=f"stratified subsample of {meta.source or 'a cluster'}",
    )
    if weights is not None:
        result = result._replace(weights=np.concatenate(new_weights)[order])
    return result


def subsample(cluster: Any, size: int, seed: int = 0) -> TaskWrenchCluster:
    """A plain random subsample without replacement (the baseline to compare a resample with).

    Samples keep their weights and labels; timestamps are kept (in time order).
    """
    twc = cluster if isinstance(cluster, TaskWrenchCluster) else TaskWrenchCluster(cluster)
    size = _count(size, "size")
    if size > len(twc):
        raise ValueError(
            f"size: expected at most {len(twc)} (the cluster's size) for a "
            f"subsample without replacement, got {size}"
        )
    idx = np.sort(np.random.default_rng(seed).choice(len(twc), size, replace=False))
    out = twc.subset(idx)
    meta = out.metadata
    meta.history.append({"step": "subsample", "size": size, "seed": int(seed), "from_n": len(twc)})
    return out.with_metadata(
        seed=int(seed),
        history=meta.history,
        **_not_a_series(meta),
        source=f"random subsample of {meta.source or 'a cluster'}",
    )


def density_weights(
    cluster: Any, bandwidth: str | float = "scott", **kde_options: Any
) -> np.ndarray:
    """Per-sample KDE density weights (mean 1), see :meth:`WrenchKDE.density_weights`."""
    return WrenchKDE(cluster, bandwidth=bandwidth, **kde_options).density_weights()


def faithfulness(
    full: Any,
    sample: Any,
    grasps: Sequence[Any],
    k: float | None = None,
    points: int = 50,
) -> dict[str, Any]:
    """How well ``sample`` stands in for ``full``: Q-k curves of a few grasps (eq. 9).

    Parameters
    ----------
    full, sample : TaskWrenchCluster or (N, 6) float
        Same frame and reference point.
    grasps : sequence of GraspWrenchSpace or Contacts
        Contacts get a GraspWrenchSpace about the cluster's reference point.
    k : float, optional
        A scale (e.g. k0, eq. 10) at which to report both Q values.
    points : int
        Points on the returned curves.

    Returns
    -------
    dict
        ``grasps``: a record per grasp with ``max_gap`` (the exact sup over k of
        ``|Q_full(k) - Q_sample(k)|``), ``k_at_gap`` and, with ``k``, ``Q_full``, ``Q_sample``;
        ``max_gap`` over grasps; ``reference_gap_95``: the 95% two-sample KS critical value for
        these sizes, the gap two independent draws from one distribution would stay under;
        ``curves``: per grasp ``k``, ``Q_full``, ``Q_sample`` arrays for plotting.
    """
    a = full if isinstance(full, TaskWrenchCluster) else TaskWrenchCluster(full)
    b = sample if isinstance(sample, TaskWrenchCluster) else TaskWrenchCluster(sample)
    if not same_point(a.reference_point, b.reference_point):
        raise ValueError(
            f"sample: expected the reference point {a.reference_point.tolist()} of "
            f"full, got {b.reference_point.tolist()}"
        )
    grasps = list(grasps)
    if not grasps:
        raise ValueError("grasps: expected at least one grasp, got none")
    points = _count(points, "points")
    wa = a.weights if a.weights is not None else np.ones(len(a))
    wb = b.weights if b.weights is not None else np.ones(len(b))
    rows, curves = [], []
    for i, grasp in enumerate(grasps):
        gws = _as_gws(grasp, a.reference_point, i)
        ga = gws.gauge(a.disturbances)
        gb = gws.gauge(b.disturbances)
        gap, k_gap = _ecdf_gap(ga, wa, gb, wb)
        finite = np.concatenate([ga[np.isfinite(ga)], gb[np.isfinite(gb)]])
        top = float(finite.max()) if finite.size else 1.0
        if k is not None:
            top = max(top, float(k))
        ks = np.linspace(top / points, top, points)
        row = {"grasp": i, "max_gap": gap, "k_at_gap": k_gap}
        if k is not None:
            row["Q_full"] = float(gws.coverage(a.disturbances, k))
            row["Q_sample"] = float(gws.coverage(b.disturbances, k))
        rows.append(row)
        curves.append(
            {
                "k": ks,
                "Q_full": gws.coverage_curve(a.disturbances, ks),
                "Q_sample": gws.coverage_curve(b.disturbances, ks),
            }
        )
    na = wa.sum() ** 2 / (wa**2).sum()
    nb = wb.sum() ** 2 / (wb**2).sum()
    reference = float(stats.kstwobign.ppf(0.95) * math.sqrt((na + nb) / (na * nb)))
    return {
        "grasps": rows,
        "max_gap": max(r["max_gap"] for r in rows),
        "reference_gap_95": reference,
        "k": k,
        "curves": curves,
    }


def reference_grasps(
    cluster: Any,
    count: int = 6,
    contacts: int = 4,
    friction: float = 0.5,
    radius: float | None = None,
    seed: int = 0,
) -> list[_core.GraspWrenchSpace]:
    """A seeded set of generic grasps to measure a resample's faithfulness on.

    Each grasp has ``contacts`` contacts at random on a sphere about the cluster's reference
    point, normals pointing to its centre; candidates without force closure are passed over
    (up to 50 draws per grasp). The gauge of a disturbance is a different nonlinear
    functional for each grasp, so the largest Q-k gap over a few of them is a searching test of
    whether a resample stands in for the cluster, without an object model at hand. Prefer the
    real grasps (``faithfulness(full, sample, [your grasps])``) when there are some.

    Parameters
    ----------
    cluster : TaskWrenchCluster or (N, 6) float
    count, contacts : int
        Grasps, and contacts per grasp (>= 2).
    friction : float
        Friction coefficient of every contact (> 0).
    radius : float, m, optional
        Sphere radius; default the cluster's lever arm ``sqrt(sum |tau|^2 / sum |f|^2)``,
        clipped to [1 mm, 10 m] (0.05 m for a cluster without forces), so that the grasps'
        torque capacity is commensurate with the task's.
    seed : int

    Returns
    -------
    list of GraspWrenchSpace
        About the cluster's reference point.
    """
    twc = cluster if isinstance(cluster, TaskWrenchCluster) else TaskWrenchCluster(cluster)
    count = _count(count, "count")
    contacts = _count(contacts, "contacts")
    if contacts < 2:
        raise ValueError(f"contacts: expected at least 2 contacts per grasp, got {contacts}")
    mu = float(friction)
    if not math.isfinite(mu) or mu <= 0:
        raise ValueError(f"friction: expected a coefficient > 0, got {friction!r}")
    if radius is None:
        f2 = float(np.sum(twc.forces**2))
        r = math.sqrt(float(np.sum(twc.torques**2)) / f2) if f2 > 0 else 0.05
        r = min(max(r, 1e-3), 10.0)
    else:
        r = float(radius)
        if not math.isfinite(r) or r <= 0:
            raise ValueError(f"radius: expected a length > 0 (m), got {radius!r}")
    rng = np.random.default_rng(seed)
    c = twc.reference_point
    closed: list[_core.GraspWrenchSpace] = []
    open_: list[_core.GraspWrenchSpace] = []
    # A grasp without force closure leaves most disturbances uncovered at every k, and its Q-k
    # curve says little; keep drawing until enough grasps close (bounded, then take the rest).
    for _ in range(50 * count):
        d = rng.normal(size=(contacts, 3))
        d /= np.linalg.norm(d, axis=1, keepdims=True)
        gws = _core.GraspWrenchSpace(_core.Contacts(c + r * d, -d, np.full(contacts, mu)), center=c)
        (closed if gws.force_closure else open_).append(gws)
        if len(closed) == count:
            break
    return (closed + open_)[:count]


def subsample_noise(
    full: Any, size: int, grasps: Sequence[Any], repeats: int = 8, seed: int = 0
) -> np.ndarray:
    """Q-k gaps of ``repeats`` plain random subsamples of ``size``: the noise level to beat.

    A resample whose gap (:func:`faithfulness`) exceeds the largest of these moves coverage
    more than drawing the same number of samples at random would.

    Returns
    -------
    (repeats,) float
        Max gap over ``grasps`` of each subsample (seeds derived from ``seed``).
    """
    twc = full if isinstance(full, TaskWrenchCluster) else TaskWrenchCluster(full)
    repeats = _count(repeats, "repeats")
    size = _count(size, "size")
    if size >= len(twc):
        raise ValueError(
            f"size: a subsample of {size} from {len(twc)} samples would be the cluster itself"
        )
    seeds = np.random.SeedSequence([int(seed), 0x5AB5]).generate_state(repeats)
    gws = [_as_gws(g, twc.reference_point, i) for i, g in enumerate(grasps)]
    return np.asarray(
        [faithfulness(twc, subsample(twc, size, seed=int(s)), gws)["max_gap"] for s in seeds]
    )


def _ecdf_gap(
    ga: np.ndarray, wa: np.ndarray, gb: np.ndarray, wb: np.ndarray
) -> tuple[float, float | None]:
    # Both Q-k curves are right-continuous steps (weighted ECDFs of the gauge), so the sup of
    # their difference is reached at one of the jump points; uncovered (infinite) gauges count
    # in the totals but never below any k.
    pool = np.unique(np.concatenate([ga[np.isfinite(ga)], gb[np.isfinite(gb)]]))
    if pool.size == 0:
        return 0.0, None

    def ecdf(g: np.ndarray, w: np.ndarray) -> np.ndarray:
        order = np.argsort(g, kind="stable")
        cum = np.concatenate([[0.0], np.cumsum(w[order])]) / w.sum()
        return cum[np.searchsorted(g[order], pool, side="right")]

    diff = np.abs(ecdf(ga, wa) - ecdf(gb, wb))
    j = int(np.argmax(diff))
    return float(diff[j]), float(pool[j])


def _as_gws(grasp: Any, center: np.ndarray, index: int) -> _core.GraspWrenchSpace:
    if isinstance(grasp, _core.GraspWrenchSpace):
        if not same_point(grasp.center, center):
            raise ValueError(
                f"grasps[{index}]: expected a GraspWrenchSpace about the cluster's "
                f"reference point {center.tolist()}, got center "
                f"{np.asarray(grasp.center).tolist()}"
            )
        return grasp
    if isinstance(grasp, _core.Contacts):
        return _core.GraspWrenchSpace(grasp, center=center)
    raise ValueError(
        f"grasps[{index}]: expected a GraspWrenchSpace or Contacts, got {type(grasp).__name__}"
    )


def _count(value: Any, name: str) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < 1:
        raise ValueError(f"{name}: expected an integer >= 1, got {value!r}")
    return int(value)
