"""The run of the coverage study: per task, plan once (the held-out split Table 1 uses), pick
force-closure grasps stratified over Q and epsilon, measure their breaking scales with the
coverage protocol (MuJoCo for every grasp, Bullet for a stratified subset), predict them (the
paper's gauge and the hand-aware gauge), then the statistics, Table 1 again with the
force-limited hand, the tables, the figures and the interpretation."""

from __future__ import annotations

import math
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
    start_run,
    timed,
    write_json,
)
from taskwrench.experiments.coverage_study.config import (
    CHANGED_AFTER_RESULTS,
    SEARCH,
    SIZES,
    Sizes,
)
from taskwrench.experiments.coverage_study.interpretation import interpretation
from taskwrench.experiments.coverage_study.plots import plot_curves, plot_scatter
from taskwrench.experiments.coverage_study.selection import stratified
from taskwrench.experiments.coverage_study.stats import (
    across,
    fit_budget,
    grasp_numbers_at,
    inverse_ranks,
    within,
)
from taskwrench.experiments.coverage_study.tables import add_tables
from taskwrench.experiments.table1.config import PAPER, PAPER_OVERALL, SLIP_DEG, SLIP_MM
from taskwrench.experiments.table1.config import TASKS as TABLE1_TASKS
from taskwrench.experiments.table1.experiment import arms, execute_arms
from taskwrench.experiments.table1.stats import overall
from taskwrench.planning import load_hand
from taskwrench.planning.hand_coverage import hand_gauges
from taskwrench.simulators import SIMULATORS
from taskwrench.validation.coverage import measure_coverage, spearman

__all__ = ["convergence", "run", "steps"]

#: The hand modes of Table 1 again: today's ratchet and the coverage protocol's force limit.
HANDS = {"ratchet": {}, "force_limited": {"backdrivable": True}}


def steps(quick: bool) -> int:
    """Progress steps of :func:`run`: per task measured, Table 1 per Table 1 task, the figures."""
    sizes = SIZES[bool(quick)]
    table1 = sum(t in TABLE1_TASKS for t in sizes.tasks) if sizes.table1_trials else 0
    return len(sizes.tasks) + table1 + 1


def _grasp_record(g: Any, gc: Any, gh: np.ndarray, close: tuple[float, float]) -> dict[str, Any]:
    """One measured grasp: the planner's numbers, the per-wrench pairs and the within-grasp
    numbers (JSON-ready; inf and NaN become None on writing). ``close``: the closing thresholds
    (m, rad), to say why a grasp was not executed as planned (``drifted`` beyond them, else too
    few pressing links)."""
    executed = bool(gc.executed_as_planned)
    drifted = gc.close_slip_distance > close[0] or gc.close_slip_angle > close[1]
    with np.errstate(divide="ignore"):
        rho_hand = spearman(gc.breaking_scales, inverse_ranks(gh)) if executed else math.nan
    return {
        **grasp_numbers(g),
        "executed_as_planned": executed,
        "drifted": bool(drifted),
        "close_slip_mm": 1000.0 * gc.close_slip_distance,
        "close_slip_deg": math.degrees(gc.close_slip_angle),
        "gauges": gc.gauges,
        "hand_gauges": gh,
        "breaking_scales": gc.breaking_scales,
        "brackets": gc.brackets,
        "holds": gc.holds,
        "within_rho": gc.spearman,
        "within_rho_hand": rho_hand,
        "fitted_scale": gc.fitted_scale,
        "budget_reference": gc.budget_reference,
        "pressing_links": list(gc.pressing_links),
        "censored_high": int(np.sum(np.isinf(gc.brackets[:, 1]))) if executed else 0,
        "broke_at_min": int(np.sum(gc.brackets[:, 0] == 0)) if executed else 0,
    }


def _measure(
    hand: Any,
    obj: Any,
    grasps: list[Any],
    task: Any,
    sim: str,
    n: int,
    seed: int,
    threads: int,
    **options: Any,
) -> tuple[Any, list[dict[str, Any]]]:
    cv = measure_coverage(
        hand, obj, grasps, task, wrenches=n, seed=seed, simulator=sim, progress=False,
        threads=threads, **options,
    )  # fmt: skip
    ex = cv.parameters["execution"]
    close = (float(ex["close_slip_distance"]), float(ex["close_slip_angle"]))
    records = [
        _grasp_record(g, gc, hand_gauges(g, hand, cv.wrenches), close)
        for g, gc in zip(grasps, cv.grasps)
    ]
    return cv, records


