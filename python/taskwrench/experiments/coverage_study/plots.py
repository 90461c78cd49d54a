"""The figures of the coverage study: predicted against measured Q-k curves per task, and the
scatter of breaking scales against 1 / g over every grasp."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.ticker import FormatStrFormatter

from taskwrench.io import save_figure

__all__ = ["plot_curves", "plot_scatter"]


def _arr(v: Any) -> np.ndarray:
    return np.array([math.nan if x is None else x for x in v], dtype=float)


def _inf(v: Any) -> np.ndarray:
    return np.array([math.inf if x is None else x for x in v], dtype=float)


def _cdf(ax: Any, values: np.ndarray, **kw: Any) -> None:
    v = np.sort(values[np.isfinite(values)])
    n = values.size
    if v.size:
        ax.step(np.r_[0.0, v], np.r_[0.0, np.arange(1, v.size + 1) / n], where="post", **kw)


def plot_curves(res: dict[str, Any], task: str, path: Path, sim: str = "mujoco") -> Path:
    """Predicted Q(k), the hand-aware q_hand at k and measured Q_sim at k = c / s (c the task's
    fitted budget) for the best-Q and the best-epsilon grasp executed as planned; ``path``."""
    recs = [r for r in res["tasks"][task]["grasps"][sim] if r["executed_as_planned"]]
    st = res["statistics"][sim]["tasks"][task]
    c, k0 = st["fitted_budget_n"], res["tasks"][task]["k0"]
    force = res["fingertip_force_n"]
    fig = Figure(figsize=(8.0, 3.2), layout="constrained")
    FigureCanvasAgg(fig)
    axes = fig.subplots(1, 2, sharey=True)
    picks = []
    if recs:
        bq = max(recs, key=lambda r: (r["q"], -r["candidate_index"]))
        be = max(recs, key=lambda r: (r["epsilon"], -r["candidate_index"]))
        same = " (the same grasp)" if bq is be else ""
        picks = [("best Q", bq), ("best epsilon" + same, be)]
    for ax, (label, r) in zip(axes, picks):
        g = _inf(r["gauges"])
        s = _arr(r["breaking_scales"])
        gh = _inf(r["hand_gauges"])
        _cdf(ax, g, color="tab:blue", label="predicted Q(k)")
        if c is not None and math.isfinite(c):
            with np.errstate(divide="ignore"):
                _cdf(ax, np.where(s > 0, c / s, math.inf), color="tab:red", ls="--",
                     label="measured Q_sim(c / k)")  # fmt: skip
            _cdf(ax, c * gh / force, color="tab:green", ls=":", label="q_hand at k")
        ax.axvline(k0, color="k", lw=0.8, label=f"k0 = {k0:.2g} N")
        ax.set_title(
            f"{label}: candidate {r['candidate_index']}, Q {r['q']:.2f}, eps {r['epsilon']:.3g}, "
            f"rho {r['within_rho'] if r['within_rho'] is not None else math.nan:+.2f}",
            fontsize=7,
        )
        ax.set_xscale("log")
        ax.xaxis.set_major_formatter(FormatStrFormatter("%g"))
        ax.xaxis.set_minor_formatter(FormatStrFormatter(""))
        ax.set_xlabel("k (N)")
        ax.grid(alpha=0.3)
    if not picks:
        axes[0].text(
            0.5, 0.5, "no grasp executed as planned", ha="center", transform=axes[0].transAxes
        )
    axes[0].set_ylabel("share of the task wrenches")
    if axes[0].get_legend_handles_labels()[0]:
        axes[0].legend(fontsize=6, loc="lower right")
    fig.suptitle(
        f"{task.replace('_', ' ')} ({sim}), fitted c = {c if c else math.nan:.3g} N", fontsize=9
    )
    save_figure(fig, path, dpi=120)
    return path


def plot_scatter(res: dict[str, Any], path: Path, sim: str = "mujoco") -> Path:
    """s_i* against 1 / g(w_i) over every executed grasp by task (log-log), and Q_sim(s0) against
    Q(k0) per grasp; written to ``path``, which is returned."""
    fig = Figure(figsize=(9.0, 3.8), layout="constrained")
    FigureCanvasAgg(fig)
    left, right = fig.subplots(1, 2)
    for task, t in res["tasks"].items():
        recs = [r for r in t["grasps"][sim] if r["executed_as_planned"]]
        if not recs:
            continue
        g = np.concatenate([_inf(r["gauges"]) for r in recs])
        s = np.concatenate([_arr(r["breaking_scales"]) for r in recs])
        ok = np.isfinite(g) & (g > 0) & np.isfinite(s) & (s > 0)
        (line,) = left.loglog(
            1.0 / g[ok], s[ok], ".", ms=3, alpha=0.5, label=task.replace("_", " ")
        )
        at = [r["at_s0"] for r in recs if "at_s0" in r]
        right.plot([a["q"] for a in at], [a["q_sim"] for a in at], "o", ms=4, alpha=0.7,
                   color=line.get_color(), label=task.replace("_", " "))  # fmt: skip
    left.set_xlabel("1 / g(w_i) (1/N)")
    left.set_ylabel("breaking scale s_i*")
    left.set_title("every wrench of every grasp", fontsize=8)
    left.grid(alpha=0.3, which="both")
    left.legend(fontsize=6)
    right.plot([0, 1], [0, 1], color="k", lw=0.6)
    right.set_xlabel("predicted Q(k0)")
    right.set_ylabel("measured Q_sim(s0), s0 = c / k0")
    right.set_title("across grasps", fontsize=8)
    right.set_xlim(-0.05, 1.05)
    right.set_ylim(-0.05, 1.05)
    right.grid(alpha=0.3)
    save_figure(fig, path, dpi=120)
    return path
