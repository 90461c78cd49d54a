"""Table 1 in simulation (paper sec. 3.2): coverage planning against epsilon planning, executed.

For mouse sliding, plug insertion and bulb screwing, the Barrett is planned on the task's
planning demonstrations (every recorded demonstration but the last), the coverage-optimal and the
epsilon-optimal grasps are taken from that one search, and each is executed in Bullet
(:func:`taskwrench.validation.validate`) under the HELD-OUT demonstration, applied over time, with
seeded pose and friction perturbations. Success: the object stays within the slip thresholds
relative to the hand for the whole sequence.

Over a pool of grasps per task (the top of the coverage, epsilon and volume rankings), the
Spearman rank correlation between Q(k0) and the success rate, and between epsilon and the
success rate, says which metric predicts execution. The interpretation sentence is generated
from the numbers; nothing in it is fixed in advance.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from scipy import stats

from taskwrench.experiments.common import (
    Advance,
    HeldOutPlan,
    check_args,
    document,
    figure,
    fmt,
    grasp_numbers,
    noop,
    plan_held_out,
    search_numbers,
    search_timing,
    settings_for,
    table,
    timed,
    write_json,
)
from taskwrench.planning import load_hand, rerank
from taskwrench.validation import validate

__all__ = ["PAPER", "TASKS", "run", "spearman", "steps"]

TASKS = ("mouse_sliding", "plug_insertion", "bulb_screwing")
# The paper's Table 1 (real Barrett, 10 trials each): success of coverage / epsilon planning.
PAPER = {"mouse_sliding": (0.6, 0.4), "plug_insertion": (0.8, 0.7), "bulb_screwing": (0.7, 0.2)}
PAPER_OVERALL = (0.7, 0.433)
SLIP_MM, SLIP_DEG = 10.0, 10.0  # the suggested thresholds


def steps(quick: bool) -> int:
    """Progress steps of :func:`run`: plan and execute per task, then the figures."""
    return 2 * len(TASKS) + 1


def spearman(x: Any, y: Any) -> dict[str, Any]:
    """Spearman's rank correlation, or the reason it is undefined.

    Returns
    -------
    dict
        ``rho`` and ``p`` (None when undefined), ``n``, and ``note`` explaining an undefined value
        (fewer than 3 grasps, or a constant variable: rank correlation needs variation in both).
    """
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    n = int(x.size)
    if n < 3:
        return {"rho": None, "p": None, "n": n, "note": f"undefined: only {n} grasps"}
    for name, v in (("the metric", x), ("the success rate", y)):
        if np.ptp(v) == 0:
            return {
                "rho": None,
                "p": None,
                "n": n,
                "note": f"undefined: {name} is the same ({v[0]:.3g}) for every grasp",
            }
    r = stats.spearmanr(x, y)
    return {"rho": float(r.statistic), "p": float(r.pvalue), "n": n, "note": ""}


def _pool(results: dict[str, Any], n: int) -> list[tuple[Any, list[str]]]:
    """The grasps to execute: the top ``n`` of each ranking, each once, with the rankings that
    chose it (the coverage- and epsilon-optimal grasps come first)."""
    chosen: dict[int, tuple[Any, list[str]]] = {}
    for objective in ("coverage", "epsilon", "volume"):
        for g in results[objective].grasps[:n]:
            entry = chosen.setdefault(g.candidate_index, (g, []))
            entry[1].append(f"{objective}#{g.position}")
    return list(chosen.values())


def _failures(trials: list[Any]) -> dict[str, int]:
    out = {"settle": 0, "disturbance": 0}
    for t in trials:
        if not t.success:
            out[t.failure] = out.get(t.failure, 0) + 1
    return out


def _interpretation(res: dict[str, Any]) -> str:
    """One honest paragraph from the measured numbers."""
    o = res["overall"]
    c, e = o["coverage_rate"], o["epsilon_rate"]
    if c > e:
        verdict = "more often than"
    elif c < e:
        verdict = "less often than"
    else:
        verdict = "as often as"
    parts = [
        f"Coverage-optimal grasps succeeded {verdict} epsilon-optimal grasps: "
        f"{100 * c:.1f} % against {100 * e:.1f} % of {o['trials_per_arm']} trials each "
        f"(paper, real robot: {100 * PAPER_OVERALL[0]:.1f} % against "
        f"{100 * PAPER_OVERALL[1]:.1f} %)."
    ]
    p = o["fisher_p"]
    parts.append(
        f"With this many trials the difference is "
        f"{'' if p is not None and p < 0.05 else 'not '}distinguishable from chance "
        f"(Fisher exact p = {fmt(p)}; a rough guide, since the trials share perturbations)."
    )
    same = [t for t, r in res["tasks"].items() if r["same_grasp"]]
    if same:
        parts.append(
            f"On {', '.join(same)} the two objectives chose the same grasp, so that task "
            "cannot separate them."
        )
    for metric, key in (("Q(k0)", "q"), ("epsilon", "epsilon")):
        s = res["correlation"]["pooled"][key]
        if s["rho"] is None:
            parts.append(
                f"Rank correlation of {metric} with success over the pooled grasps is {s['note']}."
            )
        else:
            parts.append(
                f"Over {s['n']} pooled grasps, Spearman rho({metric}, success) = "
                f"{s['rho']:+.2f} (p = {s['p']:.2g})."
            )
    sq, se = (res["correlation"]["pooled"][k] for k in ("q", "epsilon"))
    significant = [
        name for name, s in (("Q", sq), ("epsilon", se)) if s["p"] is not None and s["p"] < 0.05
    ]
    if sq["rho"] is not None and se["rho"] is not None:
        if not significant:
            parts.append(
                "Neither correlation is distinguishable from zero at p < 0.05, so these "
                "grasps do not show which metric predicts execution better."
            )
        else:
            better = "Q" if sq["rho"] > se["rho"] else "epsilon"
            parts.append(
                f"The correlation of {' and '.join(significant)} is significant at "
                f"p < 0.05; {better} has the larger rank correlation with success."
            )
    f = o["failures"]
    failed = f["settle"] + f["disturbance"]
    if failed:
        parts.append(
            f"Of {failed} failed trials (all executed grasps), {f['settle']} were lost "
            "while held against gravity, before any task disturbance: those measure the "
            "grasp's hold on the object's weight in the simulator, not task coverage."
        )
    return " ".join(parts)


def _plot_rates(res: dict[str, Any], path: Path) -> Path:
    fig = Figure(figsize=(6.4, 3.6), layout="constrained")
    FigureCanvasAgg(fig)
    ax = fig.add_subplot()
    names = [*TASKS, "overall"]
    x = np.arange(len(names))
    cov = [res["tasks"][t]["coverage"]["success_rate"] for t in TASKS] + [
        res["overall"]["coverage_rate"]
    ]
    eps = [res["tasks"][t]["epsilon"]["success_rate"] for t in TASKS] + [
        res["overall"]["epsilon_rate"]
    ]
    pc = [PAPER[t][0] for t in TASKS] + [PAPER_OVERALL[0]]
    pe = [PAPER[t][1] for t in TASKS] + [PAPER_OVERALL[1]]
    for dx, rates, colour, label in (
        (-0.2, cov, "tab:blue", "coverage planning (sim)"),
        (0.2, eps, "tab:orange", "epsilon planning (sim)"),
    ):
        bars = ax.bar(x + dx, 100 * np.array(rates), 0.4, color=colour, label=label)
        # Printed values keep a 0 % bar visible.
        ax.bar_label(bars, fmt="%.0f%%", fontsize=7, padding=1)
    ax.plot(x - 0.2, 100 * np.array(pc), "kv", ms=6, label="paper, coverage (real robot)")
    ax.plot(x + 0.2, 100 * np.array(pe), "k^", ms=6, mfc="none", label="paper, epsilon")
    ax.set_xticks(x, [n.replace("_", " ") for n in names])
    ax.set_ylabel("success rate (%)")
    ax.set_ylim(0, 110)
    ax.set_title(
        f"Table 1 in simulation: {res['overall']['trials_per_grasp']} trials per grasp, "
        f"slip {SLIP_MM:g} mm / {SLIP_DEG:g} deg",
        fontsize=9,
    )
    ax.legend(fontsize=7, loc="upper left", ncol=2)
    ax.grid(axis="y", alpha=0.3)
    fig.savefig(path, dpi=120)
    return path


def _plot_correlation(res: dict[str, Any], path: Path) -> Path:
    fig = Figure(figsize=(8.0, 3.4), layout="constrained")
    FigureCanvasAgg(fig)
    axes = fig.subplots(1, 2)
    for ax, key, label in (
        (axes[0], "q", "task coverage Q(k0)"),
        (axes[1], "epsilon", "epsilon (L1, scaled space)"),
    ):
        for i, t in enumerate(TASKS):
            pool = res["tasks"][t]["pool"]
            xs = [g[key] for g in pool]
            # A small, fixed vertical offset per task keeps equal rates of different tasks apart.
            ys = [100 * g["success_rate"] + (i - 1) * 1.5 for g in pool]
            ax.plot(xs, ys, "o", ms=5, alpha=0.75, label=t.replace("_", " "))
        s = res["correlation"]["pooled"][key]
        rho = "undefined" if s["rho"] is None else f"{s['rho']:+.2f}"
        ax.set_title(f"Spearman rho = {rho} (n = {s['n']})", fontsize=9)
        ax.set_xlabel(label)
        ax.set_ylabel("success rate (%)")
        ax.set_ylim(-5, 105)
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=7)
    fig.savefig(path, dpi=120)
    return path


def run(
    out_dir: str | Path,
    quick: bool = False,
    seed: int = 0,
    *,
    advance: Advance | None = None,
    plans: dict[Any, HeldOutPlan] | None = None,
) -> dict[str, Any]:
    """Table 1 in simulation; writes ``table1.json``, ``table1_rates.png`` and
    ``table1_correlation.png`` into ``out_dir``.

    Parameters
    ----------
    out_dir : path
        Created if missing.
    quick : bool
        Small grid, 3 trials, the first 1.5 s of the held-out demonstration (a smoke test).
    seed : int >= 0
        Seed of the candidate subset and of the execution perturbations.
    advance : callable(str), optional
        Called after each of the :func:`steps` steps.
    plans : dict, optional
        Searches shared with other experiments (see :func:`common.plan_held_out`).

    Returns
    -------
    dict
        The JSON document: ``results`` (per task, overall, correlation, interpretation),
        ``tables``, ``figures``, ``settings``, ``seed``, ``timing`` (wall seconds, the only part
        that is not reproducible).
    """
    out = check_args(out_dir, quick, seed)
    advance = advance or noop
    settings = settings_for(quick)
    doc = document("table1", quick, seed, settings)
    timing = doc["timing"]
    hand = load_hand("barrett")
    tasks: dict[str, Any] = {}
    for task in TASKS:
        with timed(timing, f"{task}: plan"):
            p = plan_held_out(hand, task, settings, seed, plans)
        obj, spec, held = p.obj, p.spec, p.held
        plan_labels, held_label, result = p.plan_labels, p.held_label, p.result
        advance(f"table1 {task}: planned")
        ranked = {o: rerank(result, o) for o in ("coverage", "epsilon", "volume")}
        pool = _pool(ranked, settings.pool_per_objective)
        sequence = (
            held if settings.max_sequence is None else held.subset(slice(0, settings.max_sequence))
        )
        with timed(timing, f"{task}: execute"):
            v = validate(
                hand,
                obj,
                [g for g, _ in pool],
                sequence,
                trials=settings.trials,
                seed=seed,
                slip_mm=SLIP_MM,
                slip_deg=SLIP_DEG,
                threads=settings.threads,
                progress=False,
            )
        advance(f"table1 {task}: executed")
        timing[f"{task}: search wall (planner)"] = search_timing(result)["wall_s"]
        rows = []
        for (g, chosen_by), gv in zip(pool, v.grasps):
            rows.append(
                {
                    **grasp_numbers(g),
                    "chosen_by": chosen_by,
                    "success_rate": float(gv.success_rate),
                    "successes": int(gv.successes),
                    "failures": _failures(gv.trials),
                    "median_max_slip_mm": float(
                        1000 * np.median([t.max_slip_distance for t in gv.trials])
                    ),
                }
            )
        gq, ge = ranked["coverage"].best, ranked["epsilon"].best
        by_index = {r["candidate_index"]: r for r in rows}
        tasks[task] = {
            "object": spec.tool,
            "k0": float(result.k),
            "paper_k": spec.paper_force,
            "planning_demonstrations": plan_labels,
            "held_out_demonstration": held_label,
            "held_out_samples": len(sequence),
            "held_out_seconds": len(sequence) / float(v.sample_rate),
            "task_gravity": v.task_gravity,
            "search": search_numbers(result),
            "coverage": by_index[gq.candidate_index],
            "epsilon": by_index[ge.candidate_index],
            "same_grasp": gq.candidate_index == ge.candidate_index,
            "pool": rows,
            "trial_seeds": [int(t.seed) for t in v.grasps[0].trials],
            "correlation": {
                "q": spearman([r["q"] for r in rows], [r["success_rate"] for r in rows]),
                "epsilon": spearman(
                    [r["epsilon"] for r in rows], [r["success_rate"] for r in rows]
                ),
            },
        }
    n = settings.trials
    cs = sum(tasks[t]["coverage"]["successes"] for t in TASKS)
    es = sum(tasks[t]["epsilon"]["successes"] for t in TASKS)
    total = n * len(TASKS)
    failures = {"settle": 0, "disturbance": 0}
    for t in TASKS:
        for r in tasks[t]["pool"]:
            for k, c in r["failures"].items():
                failures[k] = failures.get(k, 0) + c
    fisher = stats.fisher_exact([[cs, total - cs], [es, total - es]]).pvalue
    pool_all = [r for t in TASKS for r in tasks[t]["pool"]]
    res = {
        "tasks": tasks,
        "overall": {
            "coverage_rate": cs / total,
            "epsilon_rate": es / total,
            "coverage_successes": cs,
            "epsilon_successes": es,
            "trials_per_arm": total,
            "trials_per_grasp": n,
            "fisher_p": float(fisher) if math.isfinite(fisher) else None,
            "failures": failures,
        },
        "correlation": {
            "pooled": {
                "q": spearman([r["q"] for r in pool_all], [r["success_rate"] for r in pool_all]),
                "epsilon": spearman(
                    [r["epsilon"] for r in pool_all], [r["success_rate"] for r in pool_all]
                ),
            }
        },
        "thresholds": {"slip_mm": SLIP_MM, "slip_deg": SLIP_DEG},
        "perturbations": {
            "friction_jitter": v.friction_jitter,
            "pose_jitter_mm": v.pose_jitter_mm,
            "pose_jitter_deg": v.pose_jitter_deg,
            "friction": v.friction,
        },
        "execution_options": v.options,
        "validation_seed": int(v.seed),
        "paper": {
            "tasks": {t: {"coverage": c, "epsilon": e} for t, (c, e) in PAPER.items()},
            "overall": {"coverage": PAPER_OVERALL[0], "epsilon": PAPER_OVERALL[1]},
        },
    }
    res["interpretation"] = _interpretation(res)
    doc["results"] = res

    def pct(r: dict[str, Any]) -> str:
        return f"{100 * r['success_rate']:.0f} % ({r['successes']}/{n})"

    table(
        doc,
        "Table 1 in simulation: success rate of the planned grasps on a held-out "
        "demonstration (paper's real-robot rates in brackets)",
        [
            "task",
            "k0 (N)",
            "paper k (N)",
            "coverage planning",
            "epsilon planning",
            "same grasp",
            "held-out samples",
        ],
        [
            [
                t.replace("_", " "),
                fmt(tasks[t]["k0"], 2),
                fmt(tasks[t]["paper_k"], 1),
                f"{pct(tasks[t]['coverage'])} [{100 * PAPER[t][0]:.0f} %]",
                f"{pct(tasks[t]['epsilon'])} [{100 * PAPER[t][1]:.0f} %]",
                fmt(tasks[t]["same_grasp"]),
                str(tasks[t]["held_out_samples"]),
            ]
            for t in TASKS
        ]
        + [
            [
                "overall",
                "",
                "",
                f"{100 * cs / total:.1f} % ({cs}/{total}) [{100 * PAPER_OVERALL[0]:.1f} %]",
                f"{100 * es / total:.1f} % ({es}/{total}) [{100 * PAPER_OVERALL[1]:.1f} %]",
                "",
                "",
            ]
        ],
    )
    table(
        doc,
        "The executed grasps' metrics",
        [
            "task",
            "grasp",
            "Q(k0)",
            "epsilon",
            "k_m (N)",
            "force closure",
            "contacts",
            "success",
            "failed: settle / disturbance",
        ],
        [
            [
                t.replace("_", " "),
                arm,
                fmt(r["q"]),
                fmt(r["epsilon"], 4),
                fmt(r["k_m"], 2),
                fmt(r["force_closure"]),
                str(r["n_contacts"]),
                pct(r),
                f"{r['failures']['settle']} / {r['failures']['disturbance']}",
            ]
            for t in TASKS
            for arm, r in (
                ("coverage-optimal", tasks[t]["coverage"]),
                ("epsilon-optimal", tasks[t]["epsilon"]),
            )
        ],
    )
    corr_rows = []
    for scope, c in [("pooled", res["correlation"]["pooled"])] + [
        (t.replace("_", " "), tasks[t]["correlation"]) for t in TASKS
    ]:
        corr_rows.append(
            [scope, str(c["q"]["n"])]
            + [
                fmt(c[k]["rho"], 2) if c[k]["rho"] is not None else c[k]["note"]
                for k in ("q", "epsilon")
            ]
            + [fmt(c[k]["p"], 3) for k in ("q", "epsilon")]
        )
    table(
        doc,
        "Spearman rank correlation with the success rate over the executed grasps",
        ["grasps", "n", "rho(Q, success)", "rho(epsilon, success)", "p (Q)", "p (epsilon)"],
        corr_rows,
    )
    with timed(timing, "figures"):
        figure(
            doc,
            _plot_rates(res, out / "table1_rates.png"),
            "Success rates of coverage and epsilon planning in simulation (bars) and on the "
            "paper's real robot (markers).",
        )
        figure(
            doc,
            _plot_correlation(res, out / "table1_correlation.png"),
            "Success rate against Q(k0) and against epsilon for every executed grasp.",
        )
    advance("table1: figures")
    write_json(doc, out / "table1.json")
    return doc
