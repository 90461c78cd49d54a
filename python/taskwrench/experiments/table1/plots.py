"""The figures of Table 1: success rates beside the paper's, the correlation study, and the
planner-execution consistency."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from taskwrench.experiments.table1.config import PAPER, PAPER_OVERALL, SLIP_DEG, SLIP_MM, TASKS
from taskwrench.io import save_figure

__all__ = ["plot_consistency", "plot_correlation", "plot_rates"]


def plot_rates(res: dict[str, Any], path: Path) -> Path:
    """Success rates of both arms per task and overall, per simulator (bars), beside the
    paper's real-robot rates (markers); written to ``path``, which is returned."""
    sims = res["simulators"]
    fig = Figure(figsize=(6.4 + 1.6 * (len(sims) - 1), 3.6), layout="constrained")
    FigureCanvasAgg(fig)
    ax = fig.add_subplot()
    names = [*TASKS, "overall"]
    x = np.arange(len(names))
    width = 0.8 / (2 * len(sims))
    colours = {
        ("bullet", "coverage"): "tab:blue",
        ("bullet", "epsilon"): "tab:orange",
        ("mujoco", "coverage"): "tab:green",
        ("mujoco", "epsilon"): "tab:red",
    }
    k = 0
    for sim in sims:
        for arm in ("coverage", "epsilon"):
            rates = [res["tasks"][t]["cells"][sim][arm]["success_rate"] for t in TASKS] + [
                res["overall"][sim][f"{arm}_rate"]
            ]
            dx = -0.4 + width * (k + 0.5)
            bars = ax.bar(
                x + dx,
                100 * np.array(rates),
                width,
                color=colours[(sim, arm)],
                label=f"{arm} arm, {sim}",
            )
            ax.bar_label(bars, fmt="%.0f", fontsize=6, padding=1)
            k += 1
    pc = [PAPER[t][0] for t in TASKS] + [PAPER_OVERALL[0]]
    pe = [PAPER[t][1] for t in TASKS] + [PAPER_OVERALL[1]]
    ax.plot(x - 0.1, 100 * np.array(pc), "kv", ms=6, label="paper, coverage (real robot)")
    ax.plot(x + 0.1, 100 * np.array(pe), "k^", ms=6, mfc="none", label="paper, epsilon")
    ax.set_xticks(x, [n.replace("_", " ") for n in names])
    ax.set_ylabel("success rate (%)")
    ax.set_ylim(0, 115)
    ax.set_title(
        f"Table 1 in simulation: {res['sizes']['trials']} trials per cell, "
        f"slip {SLIP_MM:g} mm / {SLIP_DEG:g} deg",
        fontsize=9,
    )
    ax.legend(fontsize=6, loc="upper left", ncol=3)
    ax.grid(axis="y", alpha=0.3)
    save_figure(fig, path, dpi=120)
    return path


def plot_correlation(res: dict[str, Any], path: Path) -> Path:
    """Per simulator: success against Q per correlation grasp, and the rank correlations
    with their bootstrap 95 % intervals; written to ``path``, which is returned."""
    sims = res["simulators"]
    fig = Figure(figsize=(8.0, 3.2 * len(sims)), layout="constrained")
    FigureCanvasAgg(fig)
    axes = np.atleast_2d(fig.subplots(len(sims), 2))
    scopes = ["pooled", *TASKS]
    for r, sim in enumerate(sims):
        # Left: success against Q per grasp; right: the rank correlations with their intervals.
        ax = axes[r, 0]
        for i, t in enumerate(TASKS):
            rows = [g for g in res["tasks"][t]["correlation_grasps"] if sim in g["success_rate"]]
            ax.plot(
                [g["q"] for g in rows],
                [100 * g["success_rate"][sim] + (i - 1) * 1.5 for g in rows],
                "o",
                ms=4,
                alpha=0.7,
                label=t.replace("_", " "),
            )
        ax.set_xlabel("task coverage Q(k0)")
        ax.set_ylabel(f"success, {sim} (%)")
        ax.set_ylim(-5, 105)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
        ax = axes[r, 1]
        for j, (key, label, colour) in enumerate(
            (
                ("q", "rho(Q, success)", "tab:blue"),
                ("epsilon", "rho(epsilon, success)", "tab:orange"),
                ("partial_q_given_epsilon", "partial rho(Q | epsilon)", "tab:green"),
            )
        ):
            for i, scope in enumerate(scopes):
                c = (
                    res["correlation"][sim]["pooled"]
                    if scope == "pooled"
                    else res["correlation"][sim]["tasks"][scope]
                )[key]
                if c["rho"] is None:
                    continue
                y = i + (j - 1) * 0.22
                err = None
                if c["ci"] is not None:
                    # A percentile interval need not contain the estimate: clip at 0.
                    err = [[max(0.0, c["rho"] - c["ci"][0])], [max(0.0, c["ci"][1] - c["rho"])]]
                ax.errorbar(
                    c["rho"],
                    y,
                    xerr=err,
                    fmt="o",
                    color=colour,
                    ms=4,
                    capsize=2,
                    label=label if i == 0 else None,
                )
        ax.axvline(0, color="k", lw=0.8)
        ax.set_yticks(range(len(scopes)), [s.replace("_", " ") for s in scopes])
        ax.set_xlim(-1.05, 1.05)
        ax.set_xlabel(f"Spearman rho with 95 % bootstrap interval ({sim})")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=6, loc="lower right")
    save_figure(fig, path, dpi=120)
    return path


def plot_consistency(res: dict[str, Any], path: Path) -> Path:
    """Share of the consistency trials that survived settling, per task and simulator;
    written to ``path``, which is returned."""
    sims = res["simulators"]
    fig = Figure(figsize=(5.6, 3.2), layout="constrained")
    FigureCanvasAgg(fig)
    ax = fig.add_subplot()
    names = [*TASKS, "all"]
    x = np.arange(len(names))
    w = 0.8 / len(sims)
    for k, sim in enumerate(sims):
        vals = [res["tasks"][t]["consistency"][sim]["settle_survival"] for t in TASKS] + [
            res["consistency"][sim]["settle_survival"]
        ]
        bars = ax.bar(x - 0.4 + w * (k + 0.5), 100 * np.array(vals), w, label=sim)
        ax.bar_label(bars, fmt="%.0f", fontsize=7, padding=1)
    ax.axhline(90, color="k", ls="--", lw=0.8, label="target 90 %")
    ax.set_xticks(x, [n.replace("_", " ") for n in names])
    ax.set_ylabel("trials surviving settle (%)")
    ax.set_ylim(0, 110)
    ax.set_title("Planner-execution consistency: top-5 force-closure grasps", fontsize=9)
    ax.legend(fontsize=7, loc="lower left")
    save_figure(fig, path, dpi=120)
    return path
