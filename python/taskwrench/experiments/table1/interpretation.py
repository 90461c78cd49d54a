"""The interpretation of Table 1: one paragraph generated from the measured numbers (nothing in it
is fixed in advance)."""

from __future__ import annotations

from typing import Any

from taskwrench.experiments.common import fmt

__all__ = ["interpretation"]

_NAMES = {"bullet": "Bullet", "mujoco": "MuJoCo"}


def _verdict(a: float, b: float) -> str:
    """How rate ``a`` compares with rate ``b``, as the sentence says it."""
    return "more often than" if a > b else "less often than" if a < b else "as often as"


def interpretation(res: dict[str, Any]) -> str:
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
        verdict = _verdict(c, e)
        p = o["fisher_p"]
        parts.append(
            f"{_NAMES[sim]}: coverage-optimal grasps succeeded {verdict} the epsilon arm, "
            f"{100 * c:.1f} % against {100 * e:.1f} % of {o['trials_per_arm']} trials (Fisher "
            f"p = {fmt(p)}, {'' if p is not None and p < 0.05 else 'not '}distinguishable from "
            "chance; trials share perturbations, so p is a rough guide)."
        )
        r = res["robust"]["overall"][sim]
        rc, re_ = r["coverage_rate"], r["epsilon_rate"]
        rp = r["fisher_p"]
        parts.append(
            f"With robust ranking ({res['robust']['samples']} perturbations), the robust-Q arm "
            f"succeeded {_verdict(rc, re_)} the robust-epsilon arm, {100 * rc:.1f} % against "
            f"{100 * re_:.1f} % (Fisher p = {fmt(rp)})."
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