def summarize(
    records: list[dict[str, Any]], k0: float, fingertip_force: float, n: int, seed: int
) -> dict[str, Any]:
    """The statistics of one task in one simulator from its grasp records (updated in place with
    their numbers at s0): counts, the fitted budget, within- and across-grasp correlations."""
    done = [r for r in records if r["executed_as_planned"]]
    s = np.concatenate([np.asarray(r["breaking_scales"], float) for r in done]) if done else []
    g = np.concatenate([np.asarray(r["gauges"], float) for r in done]) if done else []
    hi = np.concatenate([np.asarray(r["brackets"], float)[:, 1] for r in done]) if done else []
    c = fit_budget(s, g, hi)
    for r in done:
        r["at_s0"] = grasp_numbers_at(
            r["breaking_scales"],
            r["gauges"],
            r["hand_gauges"],
            k0=k0,
            budget=c,
            fingertip_force=fingertip_force,
        )
    rows = [{**r["at_s0"], "epsilon": r["epsilon"]} for r in done] if math.isfinite(c) else []
    ratios = [r["at_s0"]["hand_ratio"] for r in done if r.get("at_s0", {}).get("hand_ratio")]
    return {
        "grasps": len(records),
        "executed": len(done),
        "not_executed": len(records) - len(done),
        "not_executed_drifted": sum(r["drifted"] for r in records if not r["executed_as_planned"]),
        "median_not_executed_drift_mm": float(
            np.median([r["close_slip_mm"] for r in records if not r["executed_as_planned"]])
        )
        if len(records) > len(done)
        else None,
        "not_executed_candidates": [
            r["candidate_index"] for r in records if not r["executed_as_planned"]
        ],
        "wrenches_censored_high": int(sum(r["censored_high"] for r in done)),
        "wrenches_broke_at_min": int(sum(r["broke_at_min"] for r in done)),
        "wrenches": int(sum(len(r["breaking_scales"]) for r in done)),
        "fitted_budget_n": c,
        "s0": c / k0 if math.isfinite(c) else None,
        "median_budget_reference_n": float(np.median([r["budget_reference"] for r in done]))
        if done
        else None,
        "median_hand_ratio": float(np.median(ratios)) if ratios else None,
        "within": within([r["within_rho"] for r in done], n, seed),
        "within_hand": within([r["within_rho_hand"] for r in done], n, seed + 1),
        "across": across(rows, n, seed + 2),
    }


def pooled(per_task: dict[str, Any], records: dict[str, list[Any]], n: int, seed: int) -> dict:
    """Every task's executed grasps together (each at its own task's s0)."""
    done = [r for t in per_task for r in records[t] if r["executed_as_planned"] and "at_s0" in r]
    rows = [{**r["at_s0"], "epsilon": r["epsilon"]} for r in done]
    return {
        "grasps": sum(v["grasps"] for v in per_task.values()),
        "executed": sum(v["executed"] for v in per_task.values()),
        "not_executed": sum(v["not_executed"] for v in per_task.values()),
        "not_executed_drifted": sum(v["not_executed_drifted"] for v in per_task.values()),
        "wrenches_censored_high": sum(v["wrenches_censored_high"] for v in per_task.values()),
        "wrenches_broke_at_min": sum(v["wrenches_broke_at_min"] for v in per_task.values()),
        "wrenches": sum(v["wrenches"] for v in per_task.values()),
        "within": within([r["within_rho"] for r in done], n, seed),
        "within_hand": within([r["within_rho_hand"] for r in done], n, seed + 1),
        "across": across(rows, n, seed + 2),
    }


