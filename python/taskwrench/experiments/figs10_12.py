"""Figs. 10-12 (paper sec. 3.1): pencil writing, knife cutting, butter spreading, hammer striking.

Per task: the recorded TWC projected on the force and torque planes (Figs. 10-12 (a-c)); one
seeded search with the Barrett (and with the Shadow hand on the hammer, as the paper does) on
every recorded demonstration; the coverage-optimal grasp and a contrasting one (the
epsilon-optimal grasp, or the worst valid grasp when both objectives pick the same) drawn; the
Q-k curves of the best, the epsilon-optimal and the worst grasp with k0 by eq. 10 marked.

Where the best grasp sits: the paper finds the better pencil grasp near the tip and the better
hammer grasps near the head. Each tool has an axis and a working end (pencil: -z, the tip; knife:
+x, the blade's point; hammer: +x, the head); the numbers give the thumb site's and the contacts'
distance from that end, and the Spearman rank correlation, over every valid grasp, between Q(k0)
and that distance (negative: grasps nearer the working end cover more).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from taskwrench.experiments.common import (
    Advance,
    figure,
    fmt,
    grasp_numbers,
    load_task,
    plan_task,
    search_numbers,
    search_timing,
    start_run,
    table,
    timed,
    write_json,
)
from taskwrench.experiments.table1 import spearman
from taskwrench.planning import load_hand, plot_grasp, plot_q_k, rerank
from taskwrench.twc.plotting import plot_projections

__all__ = ["RUNS", "WORKING_END", "run", "steps"]

# (task, hand) pairs, in the paper's order: Fig. 10 pencil, Fig. 11 knife, Fig. 12 hammer.
RUNS = (
    ("pencil_writing", "barrett"),
    ("knife_cutting", "barrett"),
    ("butter_spreading", "barrett"),
    ("hammer_striking", "barrett"),
    ("hammer_striking", "shadow"),
)
# Tool axis (object-frame index) and the sign of its working end (demos/tasks.py frames).
WORKING_END = {"pencil": (2, -1, "tip"), "knife": (0, +1, "blade point"), "hammer": (0, +1, "head")}
FIGURE = {
    "pencil_writing": "Fig. 10",
    "knife_cutting": "Fig. 11",
    "butter_spreading": "Fig. 11",
    "hammer_striking": "Fig. 12",
}


def steps(quick: bool) -> int:
    """Progress steps of :func:`run`: plan and draw per (task, hand)."""
    return 2 * len(RUNS)


def _placement(g: Any, obj: Any, tool: str) -> dict[str, Any]:
    """Where a grasp sits along the tool: distances (m) from the working end."""
    axis, sign, end_name = WORKING_END[tool]
    v = np.asarray(obj.mesh.vertices)[:, axis]
    end = v.max() if sign > 0 else v.min()
    length = float(np.ptp(v))
    thumb = float(abs(g.thumb_site[axis] - end))
    contacts = float(abs(np.mean(g.contact_points[:, axis]) - end))
    return {
        "axis": "xyz"[axis],
        "working_end": end_name,
        "tool_length_m": length,
        "thumb_from_end_m": thumb,
        "contacts_from_end_m": contacts,
        "thumb_fraction": thumb / length,
        "contacts_fraction": contacts / length,
    }


def run(
    out_dir: str | Path, quick: bool = False, seed: int = 0, *, advance: Advance | None = None
) -> dict[str, Any]:
    """Figs. 10-12; writes ``figs10_12.json`` and per task ``figs10_12_<task>_projections.png``,
    per (task, hand) ``..._<hand>_{grasp_best,grasp_contrast,q_k}.png`` into ``out_dir``.

    Parameters
    ----------
    out_dir : path
    quick : bool
        Small search grid.
    seed : int >= 0
        Seed of the candidate subset.
    advance : callable(str), optional
        Called after each of the :func:`steps` steps.

    Returns
    -------
    dict
        The JSON document: ``results["<task>/<hand>"]`` with k0, the shown grasps' Q(k0),
        epsilon, k_m and placement, the search counts and the Q-versus-distance correlation.
    """
    out, advance, settings, doc = start_run("figs10_12", out_dir, quick, seed, advance)
    timing = doc["timing"]
    hands: dict[str, Any] = {}
    results: dict[str, Any] = {}
    drawn: set[str] = set()
    for task, hand_name in RUNS:
        hand = hands.setdefault(hand_name, load_hand(hand_name))
        obj, twc, spec = load_task(task)
        name = task.replace("_", " ")
        if task not in drawn:
            path = out / f"figs10_12_{task}_projections.png"
            with timed(timing, f"{task}: projections"):
                plot_projections(
                    twc,
                    path=path,
                    seed=seed,
                    title=f"{FIGURE[task]}: {name}, {len(twc)} disturbances",
                )
            figure(
                doc,
                path,
                f"{FIGURE[task]} (a-c): {name} TWC, force planes (top) and torque "
                "planes (bottom), object frame about the COM, gravity included.",
            )
            drawn.add(task)
        with timed(timing, f"{task}/{hand_name}: plan"):
            result = plan_task(hand, obj, twc, settings, seed)
        advance(f"figs10_12 {task}/{hand_name}: planned")
        by_q = rerank(result, "coverage")
        best, worst = by_q.grasps[0], by_q.grasps[-1]
        eps = rerank(result, "epsilon").best
        contrast, contrast_name = (
            (eps, "epsilon-optimal")
            if (eps.candidate_index != best.candidate_index)
            else (worst, "worst valid")
        )
        distances = [_placement(g, obj, spec.tool)["thumb_from_end_m"] for g in by_q.grasps]
        key = f"{task}/{hand_name}"
        results[key] = {
            "task": task,
            "hand": hand.name,
            "object": spec.tool,
            "k0": float(result.k),
            "paper_k": spec.paper_force,
            "max_force_N": float(np.linalg.norm(twc.forces, axis=1).max()),
            "search": search_numbers(result),
            "best": {**grasp_numbers(best), **_placement(best, obj, spec.tool)},
            "contrast": {
                **grasp_numbers(contrast),
                **_placement(contrast, obj, spec.tool),
                "kind": contrast_name,
            },
            "epsilon_optimal": {**grasp_numbers(eps), **_placement(eps, obj, spec.tool)},
            "worst": {**grasp_numbers(worst), **_placement(worst, obj, spec.tool)},
            "q_vs_thumb_distance": spearman([g.q for g in by_q.grasps], distances),
        }
        doc["timing"][f"{key}: search"] = search_timing(result)
        stem = f"figs10_12_{task}_{hand_name}"
        with timed(timing, f"{key}: figures"):
            for which, g, label in (
                ("best", best, "coverage-optimal"),
                ("contrast", contrast, contrast_name),
            ):
                path = out / f"{stem}_grasp_{which}.png"
                plot_grasp(
                    g,
                    hand,
                    obj,
                    path,
                    title=f"{name}, {hand_name}: {label}, Q(k0) = {g.q:.3f}, eps = {g.epsilon:.3f}",
                )
                figure(
                    doc,
                    path,
                    f"{FIGURE[task]}: {name}, the {label} {hand_name} grasp "
                    f"(thumb {1000 * _placement(g, obj, spec.tool)['thumb_from_end_m']:.0f} mm "
                    f"from the {WORKING_END[spec.tool][2]}).",
                )
            shown, labels = [best], [f"coverage-optimal: Q(k0) = {best.q:.3f}"]
            for g, label in ((eps, "epsilon-optimal"), (worst, "worst valid")):
                if all(g.candidate_index != s.candidate_index for s in shown):
                    shown.append(g)
                    labels.append(f"{label}: Q(k0) = {g.q:.3f}")
            path = out / f"{stem}_q_k.png"
            plot_q_k(
                shown,
                path,
                labels=labels,
                title=f"{FIGURE[task]}: {name}, {hand_name}: Q-k curves, k0 by eq. 10",
            )
            figure(
                doc,
                path,
                f"{FIGURE[task]}: {name}, {hand_name}: Q-k curves of the "
                "coverage-optimal, epsilon-optimal and worst valid grasps (dashed: k0).",
            )
        advance(f"figs10_12 {key}: figures")
    doc["results"] = results
    rows = []
    for r in results.values():
        for which in ("best", "contrast"):
            g = r[which]
            label = "coverage-optimal" if which == "best" else g["kind"]
            rows.append(
                [
                    r["task"].replace("_", " "),
                    r["hand"],
                    fmt(r["k0"], 2),
                    fmt(r["paper_k"], 2),
                    label,
                    fmt(g["q"]),
                    fmt(g["epsilon"], 4),
                    fmt(g["k_m"], 2),
                    f"{1000 * g['thumb_from_end_m']:.0f}",
                    f"{1000 * g['contacts_from_end_m']:.0f}",
                ]
            )
    table(
        doc,
        "Figs. 10-12: k0 (eq. 10) and the shown grasps; distances from the tool's working "
        "end (pencil tip, knife point, hammer head)",
        [
            "task",
            "hand",
            "k0 (N)",
            "paper k (N)",
            "grasp",
            "Q(k0)",
            "epsilon",
            "k_m (N)",
            "thumb from end (mm)",
            "contacts from end (mm)",
        ],
        rows,
    )
    # Search times are in the report's timing table: this one holds only reproducible numbers.
    table(
        doc,
        "Searches: counts, and whether grasps nearer the working end cover more "
        "(Spearman over every valid grasp)",
        ["task", "hand", "candidates", "valid", "rho(Q, thumb distance)", "p"],
        [
            [
                r["task"].replace("_", " "),
                r["hand"],
                str(r["search"]["candidates"]),
                str(r["search"]["valid"]),
                fmt(r["q_vs_thumb_distance"]["rho"], 2)
                if r["q_vs_thumb_distance"]["rho"] is not None
                else r["q_vs_thumb_distance"]["note"],
                fmt(r["q_vs_thumb_distance"]["p"], 3),
            ]
            for key, r in results.items()
        ],
    )
    write_json(doc, out / "figs10_12.json")
    return doc
