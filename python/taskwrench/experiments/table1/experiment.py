"""The run of Table 1: plan each task once, take the two arms, execute them with the consistency
and correlation grasps in each simulator, then gather the numbers, tables and figures."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from taskwrench import _core
from taskwrench.experiments.common import (
    Advance,
    HeldOutPlan,
    figure,
    grasp_numbers,
    plan_held_out,
    search_numbers,
    search_timing,
    start_run,
    timed,
    write_json,
)
from taskwrench.experiments.table1.config import (
    PAPER,
    PAPER_OVERALL,
    ROBUST_SAMPLES,
    SIZES,
    SLIP_DEG,
    SLIP_MM,
    TASKS,
)
from taskwrench.experiments.table1.diagnosis import (
    drop_counts,
    lost_before_disturbance,
    settle_drops,
    why_dropped,
)
from taskwrench.experiments.table1.interpretation import interpretation
from taskwrench.experiments.table1.plots import plot_consistency, plot_correlation, plot_rates
from taskwrench.experiments.table1.stats import cell, correlations, failures, overall
from taskwrench.experiments.table1.tables import add_tables
from taskwrench.planning import load_hand, rerank
from taskwrench.simulators import SIMULATORS, check_simulator
from taskwrench.simulators.agreement import compare
from taskwrench.validation import validate

__all__ = ["arms", "execute_arms", "robust_arms", "run", "steps"]


def steps(quick: bool) -> int:
    """Progress steps of :func:`run`: plan and execute per task, then the figures."""
    return 2 * len(TASKS) + 1


def _two_arms(by_q: list[Any], by_e: list[Any], q_of: str) -> tuple[Any, Any, bool]:
    """(the first of ``by_q``, the epsilon arm, whether it is also the first of ``by_e``): when
    one grasp is best by both, the epsilon arm is the first of ``by_e`` with a lower ``q_of``
    score (attribute name) than the Q arm's, so the two arms are always different grasps."""
    gq, ge = by_q[0], by_e[0]
    same = gq.candidate_index == ge.candidate_index
    if same:
        best = getattr(gq, q_of)
        lower = [
            g for g in by_e if getattr(g, q_of) < best and g.candidate_index != gq.candidate_index
        ]
        if lower:
            ge = lower[0]
    return gq, ge, same


def arms(result: Any) -> tuple[Any, Any, bool]:
    """(best-Q grasp, the epsilon arm, whether one grasp was best by both) of a search: when one
    grasp is best by both, the epsilon arm is the best-epsilon grasp of lower Q."""
    return _two_arms(rerank(result, "coverage").grasps, rerank(result, "epsilon").grasps, "q")


def robust_arms(result: Any) -> tuple[Any, Any, bool]:
    """(best grasp by robust_q, the robust epsilon arm, whether one grasp was best by both) of a
    robust search (``common.plan_task(..., robust_samples=N)``); when one grasp is best by both,
    the epsilon arm is the best grasp by robust_epsilon of lower robust_q (as :func:`arms`)."""
    return _two_arms(result.top_by("robust_q"), result.top_by("robust_epsilon"), "robust_q")


def robust_numbers(g: Any) -> dict[str, Any]:
    """:func:`common.grasp_numbers` and the grasp's robust scores."""
    return {
        **grasp_numbers(g),
        "robust_samples": int(g.robust_samples),
        "robust_q": float(g.robust_q),
        "robust_q_p10": float(g.robust_q_p10),
        "robust_fc": float(g.robust_fc),
        "robust_epsilon": float(g.robust_epsilon),
    }


