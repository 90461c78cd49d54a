"""``report.html``: the sweep's table and plots in one self-contained file (PNG images inline).

Plots: Q(k0) against epsilon of every unit's best grasp, one panel per pair, a colour per hand
and a marker per objective (the paper's point: coverage and epsilon disagree); and the objective
comparison, the best grasp's Q(k0), epsilon and (when validated) success rate under each
objective, per pair and hand, averaged over seeds, frictions and forces with their range.
"""

from __future__ import annotations

import base64
import html
import io
import math
from pathlib import Path
from typing import Any

from taskwrench.io import atomic_write

__all__ = ["write_report"]

TABLE_COLUMNS = (
    "pair_name",
    "hand",
    "objective",
    "seed",
    "friction",
    "f_max",
    "status",
    "q",
    "k",
    "epsilon",
    "k_m",
    "force_closure",
    "n_contacts",
    "valid",
    "candidates",
    "success_rate",
    "wall_seconds",
    "unit_id",
)
MARKERS = ("o", "s", "^", "D", "v", "P")


def _png(fig: Any) -> str:
    buf = io.BytesIO()
    # Fixed margins (no tight layout, no tight bbox): the figure is drawn once, and drawing is
    # most of the report's time.
    fig.savefig(buf, format="png", dpi=90)
    return base64.b64encode(buf.getvalue()).decode("ascii")


def _grid(n: int) -> tuple[int, int]:
    cols = min(n, 4)
    return math.ceil(n / cols), cols


def _q_epsilon(done: Any, top: dict[str, list[tuple[float, float]]]) -> str:
    from matplotlib.figure import Figure

    pairs = list(dict.fromkeys(done["pair_name"]))
    hands = list(dict.fromkeys(done["hand"]))
    objectives = list(dict.fromkeys(done["objective"]))
    rows, cols = _grid(len(pairs))
    height = 2.8 * rows + 0.5
    fig = Figure(figsize=(3.2 * cols, height))
    axes = fig.subplots(rows, cols, squeeze=False)
    colours = {h: f"C{i}" for i, h in enumerate(hands)}
    markers = {o: MARKERS[i % len(MARKERS)] for i, o in enumerate(objectives)}
    for ax, pair in zip(axes.flat, pairs):
        sub = done[done["pair_name"] == pair]
        for (hand, objective), group in sub.groupby(["hand", "objective"], sort=False):
            kept = [g for uid in group["unit_id"] for g in top.get(uid, [])[1:]]
            if kept:
                ax.scatter(
                    [e for _, e in kept],
                    [q for q, _ in kept],
                    c=colours[hand],
                    marker=markers[objective],
                    s=8,
                    alpha=0.35,
                )
            ax.scatter(
                group["epsilon"],
                group["q"],
                c=colours[hand],
                marker=markers[objective],
                label=f"{hand}, {objective}",
                s=28,
            )
        ax.set_title(pair, fontsize=9)
        ax.set_xlabel("epsilon (L1, scaled)", fontsize=8)
        ax.set_ylabel("Q(k0)", fontsize=8)
        ax.tick_params(labelsize=7)
        ax.set_ylim(-0.02, 1.02)
    for ax in list(axes.flat)[len(pairs) :]:
        ax.set_visible(False)
    handles, labels = axes.flat[0].get_legend_handles_labels()
    for ax in list(axes.flat)[1 : len(pairs)]:
        for h, label in zip(*ax.get_legend_handles_labels()):
            if label not in labels:
                handles.append(h)
                labels.append(label)
    fig.legend(
        handles,
        labels,
        loc="upper center",
        ncol=min(len(labels), 4),
        fontsize=8,
        bbox_to_anchor=(0.5, 1.0),
    )
    fig.subplots_adjust(
        left=0.07, right=0.98, bottom=0.5 / height, top=1 - 0.65 / height, wspace=0.3, hspace=0.5
    )
    return _png(fig)


