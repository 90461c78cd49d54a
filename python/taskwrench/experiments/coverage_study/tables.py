"""The tables of the coverage study: grasp counts, the correlation table with intervals, the
convergence check, Table 1 for both hands beside the paper's, and the parameters changed after
seeing results."""

from __future__ import annotations

from typing import Any

from taskwrench.experiments.common import fmt, table
from taskwrench.experiments.coverage_study.interpretation import best_predictor, goal_met
from taskwrench.experiments.table1.config import PAPER, PAPER_OVERALL

__all__ = ["DEFINITIONS", "add_tables", "corr_cell"]

#: What every number of the correlation table is (see :mod:`.stats`).
DEFINITIONS = (
    ("s_i*", "breaking scale of wrench w_i: the largest s at which the force-limited hand holds "
     "s w_i (ramped 0.1 s, held 0.3 s from the settled snapshot) within the slip thresholds; "
     "bracket doubling then 6 bisections (_core.CoverageRequest defaults)"),
    ("g(w_i), Q(k)", "the planner's gauge of the planned contacts (GraspWrenchSpace.gauge); Q(k) "
     "= share of the N wrenches with g <= k (eq. 9)"),
    ("g_hand(w_i), q_hand", "the fingertip force the hand needs against w_i from the hand LP "
     "(planning.hand_coverage.hand_gauges: friction cones and joint torque limits); the hand "
     "holds s w iff s g_hand <= F, F = fingertip_force; q_hand(s0) = share with s0 g_hand <= F"),
    ("c (N)", "the task's fitted budget: log c = mean(log s_i* + log g_i) over every bracketed "
     "wrench with s* > 0 of every grasp executed as planned"),
    ("s0", "c / k0: the scale at which Q_sim corresponds to Q(k0) under s* = c / g"),
    ("Q_sim(s0)", "share of a grasp's N wrenches with s_i* >= s0"),
    ("k_m", "measured: min_i s_i*; predicted 1 / max_i g_i (eq. 6) and F / max_i g_hand"),
    ("intervals", "percentile bootstrap 95 %, resampling grasps, seeded (table1.stats)"),
    ("not executed as planned", "drifted beyond the closing thresholds (close_slip_distance / "
     "close_slip_angle) on release and settling, or fewer than two pressing links: counted, "
     "no wrench applied, left out of every correlation"),
)  # fmt: skip


def corr_cell(c: dict[str, Any] | None) -> str:
    """``rho [lo, hi]``, or the note why it is undefined."""
    if not c:
        return "-"
    if c.get("rho") is None:
        return c.get("note") or "-"
    ci = "" if c.get("ci") is None else f" [{c['ci'][0]:+.2f}, {c['ci'][1]:+.2f}]"
    return f"{c['rho']:+.2f}{ci}"


def _within_cell(w: dict[str, Any]) -> str:
    if w["mean"] is None:
        return "-"
    ci = "" if w["ci"] is None else f" [{w['ci'][0]:+.2f}, {w['ci'][1]:+.2f}]"
    return f"{w['mean']:+.2f}{ci} sd {w['sd']:.2f}"