def convergence(
    hand: Any,
    obj: Any,
    grasps: list[Any],
    task: Any,
    base: Any,
    n: int,
    seed: int,
    threads: int = 1,
) -> dict[str, Any]:
    """Section 3's convergence check on ``grasps`` (MuJoCo, the first ``n`` wrenches' draw):
    re-measured with the internal step halved and the hold time doubled; a wrench agrees when
    its two s* differ by at most the wider of their two brackets (the bisection's resolution),
    or when both were held at the largest scale."""
    # MuJoCo's scene has its own internal step (``MujocoSettings``), recorded under "mujoco".
    step = float(base.parameters.get("mujoco", base.parameters["execution"])["internal_step"])
    hold = float(base.parameters["coverage"]["hold_time"])
    fine = measure_coverage(
        hand,
        obj,
        grasps,
        task,
        wrenches=n,
        seed=seed,
        simulator="mujoco",
        progress=False,
        internal_step=step / 2,
        hold_time=2 * hold,
        threads=threads,
    )
    agree, total, pairs = 0, 0, []
    for a, b in zip(base.grasps, fine.grasps):
        if not (a.executed_as_planned and b.executed_as_planned):
            pairs.append({"executed_as_planned": [a.executed_as_planned, b.executed_as_planned]})
            continue
        for i in range(len(a.breaking_scales)):
            ca, cb = math.isinf(a.brackets[i, 1]), math.isinf(b.brackets[i, 1])
            width = max(a.brackets[i, 1] - a.brackets[i, 0], b.brackets[i, 1] - b.brackets[i, 0])
            ok = (ca and cb) or (
                not (ca or cb) and abs(a.breaking_scales[i] - b.breaking_scales[i]) <= width
            )
            agree += bool(ok)
            total += 1
        pairs.append(
            {
                "executed_as_planned": [True, True],
                "base": a.breaking_scales,
                "fine": b.breaking_scales,
                "base_brackets": a.brackets,
                "fine_brackets": b.brackets,
            }
        )
    return {
        "grasps": len(grasps),
        "wrenches_compared": total,
        "agree": agree,
        "share_agree": agree / total if total else None,
        "internal_step_s": [step, step / 2],
        "hold_time_s": [hold, 2 * hold],
        "pairs": pairs,
    }