def execute_arms(
    hand: Any,
    obj: Any,
    grasps: list[Any],
    sequence: Any,
    sims: list[str],
    trials: int,
    run_kw: dict[str, Any],
) -> tuple[dict[str, Any], dict[str, Any]]:
    """The Table 1 cells of one task: the two arms ``grasps`` = [best-Q, epsilon arm] executed
    ``trials`` times under ``sequence`` in each simulator of ``sims``.

    ``run_kw`` goes to :func:`taskwrench.validation.validate` as it is (seed, slip thresholds,
    threads, and any execution option: the coverage study passes ``backdrivable=True`` for the
    force-limited hand).

    Returns
    -------
    (cells, runs)
        ``cells[sim]`` = {"coverage": cell, "epsilon": cell} (:func:`stats.cell`);
        ``runs[sim]`` the validation result.
    """
    cells: dict[str, Any] = {}
    runs: dict[str, Any] = {}
    for sim in sims:
        v = validate(hand, obj, grasps, sequence, trials=trials, simulator=sim, **run_kw)
        runs[sim] = v
        cells[sim] = {"coverage": cell(v.grasps[0]), "epsilon": cell(v.grasps[1])}
    return cells, runs


def spread_in_q(grasps: list[Any], n: int) -> list[Any]:
    """n grasps evenly spaced in the Q ranking (lowest to highest), each once."""
    by_q = sorted(grasps, key=lambda g: (g.q, g.candidate_index))
    if len(by_q) <= n:
        return by_q
    idx = sorted({int(round(i)) for i in np.linspace(0, len(by_q) - 1, n)})
    return [by_q[i] for i in idx]


