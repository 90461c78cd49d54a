"""How a task wrench cluster is distributed (paper section 2.3).

Q-Q plots per component against a uniform or a normal model fitted by location and scale (Fig. 6)
or against another cluster (simulation against reality, Fig. 5(c-e)), with numbers beside them:
the Q-Q correlation coefficient, Kolmogorov-Smirnov, Anderson-Darling, the Wasserstein distance
per component, and the energy distance between the 6-D clusters.

Tables are lists of records (dicts), or a pandas DataFrame when pandas is importable and
``as_frame`` is not False. Sample weights are used by the Wasserstein distance only; the Q-Q,
KS and AD statistics are defined for unweighted samples.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy import stats
from scipy.spatial.distance import cdist

from taskwrench._extras import import_extra
from taskwrench.twc.cluster import COMPONENTS, TaskWrenchCluster, as_wrench_array

__all__ = [
    "MODELS",
    "QQ",
    "anderson_darling",
    "compare_clusters",
    "compare_to_model",
    "distribution_table",
    "energy_distance",
    "fit_model",
    "qq",
    "qq_two_sample",
]

MODELS = ("uniform", "normal")


@dataclass(frozen=True)
class QQ:
    """The points and the fitted line of one Q-Q plot.

    Attributes
    ----------
    x : (m,) float
        Reference quantiles: the model's (standard uniform or normal) or the other sample's.
    y : (m,) float
        The sample's ordered values / quantiles.
    slope, intercept : float
        Least-squares line y = slope * x + intercept (scale and location of the sample relative
        to the reference).
    r : float
        Correlation of x and y: 1 for a straight line (NaN for a constant sample).
    against : str
        "uniform", "normal" or "sample".
    """

    x: np.ndarray
    y: np.ndarray
    slope: float
    intercept: float
    r: float
    against: str


def _sample(x: Any, name: str) -> np.ndarray:
    try:
        a = np.asarray(x, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{name}: expected a 1-D array of numbers") from None
    if a.ndim != 1 or a.size < 2:
        raise ValueError(f"{name}: expected a 1-D sample of at least 2 values, got shape {a.shape}")
    if not np.all(np.isfinite(a)):
        raise ValueError(f"{name}: expected finite values, got NaN or inf")
    return a


def _model(model: str) -> Any:
    if model == "uniform":
        return stats.uniform
    if model == "normal":
        return stats.norm
    raise ValueError(f"against: expected 'uniform', 'normal' or another sample, got {model!r}")


def qq(x: Any, against: str = "normal") -> QQ:
    """One-sample Q-Q of ``x`` against a standard uniform or normal (Fig. 6).

    The ordered sample is plotted against Filliben's order-statistic medians of the standard
    model (``scipy.stats.probplot``); the least-squares line fits location and scale, so only the
    *shape* of the distribution bends the plot.

    Parameters
    ----------
    x : (n,) float
    against : "uniform" or "normal"
    """
    a = _sample(x, "x")
    dist = _model(against)
    if np.ptp(a) == 0:
        # A constant sample has no shape to compare; a correlation would divide by zero.
        osm, osr = stats.probplot(a, dist=dist, fit=False)
        return QQ(np.asarray(osm), np.asarray(osr), 0.0, float(a[0]), math.nan, against)
    (osm, osr), (slope, intercept, r) = stats.probplot(a, dist=dist, fit=True)
    return QQ(np.asarray(osm), np.asarray(osr), float(slope), float(intercept), float(r), against)


def qq_two_sample(x: Any, y: Any, quantiles: int | None = None) -> QQ:
    """Two-sample Q-Q: quantiles of ``y`` against those of ``x`` (Fig. 5(c-e)).

    Both are read at probabilities (i - 1/2)/m, i = 1..m (Hazen), m = min(len x, len y) unless
    ``quantiles`` says fewer; with equal sizes these are exactly the ordered samples.

    Returns
    -------
    QQ
        ``x``: quantiles of x, ``y``: quantiles of y, line y = slope x + intercept.
    """
    a = _sample(x, "x")
    b = _sample(y, "y")
    m = min(a.size, b.size)
    if quantiles is not None:
        if int(quantiles) < 2:
            raise ValueError(f"quantiles: expected an integer >= 2, got {quantiles}")
        m = min(m, int(quantiles))
    p = (np.arange(1, m + 1) - 0.5) / m
    # At its own size a sample's Hazen quantiles are its ordered values; sort to keep them exact.
    qa = np.sort(a) if a.size == m else np.quantile(a, p, method="hazen")
    qb = np.sort(b) if b.size == m else np.quantile(b, p, method="hazen")
    if np.ptp(qa) == 0 or np.ptp(qb) == 0:
        return QQ(qa, qb, math.nan, math.nan, math.nan, "sample")
    slope, intercept = np.polyfit(qa, qb, 1)
    r = float(np.corrcoef(qa, qb)[0, 1])
    return QQ(qa, qb, float(slope), float(intercept), r, "sample")


def fit_model(x: Any, model: str) -> Any:
    """A uniform or normal distribution fitted to ``x`` by location and scale (frozen scipy).

    Normal: mean and the unbiased standard deviation (as ``scipy.stats.anderson`` does).
    Uniform: the unbiased end points min - range/(n-1), max + range/(n-1), which keep every
    sample strictly inside (so the Anderson-Darling statistic stays finite).
    """
    a = _sample(x, "x")
    dist = _model(model)
    if model == "normal":
        return dist(loc=a.mean(), scale=a.std(ddof=1))
    spread = np.ptp(a) / (a.size - 1)
    return dist(loc=a.min() - spread, scale=np.ptp(a) + 2 * spread)


def anderson_darling(x: Any, cdf: Any) -> float:
    """The Anderson-Darling statistic A^2 of ``x`` against a continuous CDF.

    A^2 = -n - (1/n) sum_i (2i - 1) [ln F(x_(i)) + ln(1 - F(x_(n+1-i)))].
    """
    a = np.sort(_sample(x, "x"))
    n = a.size
    F = np.clip(cdf(a), 1e-300, None)
    S = np.clip(1.0 - F, 1e-300, None)  # survival; clip so a sample on the edge stays finite
    i = np.arange(1, n + 1)
    return float(-n - np.sum((2 * i - 1) * (np.log(F) + np.log(S[::-1]))) / n)


def energy_distance(
    x: Any,
    y: Any,
    *,
    standardise: bool = True,
    max_points: int = 2000,
    seed: int = 0,
    permutations: int = 0,
) -> dict[str, Any]:
    """The energy distance between two multivariate samples (Szekely & Rizzo).

    ``D = sqrt(2 E|X - Y| - E|X - X'| - E|Y - Y'|)``, the empirical (V-statistic) form, the same
    definition as ``scipy.stats.energy_distance`` in 1-D. Zero for identical distributions.

    Parameters
    ----------
    x : (n, d) float
    y : (m, d) float
    standardise : bool
        Scale each column by the pooled standard deviation first, so newtons and newton-metres
        weigh alike.
    max_points : int
        Larger samples are subsampled (seeded) to this many points each: the cost is O(n m d).
    seed : int
        Seed of the subsampling and of the permutations.
    permutations : int
        When > 0, a permutation p-value from this many label shuffles.

    Returns
    -------
    dict
        ``energy`` (float), ``pvalue`` (float or None), ``n``, ``m`` (points used), ``seed``.
    """
    a = np.asarray(x, dtype=float)
    b = np.asarray(y, dtype=float)
    if a.ndim == 1:
        a = a[:, None]
    if b.ndim == 1:
        b = b[:, None]
    if a.ndim != 2 or b.ndim != 2 or a.shape[1] != b.shape[1] or len(a) < 1 or len(b) < 1:
        raise ValueError(
            f"y: expected samples with the same number of columns as x, got "
            f"shapes {a.shape} and {b.shape}"
        )
    if not (np.all(np.isfinite(a)) and np.all(np.isfinite(b))):
        raise ValueError("x, y: expected finite values, got NaN or inf")
    rng = np.random.default_rng(seed)
    if len(a) > max_points:
        a = a[rng.choice(len(a), max_points, replace=False)]
    if len(b) > max_points:
        b = b[rng.choice(len(b), max_points, replace=False)]
    if standardise:
        pooled = np.concatenate([a, b]).std(axis=0)
        pooled[pooled == 0] = 1.0
        a = a / pooled
        b = b / pooled
    z = np.concatenate([a, b])
    d = cdist(z, z)
    n = len(a)

    def statistic(idx: np.ndarray) -> float:
        ia, ib = idx[:n], idx[n:]
        e = 2 * d[np.ix_(ia, ib)].mean() - d[np.ix_(ia, ia)].mean() - d[np.ix_(ib, ib)].mean()
        return math.sqrt(max(e, 0.0))

    identity = np.arange(len(z))
    value = statistic(identity)
    pvalue = None
    if permutations > 0:
        hits = sum(statistic(rng.permutation(len(z))) >= value for _ in range(permutations))
        pvalue = (hits + 1) / (permutations + 1)
    return {"energy": value, "pvalue": pvalue, "n": len(a), "m": len(b), "seed": seed}


def compare_to_model(
    data: Any,
    model: str = "normal",
    components: Sequence[str] = COMPONENTS,
    as_frame: bool | None = None,
) -> Any:
    """Each component against a uniform or a normal model fitted by location and scale.

    Returns
    -------
    list of dict (or DataFrame)
        One record per component: ``component``, ``against``, ``n``, ``qq_r`` (Q-Q correlation),
        ``qq_slope``, ``qq_intercept``, ``loc``, ``scale`` (the fitted model), ``ks`` and
        ``ks_pvalue`` (Kolmogorov-Smirnov against the fitted model; the p-value is
        conservative because the model was fitted to the same data), ``ad`` (Anderson-Darling
        A^2 against the fitted model).
    """
    w = as_wrench_array(data, "data")
    _model(model)
    rows = []
    for name in components:
        j = _index(name)
        col = w[:, j]
        row: dict[str, Any] = {"component": name, "against": model, "n": int(col.size)}
        if np.ptp(col) == 0:
            row.update(
                qq_r=math.nan,
                qq_slope=math.nan,
                qq_intercept=math.nan,
                loc=float(col[0]),
                scale=0.0,
                ks=math.nan,
                ks_pvalue=math.nan,
                ad=math.nan,
                note="constant",
            )
            rows.append(row)
            continue
        q = qq(col, model)
        fitted = fit_model(col, model)
        ks = stats.kstest(col, fitted.cdf)
        row.update(
            qq_r=q.r,
            qq_slope=q.slope,
            qq_intercept=q.intercept,
            loc=float(fitted.kwds["loc"]),
            scale=float(fitted.kwds["scale"]),
            ks=float(ks.statistic),
            ks_pvalue=float(ks.pvalue),
            ad=anderson_darling(col, fitted.cdf),
            note="",
        )
        rows.append(row)
    return _table(rows, as_frame)


def compare_clusters(
    a: Any,
    b: Any,
    components: Sequence[str] = COMPONENTS,
    *,
    energy_points: int = 2000,
    permutations: int = 0,
    seed: int = 0,
    as_frame: bool | None = None,
) -> Any:
    """Two clusters, component by component, plus the 6-D energy distance.

    Parameters
    ----------
    a, b : TaskWrenchCluster or (n, 6) float
    energy_points, permutations, seed
        Passed to :func:`energy_distance` (standardised by the pooled spread).

    Returns
    -------
    list of dict (or DataFrame)
        Per component: ``qq_r``, ``qq_slope``, ``qq_intercept`` (two-sample Q-Q of b against a),
        ``ks``, ``ks_pvalue`` (two-sample KS), ``ad``, ``ad_pvalue`` (k-sample Anderson-Darling;
        scipy's p-value is clipped to [0.001, 0.25], see ``note``), ``wasserstein`` (in the
        component's unit; weighted when the clusters have weights). A last record with
        ``component="6-D"`` holds ``energy`` (and ``energy_pvalue`` with permutations).
    """
    wa = as_wrench_array(a, "a")
    wb = as_wrench_array(b, "b")
    ua = a.weights if isinstance(a, TaskWrenchCluster) else None
    ub = b.weights if isinstance(b, TaskWrenchCluster) else None
    rows = []
    for name in components:
        j = _index(name)
        x, y = wa[:, j], wb[:, j]
        row: dict[str, Any] = {
            "component": name,
            "against": "sample",
            "n": int(x.size),
            "m": int(y.size),
        }
        q = qq_two_sample(x, y)
        ks = stats.ks_2samp(x, y)
        ad, ad_p, note = _anderson_ksamp(x, y)
        row.update(
            qq_r=q.r,
            qq_slope=q.slope,
            qq_intercept=q.intercept,
            ks=float(ks.statistic),
            ks_pvalue=float(ks.pvalue),
            ad=ad,
            ad_pvalue=ad_p,
            wasserstein=float(stats.wasserstein_distance(x, y, ua, ub)),
            note=note,
        )
        rows.append(row)
    e = energy_distance(wa, wb, max_points=energy_points, permutations=permutations, seed=seed)
    rows.append(
        {
            "component": "6-D",
            "against": "sample",
            "n": e["n"],
            "m": e["m"],
            "energy": e["energy"],
            "energy_pvalue": e["pvalue"],
            "note": f"standardised, seed {seed}",
        }
    )
    return _table(rows, as_frame)


def distribution_table(
    data: Any, against: Any = "normal", as_frame: bool | None = None, **kwargs: Any
) -> Any:
    """:func:`compare_to_model` for ``against`` in ("uniform", "normal"), else
    :func:`compare_clusters` against that cluster."""
    if isinstance(against, str):
        return compare_to_model(data, against, as_frame=as_frame, **kwargs)
    return compare_clusters(data, against, as_frame=as_frame, **kwargs)


def _anderson_ksamp(x: np.ndarray, y: np.ndarray) -> tuple[float, float, str]:
    # scipy warns when its table-interpolated p-value is clipped; the clip is information for the
    # table, not a problem for the caller, so record it instead of letting it escape.
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        res = stats.anderson_ksamp([x, y], variant="midrank")
    note = ""
    for w in caught:
        text = str(w.message)
        if "capped" in text:
            note = "AD p-value capped at 0.25"
        elif "floored" in text:
            note = "AD p-value floored at 0.001"
        else:
            warnings.warn_explicit(w.message, w.category, w.filename, w.lineno)
    return float(res.statistic), float(res.pvalue), note


def _index(name: str) -> int:
    key = str(name).lower()
    if key not in COMPONENTS:
        raise ValueError(f"components: expected names among {', '.join(COMPONENTS)}, got {name!r}")
    return COMPONENTS.index(key)


def _table(rows: list[dict[str, Any]], as_frame: bool | None) -> Any:
    if as_frame is False:
        return rows
    try:
        import pandas as pd
    except ImportError:
        if as_frame:
            import_extra("pandas", "sweep", "as_frame=True")  # raises, naming the extra
        return rows
    return pd.DataFrame.from_records(rows)