def run(
    out_dir: str | Path,
    quick: bool = False,
    seed: int = 0,
    *,
    advance: Advance | None = None,
    plans: dict[Any, HeldOutPlan] | None = None,
    sizes: Sizes | None = None,
) -> dict[str, Any]:
    """The coverage study; writes ``coverage.json``, ``coverage_curves_<task>.png`` and
    ``coverage_scatter.png`` into ``out_dir``.

    Parameters
    ----------
    out_dir : path
        Created if missing.
    quick : bool
        3 tasks, 6 grasps, 8 wrenches, 3 Table 1 trials (a smoke test, see :data:`SIZES`).
    seed : int >= 0
        Seed of the search, the wrench draw, the Table 1 perturbations and the bootstrap.
    advance : callable(str), optional
        Called after each of the :func:`steps` steps.
    plans : dict, optional
        Searches shared with other experiments (see :func:`common.plan_held_out`).
    sizes : Sizes, optional
        Instead of ``SIZES[quick]`` (the tests run a smaller study; the report records it).

    Returns
    -------
    dict
        The JSON document: ``results`` (per simulator per task and pooled, the grasps with every
        pair, Table 1 for both hands, the convergence check, the interpretation), ``tables``,
        ``figures``, ``settings``, ``sizes``, ``seed``, ``timing`` (not reproducible).
    """
    out, advance, settings, doc = start_run("coverage", out_dir, quick, seed, advance)
    sizes = SIZES[bool(quick)] if sizes is None else sizes
    search = SEARCH[bool(quick)]
    doc["search"] = search.to_dict()
    if not isinstance(sizes, Sizes):
        raise ValueError(f"sizes: expected a coverage_study.Sizes, got {type(sizes).__name__}")
    doc["sizes"] = sizes.to_dict()
    timing = doc["timing"]
    hand = load_hand("barrett")
    fingertip = float(_core.ExecutionRequest().fingertip_force)
    sims = list(SIMULATORS)
    records: dict[str, dict[str, list[Any]]] = {s: {} for s in sims}
    stats: dict[str, dict[str, Any]] = {s: {} for s in sims}
    tasks: dict[str, Any] = {}
    table1: dict[str, Any] = {h: {} for h in HANDS}
    parameters: dict[str, Any] = {}
    conv: dict[str, Any] | None = None
    threads = _core.resolve_threads(settings.threads or 0)  # None: every core, as planning
    run_kw = dict(
        seed=seed, slip_mm=SLIP_MM, slip_deg=SLIP_DEG, threads=settings.threads, progress=False
    )
    for ti, task in enumerate(sizes.tasks):
        with timed(timing, f"{task}: plan"):
            p = plan_held_out(hand, task, search, seed, plans)
        result, obj = p.result, p.obj
        k0 = float(result.k)
        fc = [g for g in result.grasps if g.force_closure]
        pick = stratified([g.q for g in fc], [g.epsilon for g in fc], sizes.grasps)
        chosen = [fc[i] for i in pick]
        sub = stratified([g.q for g in chosen], [g.epsilon for g in chosen], sizes.bullet_grasps)
        per_sim = {"mujoco": chosen, "bullet": [chosen[i] for i in sub]}
        base = None
        for sim in sims:
            with timed(timing, f"{task}: measure ({sim})"):
                cv, recs = _measure(
                    hand, obj, per_sim[sim], p.held, sim, sizes.wrenches, seed, threads
                )
            records[sim][task] = recs
            stats[sim][task] = summarize(recs, k0, fingertip, sizes.bootstrap, seed + 100 * ti)
            parameters[sim] = cv.parameters | {"wrenches": sizes.wrenches}
            if sim == "mujoco":
                base = cv
        if ti == 0 and sizes.convergence_grasps and base is not None:
            with timed(timing, f"{task}: convergence (mujoco)"):
                cg = list(range(min(sizes.convergence_grasps, len(chosen))))
                n_c = min(sizes.convergence_wrenches, sizes.wrenches)
                first = measure_coverage(
                    hand, obj, [chosen[i] for i in cg], p.held, wrenches=n_c, seed=seed,
                    simulator="mujoco", progress=False, threads=threads,
                )  # fmt: skip
                conv = {"task": task, **convergence(hand, obj, [chosen[i] for i in cg], p.held,
                                                    first, n_c, seed, threads)}  # fmt: skip
        advance(f"coverage {task}: measured")
        tasks[task] = {
            "object": p.spec.tool,
            "k0": k0,
            "paper_k": p.spec.paper_force,
            "planning_demonstrations": p.plan_labels,
            "held_out_demonstration": p.held_label,
            "task_gravity": parameters["mujoco"]["task_gravity"],
            "search": search_numbers(result),
            "search_settings": search.to_dict(),
            "force_closure_candidates": len(fc),
            "grasps": {s: records[s][task] for s in sims},
        }
        if task in TABLE1_TASKS and sizes.table1_trials:
            with timed(timing, f"{task}: plan (table 1)"):
                p = plan_held_out(hand, task, settings, seed, plans)
            gq, ge, same = arms(p.result)
            seq = (
                p.held
                if settings.max_sequence is None
                else p.held.subset(slice(0, settings.max_sequence))
            )
            for mode, opts in HANDS.items():
                with timed(timing, f"{task}: table 1 ({mode})"):
                    cells, _ = execute_arms(
                        hand, p.obj, [gq, ge], seq, sims, sizes.table1_trials, {**run_kw, **opts}
                    )
                table1[mode][task] = {"cells": cells, "same_grasp_by_both": same}
            tasks[task]["table1_arms"] = {
                "coverage": grasp_numbers(gq),
                "epsilon": grasp_numbers(ge),
            }
            advance(f"coverage {task}: table 1")
    t1_tasks = [t for t in sizes.tasks if t in TABLE1_TASKS and sizes.table1_trials]
    res: dict[str, Any] = {
        "simulators": sims,
        "tasks": tasks,
        "statistics": {
            s: {
                "tasks": stats[s],
                "pooled": pooled(stats[s], records[s], sizes.bootstrap, seed + 7),
            }
            for s in sims
        },
        "fingertip_force_n": fingertip,
        "protocol": parameters,
        "changed_after_results": list(CHANGED_AFTER_RESULTS),
        "convergence": conv,
        "table1": {
            "tasks": t1_tasks,
            "trials": sizes.table1_trials,
            "hands": {
                mode: {
                    "options": HANDS[mode],
                    "tasks": table1[mode],
                    "overall": {
                        s: overall(table1[mode], s, sizes.table1_trials, t1_tasks) for s in sims
                    },
                }
                for mode in HANDS
            },
            "paper": {
                "tasks": {t: {"coverage": c, "epsilon": e} for t, (c, e) in PAPER.items()},
                "overall": {"coverage": PAPER_OVERALL[0], "epsilon": PAPER_OVERALL[1]},
            },
        },
    }
    res["interpretation"] = interpretation(res)
    doc["results"] = res
    add_tables(doc, res)
    with timed(timing, "figures"):
        for task in sizes.tasks:
            path = plot_curves(res, task, out / f"coverage_curves_{task}.png")
            figure(
                doc,
                path,
                f"{task.replace('_', ' ')} (MuJoCo): predicted Q(k) (solid), the hand-aware "
                "q_hand mapped to k (dotted) and measured Q_sim mapped to k = c / s with the "
                "task's fitted budget c (dashed), for the best-Q and the best-epsilon grasp.",
            )
        figure(
            doc,
            plot_scatter(res, out / "coverage_scatter.png"),
            "Left: breaking scale s_i* against 1 / g(w_i), every wrench of every grasp executed "
            "as planned (MuJoCo, by task). Right: measured Q_sim(s0) against predicted Q(k0) per "
            "grasp.",
        )
    advance("coverage: figures")
    write_json(doc, out / "coverage.json")
    return doc