def run(
    out_dir: str | Path,
    quick: bool = False,
    seed: int = 0,
    *,
    advance: Advance | None = None,
    plans: dict[Any, HeldOutPlan] | None = None,
    simulator: str = "both",
) -> dict[str, Any]:
    """Table 1 in simulation; writes ``table1.json``, ``table1_rates.png``,
    ``table1_correlation.png`` and ``table1_consistency.png`` into ``out_dir``.

    Parameters
    ----------
    out_dir : path
        Created if missing.
    quick : bool
        Small grid, 3 trials per cell, short sequences (a smoke test, see :data:`SIZES`).
    seed : int >= 0
        Seed of the candidate subset, the execution perturbations and the bootstrap.
    advance : callable(str), optional
        Called after each of the :func:`steps` steps.
    plans : dict, optional
        Searches shared with other experiments (see :func:`common.plan_held_out`).
    simulator : {"both", "bullet", "mujoco"}
        Which simulators execute (default both, with their agreement).

    Returns
    -------
    dict
        The JSON document: ``results`` (per task, overall, consistency, correlation, agreement,
        interpretation), ``tables``, ``figures``, ``settings``, ``seed``, ``timing`` (wall
        seconds, the only part that is not reproducible).
    """
    sim_arg = check_simulator(simulator, allow_both=True)
    out, advance, settings, doc = start_run("table1", out_dir, quick, seed, advance)
    sims = list(SIMULATORS) if sim_arg == "both" else [sim_arg]
    sizes = SIZES[bool(quick)]
    doc["sizes"] = sizes.to_dict()
    timing = doc["timing"]
    hand = load_hand("barrett")
    tasks: dict[str, Any] = {}
    runs_t1: dict[str, list[Any]] = {s: [] for s in sims}
    run_kw = dict(
        seed=seed, slip_mm=SLIP_MM, slip_deg=SLIP_DEG, threads=settings.threads, progress=False
    )
    v = None
    for task in TASKS:
        with timed(timing, f"{task}: plan"):
            p = plan_held_out(hand, task, settings, seed, plans)
        obj, spec, held, result = p.obj, p.spec, p.held, p.result
        with timed(timing, f"{task}: plan (robust, {ROBUST_SAMPLES} perturbations)"):
            p_rob = plan_held_out(hand, task, settings, seed, plans, ROBUST_SAMPLES)
        advance(f"table1 {task}: planned")
        gq, ge, same = arms(result)
        rq, re_, same_r = robust_arms(p_rob.result)
        sequence = (
            held if settings.max_sequence is None else held.subset(slice(0, settings.max_sequence))
        )
        fc = [g for g in rerank(result, "coverage").grasps if g.force_closure]
        fc = fc[: sizes.consistency_grasps]
        spread = spread_in_q(list(result.grasps), sizes.correlation_grasps)
        bullet_ids = {
            g.candidate_index for g in spread_in_q(spread, sizes.bullet_correlation_grasps)
        }
        short = held.subset(slice(0, min(len(held), sizes.correlation_sequence)))
        cells: dict[str, Any] = {}
        robust_cells: dict[str, Any] = {}
        consistency: dict[str, Any] = {}
        corr_rates: dict[int, dict[str, float]] = {}
        corr_fail: dict[str, dict[str, int]] = {}
        for sim in sims:
            with timed(timing, f"{task}: execute ({sim})"):
                one, ran = execute_arms(hand, obj, [gq, ge], sequence, [sim], sizes.trials, run_kw)
                robust_one, _ = execute_arms(
                    hand, obj, [rq, re_], sequence, [sim], sizes.trials, run_kw
                )
                robust_cells.update(robust_one)
                v = ran[sim]
                runs_t1[sim].append(v)
                cells.update(one)
                if fc:
                    # Settling does not depend on the sequence: one sample keeps it short.
                    c = validate(
                        hand,
                        obj,
                        fc,
                        held.subset(slice(0, 1)),
                        trials=sizes.consistency_trials,
                        simulator=sim,
                        **run_kw,
                    )
                    trials = [t for g in c.grasps for t in g.trials]
                    # Survived settling: held through it (a closing failure never got there).
                    survived = sum(not lost_before_disturbance(t) for t in trials)
                    why = why_dropped(hand, obj, fc, c) if sim == "mujoco" else {}
                    consistency[sim] = {
                        "grasps": len(fc),
                        "trials": len(trials),
                        "survived": survived,
                        "settle_survival": survived / len(trials),
                        "drops": settle_drops(c, why),
                    }
                chosen = (
                    spread
                    if sim == "mujoco"
                    else [g for g in spread if g.candidate_index in bullet_ids]
                )
                cv = validate(
                    hand,
                    obj,
                    chosen,
                    short,
                    trials=sizes.correlation_trials,
                    simulator=sim,
                    **run_kw,
                )
                corr_fail[sim] = dict.fromkeys(_core.protocol.FAILURE_PHASES, 0)
                for g, gv in zip(chosen, cv.grasps):
                    corr_rates.setdefault(g.candidate_index, {})[sim] = float(gv.success_rate)
                    for k, n in failures(gv.trials).items():
                        corr_fail[sim][k] = corr_fail[sim].get(k, 0) + n
        advance(f"table1 {task}: executed")
        timing[f"{task}: search wall (planner)"] = search_timing(result)["wall_s"]
        rows = [{**grasp_numbers(g), "success_rate": corr_rates[g.candidate_index]} for g in spread]
        tasks[task] = {
            "object": spec.tool,
            "k0": float(result.k),
            "paper_k": spec.paper_force,
            "planning_demonstrations": p.plan_labels,
            "held_out_demonstration": p.held_label,
            "held_out_samples": len(sequence),
            "held_out_seconds": len(sequence) / float(v.sample_rate),
            "task_gravity": v.task_gravity,
            "search": search_numbers(result),
            "coverage": grasp_numbers(gq),
            "epsilon": grasp_numbers(ge),
            "same_grasp_by_both": same,
            "cells": cells,
            "robust": {
                "coverage": robust_numbers(rq),
                "epsilon": robust_numbers(re_),
                "same_grasp_by_both": same_r,
                "cells": robust_cells,
                "search": search_numbers(p_rob.result),
            },
            "consistency": consistency,
            "correlation_grasps": rows,
            "correlation_sequence_samples": len(short),
            "correlation_failures": corr_fail,
            "trial_seeds": [int(t.seed) for t in v.grasps[0].trials],
        }
    n = sizes.trials
    res: dict[str, Any] = {
        "simulators": sims,
        "sizes": sizes.to_dict(),
        "tasks": tasks,
        "overall": {s: overall(tasks, s, n) for s in sims},
        "robust": {
            "samples": ROBUST_SAMPLES,
            "overall": {s: overall({t: tasks[t]["robust"] for t in TASKS}, s, n) for s in sims},
        },
        "consistency": {},
        "correlation": {},
        "thresholds": {"slip_mm": SLIP_MM, "slip_deg": SLIP_DEG},
        "perturbations": {
            "friction_jitter": v.friction_jitter,
            "pose_jitter_mm": v.pose_jitter_mm,
            "pose_jitter_deg": v.pose_jitter_deg,
            "friction": v.friction,
        },
        "validation_seed": int(v.seed),
        "paper": {
            "tasks": {t: {"coverage": c, "epsilon": e} for t, (c, e) in PAPER.items()},
            "overall": {"coverage": PAPER_OVERALL[0], "epsilon": PAPER_OVERALL[1]},
        },
    }
    for sim in sims:
        trials_all = sum(tasks[t]["consistency"].get(sim, {}).get("trials", 0) for t in TASKS)
        survived = sum(tasks[t]["consistency"].get(sim, {}).get("survived", 0) for t in TASKS)
        drops = [d for t in TASKS for d in tasks[t]["consistency"].get(sim, {}).get("drops", [])]
        res["consistency"][sim] = {
            "trials": trials_all,
            "survived": survived,
            "settle_survival": survived / trials_all if trials_all else None,
        }
        if sim == "mujoco":
            res["consistency"][sim].update(drop_counts(drops))
        pooled = [r for t in TASKS for r in tasks[t]["correlation_grasps"]]
        res["correlation"][sim] = {
            "pooled": correlations(pooled, sim, sizes.bootstrap, seed),
            "tasks": {
                t: correlations(
                    tasks[t]["correlation_grasps"], sim, sizes.bootstrap, seed + 10 * (i + 1)
                )
                for i, t in enumerate(TASKS)
            },
        }
    if len(sims) == 2:
        per_task = {
            t: compare({"bullet": runs_t1["bullet"][i], "mujoco": runs_t1["mujoco"][i]})
            for i, t in enumerate(TASKS)
        }
        dis = [
            {"task": t, "arm": ("coverage", "epsilon")[d["grasp"]], **d}
            for t, a in per_task.items()
            for d in a["disagreements"]
        ]
        agree_n = sum(a["agreement"] * len(a["grasps"]) * a["trials"] for a in per_task.values())
        total_n = sum(len(a["grasps"]) * a["trials"] for a in per_task.values())
        res["agreement"] = {
            "table1": {
                "agreement": agree_n / total_n,
                "trials": int(total_n),
                "per_task": {t: a["agreement"] for t, a in per_task.items()},
                "only": {s: sum(a["only"][s] for a in per_task.values()) for s in sims},
                "disagreements": dis,
            }
        }
    res["interpretation"] = interpretation(res)
    doc["results"] = res

    add_tables(doc, res)
    with timed(timing, "figures"):
        figure(
            doc,
            plot_rates(res, out / "table1_rates.png"),
            "Success rates of the coverage and epsilon arms in each simulator (bars) and on "
            "the paper's real robot (markers).",
        )
        figure(
            doc,
            plot_correlation(res, out / "table1_correlation.png"),
            "Correlation study: success against Q per grasp, and the rank correlations with "
            "their bootstrap 95 % intervals.",
        )
        figure(
            doc,
            plot_consistency(res, out / "table1_consistency.png"),
            "Planner-execution consistency: trials of the top-5 force-closure grasps that "
            "survive settling.",
        )
    advance("table1: figures")
    write_json(doc, out / "table1.json")
    return doc
