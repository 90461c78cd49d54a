"""The tables of Table 1 in the experiment's document: the success rates beside the paper's, the
arms' metrics, planner-execution consistency, the MuJoCo settle drops, the correlation study and
the agreement of the two simulators."""

from __future__ import annotations

from typing import Any

from taskwrench import _core
from taskwrench.experiments.common import fmt, table
from taskwrench.experiments.table1.config import PAPER, PAPER_OVERALL, TASKS

__all__ = ["add_tables"]


def add_tables(doc: dict[str, Any], res: dict[str, Any]) -> None:
    """Append every Table 1 table, made from the results ``res``, to ``doc["tables"]``."""
    sims = res["simulators"]
    tasks = res["tasks"]
    sizes = res["sizes"]
    n = sizes["trials"]

    def pct(r: dict[str, Any]) -> str:
        return f"{100 * r['success_rate']:.0f} % ({r['successes']}/{n})"

    def paper(t: str) -> str:
        return f"{100 * PAPER[t][0]:.0f} % / {100 * PAPER[t][1]:.0f} %"

    paper_overall = f"{100 * PAPER_OVERALL[0]:.1f} % / {100 * PAPER_OVERALL[1]:.1f} %"

    def overall_cells(o: dict[str, Any], with_p: bool = False) -> list[str]:
        """The two arms' overall rates (successes/trials), the coverage arm's with Fisher p."""
        p = f", Fisher p {fmt(o['fisher_p'], 3)}" if with_p and o["fisher_p"] is not None else ""
        return [
            f"{100 * o['coverage_rate']:.1f} % ({o['coverage_successes']}/{o['trials_per_arm']})"
            + p,
            f"{100 * o['epsilon_rate']:.1f} % ({o['epsilon_successes']}/{o['trials_per_arm']})",
        ]

    cols = ["task", "k0 (N)", "same grasp best by both"]
    for sim in sims:
        cols += [f"coverage arm, {sim}", f"epsilon arm, {sim}"]
    cols += ["paper coverage / epsilon (real robot)"]
    rows_t = []
    for t in TASKS:
        row = [t.replace("_", " "), fmt(tasks[t]["k0"], 2), fmt(tasks[t]["same_grasp_by_both"])]
        for sim in sims:
            row += [pct(tasks[t]["cells"][sim]["coverage"]), pct(tasks[t]["cells"][sim]["epsilon"])]
        row += [paper(t)]
        rows_t.append(row)
    row = ["overall", "", ""]
    for sim in sims:
        row += overall_cells(res["overall"][sim])
    row += [paper_overall]
    rows_t.append(row)
    table(
        doc,
        "Table 1 in simulation: success of the best-Q grasp and of the epsilon arm (a different "
        "grasp) on a held-out demonstration, beside the paper's real-robot rates",
        cols,
        rows_t,
    )
    rob = res["robust"]
    rows_r = []
    for t in TASKS:
        r = tasks[t]["robust"]
        row = [t.replace("_", " "), fmt(r["same_grasp_by_both"])]
        for arm in ("coverage", "epsilon"):
            g = r[arm]
            row += [
                f"{g['candidate_index']} ({fmt(g['robust_q'])} / {fmt(g['robust_epsilon'], 4)})"
            ]
        for sim in sims:
            row += [pct(r["cells"][sim]["coverage"]), pct(r["cells"][sim]["epsilon"])]
        row += [paper(t)]
        rows_r.append(row)
    row = ["overall", "", "", ""]
    for sim in sims:
        row += overall_cells(rob["overall"][sim], with_p=True)
    row += [paper_overall]
    rows_r.append(row)
    cols_r = [
        "task",
        "same grasp best by both",
        "robust Q arm: candidate (robust Q / robust epsilon)",
        "robust epsilon arm: candidate (robust Q / robust epsilon)",
    ]
    for sim in sims:
        cols_r += [f"robust Q arm, {sim}", f"robust epsilon arm, {sim}"]
    cols_r += ["paper coverage / epsilon (real robot)"]
    table(
        doc,
        f"Table 1 with robust ranking: each arm is the best grasp by the robust score of its own "
        f"metric over {rob['samples']} object-pose perturbations (robust_q against "
        f"robust_epsilon), the same held-out demonstration and trials",
        cols_r,
        rows_r,
    )
    table(
        doc,
        "The two arms' metrics",
        ["task", "arm", "candidate", "Q(k0)", "epsilon", "k_m (N)", "force closure", "contacts"]
        + [f"failed {' / '.join(_core.protocol.FAILURE_PHASES)}, {s}" for s in sims],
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
                " / ".join(
                    str(tasks[t]["cells"][s][arm]["failures"].get(phase, 0))
                    for phase in _core.protocol.FAILURE_PHASES
                )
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
                "Why each MuJoCo closing failure or settle drop of the consistency trials failed "
                "(phase 'closing': pushed beyond the closing-drift thresholds): the closing "
                "replayed with the trial's perturbation (links touching the object when the "
                "fingers had stalled, with normal force and contact points; planned contact "
                "links that did not form; the object's drift while closing)",
                [
                    "task",
                    "grasp",
                    "trial",
                    "phase",
                    "failed after (ms)",
                    "links after closing (N / points)",
                    "planned links missing",
                    "drift while closing (mm / deg)",
                ],
                [
                    [
                        t.replace("_", " "),
                        str(d["grasp"]),
                        str(d["trial"]),
                        d.get("phase", "settle"),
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
        f"over Q ({sizes['correlation_trials']} trials each, the first "
        f"{sizes['correlation_sequence']} samples of the held-out demonstration), bootstrap 95 % "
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