def _objectives(done: Any) -> str:
    from matplotlib.figure import Figure

    metrics = [("q", "best grasp's Q(k0)"), ("epsilon", "best grasp's epsilon")]
    if done["success_rate"].notna().any():
        metrics.append(("success_rate", "success rate (simulated)"))
    groups = list(dict.fromkeys(zip(done["pair_name"], done["hand"])))
    objectives = list(dict.fromkeys(done["objective"]))
    width = 0.8 / len(objectives)
    height = 2.9 * len(metrics)
    fig = Figure(figsize=(max(6.0, 0.9 * len(groups) + 2), height))
    axes = fig.subplots(len(metrics), 1, squeeze=False)[:, 0]
    for ax, (column, title) in zip(axes, metrics):
        for j, objective in enumerate(objectives):
            means, lo, hi = [], [], []
            for pair, hand in groups:
                values = done[
                    (done["pair_name"] == pair)
                    & (done["hand"] == hand)
                    & (done["objective"] == objective)
                ][column].dropna()
                m = float(values.mean()) if len(values) else math.nan
                means.append(m)
                lo.append(m - float(values.min()) if len(values) else 0.0)
                hi.append(float(values.max()) - m if len(values) else 0.0)
            x = [i + (j - (len(objectives) - 1) / 2) * width for i in range(len(groups))]
            ax.bar(x, means, width, yerr=[lo, hi], label=objective, color=f"C{j}", capsize=2)
        ax.set_ylabel(title, fontsize=8)
        ax.set_xticks(range(len(groups)))
        ax.set_xticklabels([f"{p}\n{h}" for p, h in groups], fontsize=7, rotation=30, ha="right")
        ax.tick_params(axis="y", labelsize=7)
    axes[0].legend(title="planned for", fontsize=8, title_fontsize=8)
    fig.subplots_adjust(left=0.08, right=0.99, bottom=0.9 / height, top=0.97, hspace=0.9)
    return _png(fig)


def _cell(value: Any) -> str:
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return ""
    if isinstance(value, float):
        return f"{value:.4g}"
    return html.escape(str(value))


def write_report(
    frame: Any,
    path: Path,
    title: str,
    note: str = "",
    top: dict[str, list[tuple[float, float]]] | None = None,
) -> Path:
    """Write the sweep report.

    Parameters
    ----------
    frame : pandas.DataFrame
        The results table (``results.parquet``).
    path : Path
        The HTML file, written atomically (:func:`taskwrench.io.atomic_write`).
    title : str
        The spec's name.
    note : str
        A line under the title (how many units finished, failed, were cancelled).
    top : dict, optional
        Unit id -> (Q(k0), epsilon) of each grasp the unit kept, best first: the ones after the
        best are drawn small and faint beside it.
    """
    done = frame[frame["status"] == "done"]
    failed = frame[frame["status"] == "failed"]
    parts = [
        "<!DOCTYPE html><html><head><meta charset='utf-8'>",
        f"<title>taskwrench sweep: {html.escape(title)}</title>",
        "<style>body{font-family:sans-serif;margin:1.5em}table{border-collapse:collapse;"
        "font-size:12px}td,th{border:1px solid #ccc;padding:2px 6px;text-align:right}"
        "tr.failed td{background:#fdd}img{max-width:100%}</style></head><body>",
        f"<h1>Sweep: {html.escape(title)}</h1><p>{html.escape(note)}</p>",
    ]
    if len(done):
        parts.append(
            "<h2>Q(k0) against epsilon (best grasp of each unit; small: its other top grasps)</h2>"
        )
        parts.append(
            f"<img alt='Q against epsilon' src='data:image/png;base64,{_q_epsilon(done, top or {})}'>"
        )
        parts.append("<h2>Objectives compared (mean over seeds and settings, bars: range)</h2>")
        parts.append(f"<img alt='objectives' src='data:image/png;base64,{_objectives(done)}'>")
    if len(failed):
        parts.append(f"<h2>Failed units ({len(failed)})</h2><ul>")
        for _, row in failed.iterrows():
            parts.append(
                f"<li><code>{html.escape(row['unit_id'])}</code> {html.escape(row['pair_name'])}, "
                f"{html.escape(row['hand'])}, {html.escape(row['objective'])}, seed {row['seed']}: "
                f"{html.escape(str(row['error']))}</li>"
            )
        parts.append("</ul>")
    parts.append("<h2>Units</h2><table><tr>")
    parts.extend(f"<th>{c}</th>" for c in TABLE_COLUMNS)
    parts.append("</tr>")
    for _, row in frame.iterrows():
        cls = " class='failed'" if row["status"] == "failed" else ""
        cells = "".join(f"<td>{_cell(row[c])}</td>" for c in TABLE_COLUMNS)
        parts.append(f"<tr{cls}>{cells}</tr>")
    parts.append("</table></body></html>\n")
    return atomic_write(path, "".join(parts))
