"""Figures of task wrench clusters, saved as PNG (matplotlib, no pyplot state).

* :func:`plot_qq`: Q-Q panels per component against uniform / normal (Fig. 6) or another
  cluster (Fig. 5(c-e)), with the fitted line and the Q-Q correlation.
* :func:`plot_projections`: the cluster projected on force and torque planes (Figs. 10-12 (a-c));
  given a GraspWrenchSpace and k, coloured covered (blue) / not covered (red) as in Fig. 14,
  where covered means gauge(w) <= k (eq. 9).
* :func:`plot_q_k`: Q-k curves of a full cluster and a resample (from :func:`faithfulness`).

Figures are built with ``matplotlib.figure.Figure`` (Agg canvas), so nothing depends on or
changes the user's pyplot backend. Every function returns the Figure and saves it when ``path``
is given.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from taskwrench import _core
from taskwrench.io import save_figure
from taskwrench.tolerances import same_point
from taskwrench.twc.analysis import qq, qq_two_sample
from taskwrench.twc.cluster import COMPONENT_UNITS, COMPONENTS, TaskWrenchCluster, as_wrench_array

__all__ = ["DEFAULT_PLANES", "plot_coverage", "plot_projections", "plot_q_k", "plot_qq"]

DEFAULT_PLANES = (
    ("fx", "fy"),
    ("fx", "fz"),
    ("fy", "fz"),
    ("tx", "ty"),
    ("tx", "tz"),
    ("ty", "tz"),
)
_LABELS = {"fx": "$F_x$", "fy": "$F_y$", "fz": "$F_z$", "tx": "$T_x$", "ty": "$T_y$", "tz": "$T_z$"}
COVERED, UNCOVERED = "tab:blue", "tab:red"


def _figure(panels: int, cols: int, size: float = 3.0) -> tuple[Figure, np.ndarray]:
    rows = int(np.ceil(panels / cols))
    fig = Figure(figsize=(size * cols, size * rows), layout="constrained")
    FigureCanvasAgg(fig)
    axes = np.atleast_1d(fig.subplots(rows, cols, squeeze=False).ravel())
    for ax in axes[panels:]:
        ax.set_visible(False)
    return fig, axes


def _save(fig: Figure, path: str | Path | None, dpi: int) -> Figure:
    if path is not None:
        save_figure(fig, path, dpi=dpi)
    return fig


def _axis_label(name: str) -> str:
    return f"{_LABELS[name]} ({COMPONENT_UNITS[name].replace('*', ' ')})"


def plot_qq(
    data: Any,
    against: Any = "normal",
    components: Sequence[str] = COMPONENTS,
    path: str | Path | None = None,
    *,
    title: str | None = None,
    dpi: int = 120,
    max_points: int = 2000,
) -> Figure:
    """Q-Q panels, one per component (paper Figs. 5(c-e) and 6).

    Parameters
    ----------
    data : TaskWrenchCluster or (N, 6) float
    against : "uniform", "normal", or another TaskWrenchCluster / (M, 6) array
        One-sample panels plot the ordered component against the standard model's quantiles;
        two-sample panels plot ``data``'s quantiles (y) against ``against``'s (x).
    components : sequence of str
    path : path, optional
        PNG to write.
    max_points : int
        Points drawn per panel (evenly thinned; the statistics use every sample).
    """
    w = as_wrench_array(data, "data")
    other = None if isinstance(against, str) else as_wrench_array(against, "against")
    fig, axes = _figure(len(components), min(3, len(components)))
    for ax, name in zip(axes, components):
        j = COMPONENTS.index(name)
        if other is None:
            q = qq(w[:, j], against)
            xlabel = f"standard {against} quantiles"
        else:
            q = qq_two_sample(other[:, j], w[:, j])
            xlabel = f"other cluster {_axis_label(name)}"
        step = max(1, q.x.size // max_points)
        ax.plot(q.x[::step], q.y[::step], ".", ms=2.5, color="tab:blue")
        if np.isfinite(q.slope):
            xs = np.array([q.x.min(), q.x.max()])
            ax.plot(xs, q.slope * xs + q.intercept, "-", color="tab:red", lw=1)
        ax.set_xlabel(xlabel)
        ax.set_ylabel(_axis_label(name))
        ax.set_title(f"{_LABELS[name]}: r = {q.r:.4f}")
        ax.ticklabel_format(style="sci", scilimits=(-3, 4))
        ax.grid(alpha=0.3)
    if title:
        fig.suptitle(title)
    return _save(fig, path, dpi)


def plot_projections(
    data: Any,
    planes: Sequence[tuple[str, str]] = DEFAULT_PLANES,
    path: str | Path | None = None,
    *,
    gws: _core.GraspWrenchSpace | None = None,
    k: float | None = None,
    title: str | None = None,
    dpi: int = 120,
    max_points: int = 5000,
    seed: int = 0,
) -> Figure:
    """The cluster projected on pairs of components (Figs. 10-12 (a-c)).

    Parameters
    ----------
    data : TaskWrenchCluster or (N, 6) float
    planes : sequence of (str, str)
        Default Fx-Fy, Fx-Fz, Fy-Fz, Tx-Ty, Tx-Tz, Ty-Tz.
    gws, k : GraspWrenchSpace and float, optional
        Colour each disturbance covered (blue: gauge <= k, i.e. -w in k * UGWS) or not (red),
        as in Fig. 14; the title gives Q(k) over all samples.
    max_points : int
        Points drawn (a seeded random subset when the cluster is larger).
    """
    w = as_wrench_array(data, "data")
    if (gws is None) != (k is None):
        raise ValueError("gws, k: expected both (coverage colouring) or neither")
    covered = None
    if gws is not None:
        if isinstance(data, TaskWrenchCluster) and not same_point(gws.center, data.reference_point):
            raise ValueError(
                f"gws: expected center {data.reference_point.tolist()} (the "
                f"cluster's reference point), got {np.asarray(gws.center).tolist()}"
            )
        dist = data.disturbances if isinstance(data, TaskWrenchCluster) else w
        covered = gws.gauge(dist) <= float(k)
    show = np.arange(w.shape[0])
    if show.size > max_points:
        show = np.sort(np.random.default_rng(seed).choice(show.size, max_points, replace=False))
    fig, axes = _figure(len(planes), min(3, len(planes)))
    for ax, (a, b) in zip(axes, planes):
        i, j = COMPONENTS.index(a), COMPONENTS.index(b)
        if covered is None:
            ax.plot(w[show, i], w[show, j], ".", ms=2, color="tab:blue", alpha=0.6)
        else:
            c = covered[show]
            ax.plot(
                w[show[~c], i],
                w[show[~c], j],
                ".",
                ms=2,
                color=UNCOVERED,
                alpha=0.6,
                label="not covered",
            )
            ax.plot(
                w[show[c], i], w[show[c], j], ".", ms=2, color=COVERED, alpha=0.6, label="covered"
            )
        ax.set_xlabel(_axis_label(a))
        ax.set_ylabel(_axis_label(b))
        ax.ticklabel_format(style="sci", scilimits=(-3, 4))
        ax.grid(alpha=0.3)
    if covered is not None:
        axes[0].legend(loc="best", fontsize="small", markerscale=4)
        q = float(
            gws.coverage(data.disturbances if isinstance(data, TaskWrenchCluster) else w, float(k))
        )
        title = (title + ": " if title else "") + f"Q({float(k):.3g}) = {q:.4f}"
    if title:
        fig.suptitle(title)
    return _save(fig, path, dpi)


def plot_coverage(
    data: Any, gws: _core.GraspWrenchSpace, k: float, path: str | Path | None = None, **kwargs: Any
) -> Figure:
    """:func:`plot_projections` coloured by coverage at scale k (Fig. 14, columns 3-4)."""
    return plot_projections(data, path=path, gws=gws, k=k, **kwargs)


def plot_q_k(
    report: dict[str, Any],
    path: str | Path | None = None,
    *,
    labels: Sequence[str] | None = None,
    dpi: int = 120,
) -> Figure:
    """Q-k curves of the full cluster (solid) and the resample (dashed) per grasp.

    Parameters
    ----------
    report : dict
        The output of :func:`taskwrench.twc.faithfulness`.
    """
    curves = report["curves"]
    fig, axes = _figure(1, 1, size=4.5)
    ax = axes[0]
    for i, (curve, row) in enumerate(zip(curves, report["grasps"])):
        name = labels[i] if labels else f"grasp {i}"
        (line,) = ax.plot(curve["k"], curve["Q_full"], "-", label=f"{name} full")
        ax.plot(
            curve["k"],
            curve["Q_sample"],
            "--",
            color=line.get_color(),
            label=f"{name} resample (gap {row['max_gap']:.3f})",
        )
    if report.get("k") is not None:
        ax.axvline(report["k"], color="grey", lw=0.8)
    ax.set_xlabel("k (N)")
    ax.set_ylabel("Q")
    ax.set_ylim(0, 1.02)
    ax.grid(alpha=0.3)
    ax.legend(fontsize="small")
    return _save(fig, path, dpi)
