"""Table 1 in simulation (paper sec. 3.2): coverage planning against epsilon planning, executed
in Bullet and in MuJoCo.

For mouse sliding, plug insertion and bulb screwing, the Barrett is planned on the task's
planning demonstrations (every recorded demonstration but the last). The best grasp by Q(k0) and
the best by epsilon are taken from that one search; when one grasp is best by both, the epsilon
arm is the best-epsilon grasp among those with a lower Q, so the two arms are always different
grasps. Each is executed (:func:`taskwrench.validation.validate`) under the HELD-OUT
demonstration, applied over time, with seeded pose and friction perturbations that are the same
in both simulators. Success: the object stays within the slip thresholds relative to the hand.

Beside it: planner-execution consistency (the share of trials of the top-5 force-closure grasps
that survive settling under gravity), and the correlation study: per task, grasps spread over
the whole range of Q of the search (not only its top), a few trials each, the Spearman rank
correlation of success with Q and with epsilon with bootstrap 95 % intervals, and the partial
rank correlation of success with Q given epsilon (does Q predict what epsilon does not?). The
interpretation is generated from the numbers; nothing in it is fixed in advance.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from scipy import stats

from taskwrench.experiments.common import (
    Advance,
    HeldOutPlan,
    figure,
    fmt,
    grasp_numbers,
    plan_held_out,
    search_numbers,
    search_timing,
    start_run,
    table,
    timed,
    write_json,
)
from taskwrench.io import save_figure
from taskwrench.planning import load_hand, rerank
from taskwrench.simulators import SIMULATORS, check_simulator
from taskwrench.simulators.agreement import compare
from taskwrench.validation import validate

__all__ = [
    "PAPER",
    "SIZES",
    "TASKS",
    "bootstrap_spearman",
    "partial_spearman",
    "run",
    "spearman",
    "steps",
]

TASKS = ("mouse_sliding", "plug_insertion", "bulb_screwing")
# The paper's Table 1 (real Barrett, 10 trials each): success of coverage / epsilon planning.
PAPER = {"mouse_sliding": (0.6, 0.4), "plug_insertion": (0.8, 0.7), "bulb_screwing": (0.7, 0.2)}
PAPER_OVERALL = (0.7, 0.433)
SLIP_MM, SLIP_DEG = 10.0, 10.0  # the suggested thresholds


@dataclass(frozen=True)
class Sizes:
    """How much Table 1 executes (beside the search sizes of :class:`common.Settings`).

    Attributes
    ----------
    trials : int
        Trials per Table 1 cell (grasp x simulator).
    consistency_grasps, consistency_trials : int
        Top force-closure grasps (by Q) per task and trials each for the settle figure.
    correlation_grasps, correlation_trials : int
        Grasps per task spread over the range of Q, and trials each, for the correlation study.
    correlation_sequence : int
        Samples of the held-out demonstration the correlation trials apply (the first ones).
    bullet_correlation_grasps : int
        Of those grasps, how many (evenly spread in Q) also run in Bullet: Bullet's trials are
        about ten times slower than MuJoCo's, and the full run must stay within 20 minutes.
    bootstrap : int
        Bootstrap resamples of the grasps for the confidence intervals.
    """

    trials: int
    consistency_grasps: int
    consistency_trials: int
    correlation_grasps: int
    correlation_trials: int
    correlation_sequence: int
    bullet_correlation_grasps: int
    bootstrap: int

    def to_dict(self) -> dict[str, Any]:
        return asdict(self)


SIZES = {
    True: Sizes(3, 5, 1, 8, 1, 30, 4, 200),
    False: Sizes(20, 5, 5, 60, 5, 100, 10, 2000),
}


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


def bootstrap_spearman(x: Any, y: Any, n: int, seed: int) -> dict[str, Any]:
    """:func:`spearman` with a percentile bootstrap 95 % interval (resampling the grasps).

    Resamples where either variable is constant are skipped (rank correlation is undefined
    there); ``ci`` is None when fewer than half of them were usable.
    """
    out = spearman(x, y)
    out["ci"] = None
    if out["rho"] is None:
        return out
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    rng = np.random.default_rng(seed)
    rhos = []
    for _ in range(n):
        i = rng.integers(0, x.size, x.size)
        if np.ptp(x[i]) == 0 or np.ptp(y[i]) == 0:
            continue
        rhos.append(stats.spearmanr(x[i], y[i]).statistic)
    if len(rhos) >= n / 2:
        out["ci"] = [float(np.percentile(rhos, 2.5)), float(np.percentile(rhos, 97.5))]
    return out


def _partial(r_sq: float, r_se: float, r_qe: float) -> float | None:
    d = (1 - r_se**2) * (1 - r_qe**2)
    return None if d <= 1e-12 else float((r_sq - r_se * r_qe) / math.sqrt(d))


def partial_spearman(success: Any, q: Any, eps: Any, n: int, seed: int) -> dict[str, Any]:
    """Partial rank correlation of success with Q given epsilon, with a bootstrap 95 % interval.

    The ranks' Pearson correlations r(s, q), r(s, e), r(q, e) give
    ``(r_sq - r_se r_qe) / sqrt((1 - r_se^2)(1 - r_qe^2))``: what Q says about success that
    epsilon does not. None (with a ``note``) when a variable is constant.
    """
    s, qv, ev = (np.asarray(v, dtype=float) for v in (success, q, eps))
    if s.size < 4:
        return {
            "rho": None,
            "ci": None,
            "n": int(s.size),
            "note": f"undefined: only {s.size} grasps",
        }

    def one(i: np.ndarray) -> float | None:
        if min(np.ptp(s[i]), np.ptp(qv[i]), np.ptp(ev[i])) == 0:
            return None
        r = np.corrcoef([stats.rankdata(s[i]), stats.rankdata(qv[i]), stats.rankdata(ev[i])])
        return _partial(r[0, 1], r[0, 2], r[1, 2])

    rho = one(np.arange(s.size))
    if rho is None:
        return {
            "rho": None,
            "ci": None,
            "n": int(s.size),
            "note": "undefined: success, Q or epsilon is constant",
        }
    rng = np.random.default_rng(seed)
    boots = [v for v in (one(rng.integers(0, s.size, s.size)) for _ in range(n)) if v is not None]
    ci = (
        [float(np.percentile(boots, 2.5)), float(np.percentile(boots, 97.5))]
        if len(boots) >= n / 2
        else None
    )
    return {"rho": rho, "ci": ci, "n": int(s.size), "note": ""}


def _failures(trials: list[Any]) -> dict[str, int]:
    out = {"settle": 0, "disturbance": 0}
    for t in trials:
        if not t.success:
            out[t.failure] = out.get(t.failure, 0) + 1
    return out


def _arms(result: Any) -> tuple[Any, Any, bool]:
    """(best-Q grasp, the epsilon arm, whether one grasp was best by both)."""
    by_q = rerank(result, "coverage").grasps
    by_e = rerank(result, "epsilon").grasps
    gq, ge = by_q[0], by_e[0]
    same = gq.candidate_index == ge.candidate_index
    if same:
        lower = [g for g in by_e if g.q < gq.q and g.candidate_index != gq.candidate_index]
        if lower:
            ge = lower[0]
    return gq, ge, same


def _spread(grasps: list[Any], n: int) -> list[Any]:
    """n grasps evenly spaced in the Q ranking (lowest to highest), each once."""
    by_q = sorted(grasps, key=lambda g: (g.q, g.candidate_index))
    if len(by_q) <= n:
        return by_q
    idx = sorted({int(round(i)) for i in np.linspace(0, len(by_q) - 1, n)})
    return [by_q[i] for i in idx]


def _why_dropped(hand: Any, obj: Any, grasps: list[Any], result: Any) -> dict[Any, Any]:
    """For every MuJoCo settle drop, replayed through the closing phase with the trial's
    perturbation: the planned contact links that did not form, the normal force and contact
    points of every link touching the object, the net force of the squeeze and how long the
    closing lasted."""
    from taskwrench.simulators.mujoco_exec import closing_diagnosis

    req = {
        "slip_distance": SLIP_MM / 1000.0,
        "slip_angle": math.radians(SLIP_DEG),
        "friction": result.friction,
        "sample_rate": result.sample_rate,
        "disturbances_include_gravity": result.task_gravity == "included",
    }
    out = {}
    for g, gv in zip(grasps, result.grasps):
        for i, t in enumerate(gv.trials):
            if t.failure != "settle":
                continue
            c = closing_diagnosis(hand, obj, g.wrist, g.joints, req, t.perturbation)
            planned = sorted(set(g.contact_link_names))
            out[(gv.index, i)] = {
                "planned_links": planned,
                "links_after_closing": sorted(c["links"]),
                "planned_links_missing": sorted(set(planned) - set(c["links"])),
                # Per link: normal force (N) and contact points; the squeeze's net force.
                "contacts_after_closing": {
                    k: {"force_n": round(v["force"], 3), "points": int(v["points"])}
                    for k, v in sorted(c["links"].items())
                },
                "net_hand_force_n": float(np.linalg.norm(c["net_force"])),
                "close_duration_s": float(c["close_duration"]),
            }
    return out


def _cell(gv: Any) -> dict[str, Any]:
    return {
        "success_rate": float(gv.success_rate),
        "successes": int(gv.successes),
        "failures": _failures(gv.trials),
        "median_max_slip_mm": float(1000 * np.median([t.max_slip_distance for t in gv.trials])),
    }


_NAMES = {"bullet": "Bullet", "mujoco": "MuJoCo"}


def _interpretation(res: dict[str, Any]) -> str:
    """One honest paragraph from the measured numbers, per simulator."""
    parts = []
    same = [t for t, r in res["tasks"].items() if r["same_grasp_by_both"]]
    if same:
        parts.append(
            f"On {', '.join(t.replace('_', ' ') for t in same)} one grasp was best by both Q "
            "and epsilon; there the epsilon arm is the best-epsilon grasp with a lower Q."
        )
    for sim in res["simulators"]:
        o = res["overall"][sim]
        c, e = o["coverage_rate"], o["epsilon_rate"]
        verdict = "more often than" if c > e else "less often than" if c < e else "as often as"
        p = o["fisher_p"]
        parts.append(
            f"{_NAMES[sim]}: coverage-optimal grasps succeeded {verdict} the epsilon arm, "
            f"{100 * c:.1f} % against {100 * e:.1f} % of {o['trials_per_arm']} trials (Fisher "
            f"p = {fmt(p)}, {'' if p is not None and p < 0.05 else 'not '}distinguishable from "
            "chance; trials share perturbations, so p is a rough guide)."
        )
        cs = res["consistency"][sim]
        parts.append(
            f"{100 * cs['settle_survival']:.0f} % of the top-5 force-closure grasps' trials "
            f"survived settling ({cs['survived']}/{cs['trials']})."
        )
        dropped = cs["trials"] - cs["survived"]
        if sim == "mujoco" and dropped:
            parts.append(
                f"In {cs['drops_with_a_planned_contact_missing']} of those {dropped} drops a "
                "planned contact had not formed when the fingers had stalled, and "
                f"{cs['drops_as_a_two_link_pinch']} ended as a pinch between two links, which "
                "the weight turns about the line through them (per drop: the links touching "
                "after closing with their contact points and forces, in the JSON)."
            )
        corr = res["correlation"][sim]["pooled"]
        sq, se, sp = corr["q"], corr["epsilon"], corr["partial_q_given_epsilon"]
        if sq["rho"] is None or se["rho"] is None:
            parts.append(f"Pooled rank correlations are undefined ({sq['note'] or se['note']}).")
        else:

            def ci(d: dict[str, Any]) -> str:
                return "" if d["ci"] is None else f" [{d['ci'][0]:+.2f}, {d['ci'][1]:+.2f}]"

            parts.append(
                f"Over {sq['n']} grasps spanning Q, rho(Q, success) = {sq['rho']:+.2f}{ci(sq)} "
                f"and rho(epsilon, success) = {se['rho']:+.2f}{ci(se)}"
                + (
                    f"; given epsilon, Q's partial rank correlation is {sp['rho']:+.2f}{ci(sp)}"
                    if sp["rho"] is not None
                    else ""
                )
                + "."
            )
            if sp["rho"] is not None and sp["ci"] is not None:
                if sp["ci"][0] > 0:
                    parts.append("Q predicts success beyond what epsilon predicts.")
                elif sp["ci"][1] < 0:
                    parts.append(
                        "The partial correlation's interval lies below 0: given epsilon, "
                        "grasps of higher Q succeeded LESS often in these trials."
                    )
                else:
                    parts.append(
                        "The partial correlation's interval includes 0: these trials do not "
                        "show that Q predicts success beyond epsilon."
                    )
    if "agreement" in res:
        a = res["agreement"]["table1"]
        parts.append(
            f"Bullet and MuJoCo agreed on {100 * a['agreement']:.0f} % of the Table 1 trials "
            f"({len(a['disagreements'])} disagreements)."
        )
    return " ".join(parts)


def _plot_rates(res: dict[str, Any], path: Path) -> Path:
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


def _plot_correlation(res: dict[str, Any], path: Path) -> Path:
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


def _plot_consistency(res: dict[str, Any], path: Path) -> Path:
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


def _overall(tasks: dict[str, Any], sim: str, n: int) -> dict[str, Any]:
    cs = sum(tasks[t]["cells"][sim]["coverage"]["successes"] for t in TASKS)
    es = sum(tasks[t]["cells"][sim]["epsilon"]["successes"] for t in TASKS)
    total = n * len(TASKS)
    fisher = stats.fisher_exact([[cs, total - cs], [es, total - es]]).pvalue
    failures = {"settle": 0, "disturbance": 0}
    for t in TASKS:
        for arm in ("coverage", "epsilon"):
            for k, c in tasks[t]["cells"][sim][arm]["failures"].items():
                failures[k] = failures.get(k, 0) + c
    return {
        "coverage_rate": cs / total,
        "epsilon_rate": es / total,
        "coverage_successes": cs,
        "epsilon_successes": es,
        "trials_per_arm": total,
        "trials_per_grasp": n,
        "fisher_p": float(fisher) if math.isfinite(fisher) else None,
        "failures": failures,
    }


def _correlations(rows: list[dict[str, Any]], sim: str, n: int, seed: int) -> dict[str, Any]:
    rows = [r for r in rows if sim in r["success_rate"]]
    rate = [r["success_rate"][sim] for r in rows]
    return {
        "q": bootstrap_spearman([r["q"] for r in rows], rate, n, seed),
        "epsilon": bootstrap_spearman([r["epsilon"] for r in rows], rate, n, seed + 1),
        "partial_q_given_epsilon": partial_spearman(
            rate, [r["q"] for r in rows], [r["epsilon"] for r in rows], n, seed + 2
        ),
    }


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
        advance(f"table1 {task}: planned")
        gq, ge, same = _arms(result)
        sequence = (
            held if settings.max_sequence is None else held.subset(slice(0, settings.max_sequence))
        )
        fc = [g for g in rerank(result, "coverage").grasps if g.force_closure]
        fc = fc[: sizes.consistency_grasps]
        spread = _spread(list(result.grasps), sizes.correlation_grasps)
        bullet_ids = {g.candidate_index for g in _spread(spread, sizes.bullet_correlation_grasps)}
        short = held.subset(slice(0, min(len(held), sizes.correlation_sequence)))
        cells: dict[str, Any] = {}
        consistency: dict[str, Any] = {}
        corr_rates: dict[int, dict[str, float]] = {}
        corr_fail: dict[str, dict[str, int]] = {}
        for sim in sims:
            with timed(timing, f"{task}: execute ({sim})"):
                v = validate(
                    hand, obj, [gq, ge], sequence, trials=sizes.trials, simulator=sim, **run_kw
                )
                runs_t1[sim].append(v)
                cells[sim] = {"coverage": _cell(v.grasps[0]), "epsilon": _cell(v.grasps[1])}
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
                    survived = sum(t.failure != "settle" for t in trials)
                    why = _why_dropped(hand, obj, fc, c) if sim == "mujoco" else {}
                    consistency[sim] = {
                        "grasps": len(fc),
                        "trials": len(trials),
                        "survived": survived,
                        "settle_survival": survived / len(trials),
                        "drops": [
                            {
                                "grasp": g.index,
                                "trial": i,
                                "failure_time_s": float(t.failure_time),
                                "close_slip_mm": 1000 * float(t.close_slip_distance),
                                "close_slip_deg": math.degrees(t.close_slip_angle),
                                "settle_slip_mm": 1000 * float(t.settle_slip_distance),
                                "settle_slip_deg": math.degrees(t.settle_slip_angle),
                                **why.get((g.index, i), {}),
                            }
                            for g in c.grasps
                            for i, t in enumerate(g.trials)
                            if t.failure == "settle"
                        ],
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
                corr_fail[sim] = {"settle": 0, "disturbance": 0}
                for g, gv in zip(chosen, cv.grasps):
                    corr_rates.setdefault(g.candidate_index, {})[sim] = float(gv.success_rate)
                    for k, n in _failures(gv.trials).items():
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
        "overall": {s: _overall(tasks, s, n) for s in sims},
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
            res["consistency"][sim]["drops_with_a_planned_contact_missing"] = sum(
                bool(d.get("planned_links_missing")) for d in drops
            )
            res["consistency"][sim]["drops_as_a_two_link_pinch"] = sum(
                len(d.get("links_after_closing", ())) <= 2 for d in drops
            )
        pooled = [r for t in TASKS for r in tasks[t]["correlation_grasps"]]
        res["correlation"][sim] = {
            "pooled": _correlations(pooled, sim, sizes.bootstrap, seed),
            "tasks": {
                t: _correlations(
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
    res["interpretation"] = _interpretation(res)
    doc["results"] = res

    def pct(r: dict[str, Any]) -> str:
        return f"{100 * r['success_rate']:.0f} % ({r['successes']}/{n})"

    cols = ["task", "k0 (N)", "same grasp best by both"]
    for sim in sims:
        cols += [f"coverage arm, {sim}", f"epsilon arm, {sim}"]
    cols += ["paper coverage / epsilon (real robot)"]
    rows_t = []
    for t in TASKS:
        row = [t.replace("_", " "), fmt(tasks[t]["k0"], 2), fmt(tasks[t]["same_grasp_by_both"])]
        for sim in sims:
            row += [pct(tasks[t]["cells"][sim]["coverage"]), pct(tasks[t]["cells"][sim]["epsilon"])]
        row += [f"{100 * PAPER[t][0]:.0f} % / {100 * PAPER[t][1]:.0f} %"]
        rows_t.append(row)
    row = ["overall", "", ""]
    for sim in sims:
        o = res["overall"][sim]
        row += [
            f"{100 * o['coverage_rate']:.1f} % ({o['coverage_successes']}/{o['trials_per_arm']})",
            f"{100 * o['epsilon_rate']:.1f} % ({o['epsilon_successes']}/{o['trials_per_arm']})",
        ]
    row += [f"{100 * PAPER_OVERALL[0]:.1f} % / {100 * PAPER_OVERALL[1]:.1f} %"]
    rows_t.append(row)
    table(
        doc,
        "Table 1 in simulation: success of the best-Q grasp and of the epsilon arm (a different "
        "grasp) on a held-out demonstration, beside the paper's real-robot rates",
        cols,
        rows_t,
    )
    table(
        doc,
        "The two arms' metrics",
        ["task", "arm", "candidate", "Q(k0)", "epsilon", "k_m (N)", "force closure", "contacts"]
        + [f"failed settle / disturbance, {s}" for s in sims],
        [
            [
                t.replace("_", " "),
                arm,
                str(tasks[t][arm]["candidate_index"]),
                fmt(tasks[t][arm]["q"]),
                fmt(tasks[t][arm]["epsilon"], 4),
                fmt(tasks[t][arm]["k_m"], 2),
                fmt(tasks[t][arm]["force_closure"]),
                str(tasks[t][arm]["n_contacts"]),
            ]
            + [
                f"{tasks[t]['cells'][s][arm]['failures']['settle']} / "
                f"{tasks[t]['cells'][s][arm]['failures']['disturbance']}"
                for s in sims
            ]
            for t in TASKS
            for arm in ("coverage", "epsilon")
        ],
    )
    table(
        doc,
        "Planner-execution consistency: trials of the top-5 force-closure grasps (by Q) that "
        "survive settling under gravity (target: at least 90 % in MuJoCo)",
        ["task", *[f"{s}" for s in sims]],
        [
            [t.replace("_", " ")]
            + [
                f"{100 * tasks[t]['consistency'][s]['settle_survival']:.0f} % "
                f"({tasks[t]['consistency'][s]['survived']}/{tasks[t]['consistency'][s]['trials']})"
                if s in tasks[t]["consistency"]
                else "-"
                for s in sims
            ]
            for t in TASKS
        ]
        + [
            ["all"]
            + [
                f"{100 * res['consistency'][s]['settle_survival']:.1f} % "
                f"({res['consistency'][s]['survived']}/{res['consistency'][s]['trials']})"
                if res["consistency"][s]["settle_survival"] is not None
                else "-"
                for s in sims
            ]
        ],
    )

    if "mujoco" in sims:
        why = [
            (t, d)
            for t in TASKS
            for d in tasks[t]["consistency"].get("mujoco", {}).get("drops", [])
        ]
        if why:
            table(
                doc,
                "Why each MuJoCo settle drop of the consistency trials dropped: the closing "
                "replayed with the trial's perturbation (links touching the object when the "
                "fingers had stalled, with normal force and contact points; planned contact "
                "links that did not form; the object's drift while closing)",
                [
                    "task",
                    "grasp",
                    "trial",
                    "dropped after (ms)",
                    "links after closing (N / points)",
                    "planned links missing",
                    "drift while closing (mm / deg)",
                ],
                [
                    [
                        t.replace("_", " "),
                        str(d["grasp"]),
                        str(d["trial"]),
                        f"{1000 * d['failure_time_s']:.0f}",
                        ", ".join(
                            f"{k} {c['force_n']:.1f} / {c['points']}"
                            for k, c in d.get("contacts_after_closing", {}).items()
                        )
                        or "none",
                        ", ".join(d.get("planned_links_missing", [])) or "none",
                        f"{d['close_slip_mm']:.1f} / {d.get('close_slip_deg', 0.0):.1f}",
                    ]
                    for t, d in why
                ],
            )

    def corr_cell(c: dict[str, Any]) -> str:
        if c["rho"] is None:
            return c["note"]
        ci = "" if c["ci"] is None else f" [{c['ci'][0]:+.2f}, {c['ci'][1]:+.2f}]"
        return f"{c['rho']:+.2f}{ci}"

    corr_rows = []
    for sim in sims:
        for scope in ["pooled", *TASKS]:
            c = (
                res["correlation"][sim]["pooled"]
                if scope == "pooled"
                else res["correlation"][sim]["tasks"][scope]
            )
            corr_rows.append(
                [
                    sim,
                    scope.replace("_", " "),
                    str(c["q"]["n"]),
                    corr_cell(c["q"]),
                    corr_cell(c["epsilon"]),
                    corr_cell(c["partial_q_given_epsilon"]),
                ]
            )
    table(
        doc,
        f"Correlation study: Spearman rho of success with Q and with epsilon over grasps spread "
        f"over Q ({sizes.correlation_trials} trials each, the first "
        f"{sizes.correlation_sequence} samples of the held-out demonstration), bootstrap 95 % "
        "intervals, and the partial rank correlation of success with Q given epsilon",
        [
            "simulator",
            "grasps",
            "n",
            "rho(Q, success)",
            "rho(epsilon, success)",
            "partial rho(Q, success | epsilon)",
        ],
        corr_rows,
    )
    if "agreement" in res:
        a = res["agreement"]["table1"]
        table(
            doc,
            "Agreement between Bullet and MuJoCo on the Table 1 trials (same grasps, same "
            "perturbations)",
            ["task", "agreement", "disagreements (arm, trial: bullet / mujoco)"],
            [
                [
                    t.replace("_", " "),
                    f"{100 * a['per_task'][t]:.0f} %",
                    "; ".join(
                        f"{d['arm']} {d['trial']}: {d['bullet']} / {d['mujoco']}"
                        for d in a["disagreements"]
                        if d["task"] == t
                    )
                    or "none",
                ]
                for t in TASKS
            ]
            + [
                [
                    "all",
                    f"{100 * a['agreement']:.1f} % of {a['trials']}",
                    f"success in Bullet only {a['only']['bullet']}, in MuJoCo only "
                    f"{a['only']['mujoco']}",
                ]
            ],
        )
    with timed(timing, "figures"):
        figure(
            doc,
            _plot_rates(res, out / "table1_rates.png"),
            "Success rates of the coverage and epsilon arms in each simulator (bars) and on "
            "the paper's real robot (markers).",
        )
        figure(
            doc,
            _plot_correlation(res, out / "table1_correlation.png"),
            "Correlation study: success against Q per grasp, and the rank correlations with "
            "their bootstrap 95 % intervals.",
        )
        figure(
            doc,
            _plot_consistency(res, out / "table1_consistency.png"),
            "Planner-execution consistency: trials of the top-5 force-closure grasps that "
            "survive settling.",
        )
    advance("table1: figures")
    write_json(doc, out / "table1.json")
    return doc
