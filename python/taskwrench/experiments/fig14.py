"""Fig. 14 (paper sec. 3.2): the Q-optimal against the epsilon-optimal grasp on mouse sliding, plug
insertion and bulb screwing, Barrett hand.

Both grasps come from one seeded search on the task's planning demonstrations (the same search
and split as :mod:`~taskwrench.experiments.table1`, so these are the grasps Table 1 executes).
For each: Q(k0) (eq. 9, k0 by eq. 10), epsilon and k_m; the TWC projections coloured by coverage
at k0 (blue covered, red not); the Q-k curves of the two grasps; and a picture of each grasp.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from taskwrench.experiments.common import (
    Advance,
    HeldOutPlan,
    figure,
    fmt,
    grasp_numbers,
    plan_held_out,
    search_numbers,
    start_run,
    table,
    timed,
    write_json,
)
from taskwrench.planning import load_hand, plot_grasp, plot_q_k, rerank
from taskwrench.twc.plotting import plot_coverage

__all__ = ["TASKS", "run", "steps"]

TASKS = ("mouse_sliding", "plug_insertion", "bulb_screwing")


def steps(quick: bool) -> int:
    """Progress steps of :func:`run`: plan and draw per task."""
    return 2 * len(TASKS)


def run(
    out_dir: str | Path,
    quick: bool = False,
    seed: int = 0,
    *,
    advance: Advance | None = None,
    plans: dict[Any, HeldOutPlan] | None = None,
) -> dict[str, Any]:
    """Fig. 14; writes ``fig14.json`` and per task ``fig14_<task>_{coverage_q,coverage_eps,q_k,
    grasp_q,grasp_eps}.png`` into ``out_dir``.

    Parameters
    ----------
    out_dir : path
    quick : bool
        Small search grid.
    seed : int >= 0
        Seed of the candidate subset.
    advance : callable(str), optional
        Called after each of the :func:`steps` steps.
    plans : dict, optional
        Searches shared with other experiments (see :func:`common.plan_held_out`).

    Returns
    -------
    dict
        The JSON document (``results`` per task: k0, both grasps' metrics, their coverage of the
        held-out demonstration at k0, the search counts).
    """
    out, advance, settings, doc = start_run("fig14", out_dir, quick, seed, advance)
    timing = doc["timing"]
    hand = load_hand("barrett")
    results: dict[str, Any] = {}
    for task in TASKS:
        with timed(timing, f"{task}: plan"):
            p = plan_held_out(hand, task, settings, seed, plans)
        obj, spec, planning_twc, held = p.obj, p.spec, p.planning_twc, p.held
        plan_labels, held_label, result = p.plan_labels, p.held_label, p.result
        advance(f"fig14 {task}: planned")
        gq = rerank(result, "coverage").best
        ge = rerank(result, "epsilon").best
        name = task.replace("_", " ")
        entry: dict[str, Any] = {
            "object": spec.tool,
            "k0": float(result.k),
            "paper_k": spec.paper_force,
            "planning_demonstrations": plan_labels,
            "held_out_demonstration": held_label,
            "search": search_numbers(result),
            "same_grasp": gq.candidate_index == ge.candidate_index,
        }
        with timed(timing, f"{task}: figures"):
            for key, g, label in (
                ("q_optimal", gq, "Q-optimal"),
                ("epsilon_optimal", ge, "epsilon-optimal"),
            ):
                gws = g.wrench_space()
                entry[key] = {
                    **grasp_numbers(g),
                    "q_held_out": float(gws.coverage(held.disturbances, g.k)),
                }
                short = "q" if key == "q_optimal" else "eps"
                plot_coverage(
                    planning_twc,
                    gws,
                    g.k,
                    out / f"fig14_{task}_coverage_{short}.png",
                    title=f"{name}, {label} grasp (blue covered at k0, red not)",
                )
                figure(
                    doc,
                    out / f"fig14_{task}_coverage_{short}.png",
                    f"{name}: TWC of the planning demonstrations coloured by the {label} "
                    f"grasp's coverage at k0 = {g.k:.2f} N (Q = {g.q:.3f}, epsilon = "
                    f"{g.epsilon:.4f}).",
                )
                path = out / f"fig14_{task}_grasp_{short}.png"
                plot_grasp(
                    g,
                    hand,
                    obj,
                    path,
                    title=f"{name}: {label}, Q = {g.q:.3f}, eps = {g.epsilon:.3f}",
                )
                figure(
                    doc,
                    path,
                    f"{name}: the {label} Barrett grasp (contacts red, thumb site green).",
                )
            path = out / f"fig14_{task}_q_k.png"
            plot_q_k(
                [gq, ge],
                path,
                labels=[
                    f"Q-optimal: Q(k0) = {gq.q:.3f}, eps = {gq.epsilon:.3f}",
                    f"epsilon-optimal: Q(k0) = {ge.q:.3f}, eps = {ge.epsilon:.3f}",
                ],
                title=f"{name}: Q-k curves, k0 by eq. 10",
            )
            figure(
                doc,
                path,
                f"{name}: Q-k curves of the Q-optimal and the epsilon-optimal grasp "
                "(dashed: k0, eq. 10).",
            )
        advance(f"fig14 {task}: figures")
        results[task] = entry
    doc["results"] = results
    rows = []
    for task, r in results.items():
        for key, label in (("q_optimal", "Q-optimal"), ("epsilon_optimal", "epsilon-optimal")):
            g = r[key]
            rows.append(
                [
                    task.replace("_", " "),
                    fmt(r["k0"], 2),
                    fmt(r["paper_k"], 1),
                    label,
                    fmt(g["q"]),
                    fmt(g["q_held_out"]),
                    fmt(g["epsilon"], 4),
                    fmt(g["k_m"], 2),
                    fmt(g["force_closure"]),
                    str(g["n_contacts"]),
                ]
            )
    table(
        doc,
        "Fig. 14: Q-optimal against epsilon-optimal grasps (Barrett). Q on the planning "
        "demonstrations and on the held-out one, both at k0",
        [
            "task",
            "k0 (N)",
            "paper k (N)",
            "grasp",
            "Q(k0)",
            "Q(k0) held out",
            "epsilon",
            "k_m (N)",
            "force closure",
            "contacts",
        ],
        rows,
    )
    write_json(doc, out / "fig14.json")
    return doc