def add_tables(doc: dict[str, Any], res: dict[str, Any]) -> None:
    """Append the coverage study's tables, made from ``res``, to ``doc["tables"]``."""
    sims = res["simulators"]
    stats = res["statistics"]
    tasks = list(res["tasks"])
    table(doc, "Definitions", ["quantity", "definition"], [list(r) for r in DEFINITIONS])
    table(
        doc,
        "Grasps measured: force-closure candidates of the search, grasps measured (stratified "
        "over Q and epsilon), not executed as planned (drifted beyond the closing thresholds "
        "on release: counted, left out of every correlation), and wrenches",
        ["task", "k0 (N)", "force-closure candidates"]
        + [f"{s}: measured / not executed (drifted) / wrenches" for s in sims],
        [
            [t.replace("_", " "), fmt(res["tasks"][t]["k0"], 2)]
            + [str(res["tasks"][t]["force_closure_candidates"])]
            + [
                f"{stats[s]['tasks'][t]['grasps']} / {stats[s]['tasks'][t]['not_executed']} "
                f"({stats[s]['tasks'][t]['not_executed_drifted']}) / "
                f"{stats[s]['tasks'][t]['wrenches']}"
                for s in sims
            ]
            for t in tasks
        ],
    )
    rows = []
    for sim in sims:
        for scope in [*tasks, "pooled"]:
            st = stats[sim]["pooled"] if scope == "pooled" else stats[sim]["tasks"][scope]
            a = st["across"]
            best, clear = best_predictor(a["q_sim"])
            met = goal_met(a["q_sim"])[0] if scope != "pooled" else None
            rows.append(
                [
                    sim,
                    scope.replace("_", " "),
                    f"{st['executed']} ({st['not_executed']} out)",
                    _within_cell(st["within"]),
                    _within_cell(st["within_hand"]),
                    fmt(st.get("fitted_budget_n"), 2),
                    fmt(st.get("s0"), 3),
                    corr_cell(a["q_sim"]["q"]),
                    corr_cell(a["q_sim"]["q_hand"]),
                    corr_cell(a["q_sim"]["epsilon"]),
                    corr_cell(a["partial_q_given_epsilon"]),
                    corr_cell(a["partial_q_hand_given_epsilon"]),
                    corr_cell(a["k_m"]["q"]),
                    corr_cell(a["k_m"]["q_hand"]),
                    corr_cell(a["k_m"]["epsilon"]),
                    "-" if best is None else best + ("" if clear else " (overlaps)"),
                    "-" if met is None else fmt(met),
                ]
            )
    table(
        doc,
        "The correlation table (bootstrap 95 % intervals over grasps, seeded): within-grasp "
        "Spearman rho(s*, 1/g) and rho(s*, 1/g_hand), mean over grasps; the task's fitted "
        "budget c (N) and common scale s0 = c / k0; across grasps Spearman of Q_sim(s0) with "
        "Q(k0), q_hand(s0) and epsilon, partial rho given epsilon; the smallest breaking scale "
        "against 1/k_m, F/k_m_hand and epsilon; the best predictor and section 3's goal "
        "(rho >= 0.7 for Q or q_hand with an interval above epsilon's)",
        [
            "simulator",
            "task",
            "grasps",
            "within rho(s*, 1/g)",
            "within rho(s*, 1/g_hand)",
            "c (N)",
            "s0",
            "rho(Q_sim, Q)",
            "rho(Q_sim, q_hand)",
            "rho(Q_sim, epsilon)",
            "partial Q | eps",
            "partial q_hand | eps",
            "rho(min s*, 1/k_m)",
            "rho(min s*, 1/k_m hand)",
            "rho(min s*, eps)",
            "best",
            "goal met",
        ],
        rows,
    )
    conv = res.get("convergence")
    if conv:
        table(
            doc,
            "Convergence check (MuJoCo): internal step halved and hold time doubled; a wrench "
            "agrees when its s* moved by at most the bisection's resolution (target: 90 %)",
            ["task", "grasps", "internal step (s)", "hold (s)", "wrenches agreeing"],
            [
                [
                    conv["task"].replace("_", " "),
                    str(conv["grasps"]),
                    " -> ".join(f"{v:g}" for v in conv["internal_step_s"]),
                    " -> ".join(f"{v:g}" for v in conv["hold_time_s"]),
                    f"{conv['agree']}/{conv['wrenches_compared']}"
                    + (
                        ""
                        if conv["share_agree"] is None
                        else f" ({100 * conv['share_agree']:.0f} %)"
                    ),
                ]
            ],
        )
    t1 = res["table1"]
    if t1["tasks"]:
        n = t1["trials"]
        hands = t1["hands"]

        def pct(c: dict[str, Any]) -> str:
            return f"{100 * c['success_rate']:.0f} % ({c['successes']}/{n})"

        cols = ["task"]
        for mode in hands:
            for sim in sims:
                cols.append(f"{mode.replace('_', '-')}, {sim}: coverage / epsilon")
        cols.append("paper (real robot)")
        rows_t = []
        for t in t1["tasks"]:
            row = [t.replace("_", " ")]
            for mode in hands:
                for sim in sims:
                    c = hands[mode]["tasks"][t]["cells"][sim]
                    row.append(f"{pct(c['coverage'])} / {pct(c['epsilon'])}")
            row.append(f"{100 * PAPER[t][0]:.0f} % / {100 * PAPER[t][1]:.0f} %")
            rows_t.append(row)
        row = ["overall"]
        for mode in hands:
            for sim in sims:
                o = hands[mode]["overall"][sim]
                row.append(
                    f"{100 * o['coverage_rate']:.1f} % / {100 * o['epsilon_rate']:.1f} % "
                    f"(Fisher p {fmt(o['fisher_p'])})"
                )
        row.append(f"{100 * PAPER_OVERALL[0]:.1f} % / {100 * PAPER_OVERALL[1]:.1f} %")
        rows_t.append(row)
        table(
            doc,
            f"Table 1 again: the best-Q grasp and the epsilon arm, {n} trials per cell on the "
            "held-out demonstration, with today's non-backdrivable (ratchet) hand and with the "
            "force-limited hand (backdrivable=True), beside the paper's real-robot rates",
            cols,
            rows_t,
        )
    changed = res.get("changed_after_results") or []
    table(
        doc,
        "Protocol parameters changed after seeing results",
        ["parameter", "from", "to", "why"],
        [[c["parameter"], c["from"], c["to"], c["why"]] for c in changed]
        or [["none", "-", "-", "the native defaults of the coverage protocol, as first run"]],
    )
