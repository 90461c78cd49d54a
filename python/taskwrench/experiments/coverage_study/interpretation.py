"""The interpretation of the coverage study: text generated from the measured numbers, saying
where Q predicts and where it does not, and which prediction (Q, q_hand, epsilon) ranks the
measured coverage best, task by task. Nothing in it is fixed in advance."""

from __future__ import annotations

from typing import Any

from taskwrench.experiments.coverage_study.stats import PREDICTORS

__all__ = ["best_predictor", "goal_met", "interpretation", "verdict"]

_NAMES = {"bullet": "Bullet", "mujoco": "MuJoCo"}
_LABEL = {"q": "Q", "q_hand": "q_hand", "epsilon": "epsilon"}
#: Section 3's goals: the within-grasp mean and the across-grasp rho, and how many tasks.
WITHIN_GOAL = 0.85
ACROSS_GOAL = 0.7
TASKS_GOAL = 4


def _ci(d: dict[str, Any] | None) -> str:
    if not d or d.get("ci") is None:
        return ""
    return f" [{d['ci'][0]:+.2f}, {d['ci'][1]:+.2f}]"


def _rho(d: dict[str, Any]) -> str:
    if d.get("rho") is None:
        return f"undefined ({d.get('note') or 'no data'})"
    return f"{d['rho']:+.2f}{_ci(d)}"


def verdict(d: dict[str, Any]) -> str:
    """``"predicts"`` (the 95 % interval lies above 0), ``"against"`` (below 0), ``"unclear"``
    (the interval includes 0) or ``"undefined"`` (no rho or no interval)."""
    if d.get("rho") is None or d.get("ci") is None:
        return "undefined"
    lo, hi = d["ci"]
    if lo > 0:
        return "predicts"
    if hi < 0:
        return "against"
    return "unclear"


def best_predictor(corr: dict[str, Any]) -> tuple[str | None, bool]:
    """The predictor of largest rho among ``corr`` (``{"q": ..., "q_hand": ..., "epsilon":
    ...}``), and whether its interval lies wholly above every other's (distinguished)."""
    have = {k: corr[k] for k in PREDICTORS if k in corr and corr[k].get("rho") is not None}
    if not have:
        return None, False
    best = max(have, key=lambda k: (have[k]["rho"], -PREDICTORS.index(k)))
    lo = have[best].get("ci")
    others = [v for k, v in have.items() if k != best]
    clear = lo is not None and all(v.get("ci") is not None and v["ci"][1] < lo[0] for v in others)
    return best, clear


def goal_met(corr: dict[str, Any]) -> tuple[bool, str | None]:
    """Section 3's across-grasp goal on one task: rho(Q_sim, Q) or rho(Q_sim, q_hand) at least
    0.7 with an interval wholly above rho(Q_sim, epsilon)'s. Returns (met, which)."""
    eps = corr.get("epsilon", {})
    for k in ("q", "q_hand"):
        d = corr.get(k, {})
        if d.get("rho") is None or d["rho"] < ACROSS_GOAL or d.get("ci") is None:
            continue
        if eps.get("rho") is None or (eps.get("ci") is not None and eps["ci"][1] < d["ci"][0]):
            return True, k
    return False, None


def _task_text(name: str, st: dict[str, Any], detailed: bool) -> str:
    w, a = st["within"], st["across"]
    parts = [f"{name}: {st['executed']} of {st['grasps']} grasps executed as planned"]
    if st["not_executed"]:
        parts[-1] += f" ({st['not_executed']} not, left out)"
    parts[-1] += "."
    if st["not_executed"] and "not_executed_drifted" in st:
        drift = st["not_executed_drifted"]
        median = st.get("median_not_executed_drift_mm")
        parts.append(
            f"Of those, {drift} drifted beyond the closing thresholds when released into the "
            "force-limited squeeze"
            + (f" (median drift {median:.0f} mm)" if median is not None else "")
            + (
                f" and {st['not_executed'] - drift} had fewer than two pressing links"
                if drift < st["not_executed"]
                else ""
            )
            + ": the planned contacts do not hold the object statically in this hand."
        )
    if w["mean"] is None:
        parts.append("No grasp gave a within-grasp correlation.")
        return " ".join(parts)
    parts.append(
        f"Within grasps rho(s*, 1/g) averages {w['mean']:+.2f}{_ci(w)} (sd {w['sd']:.2f}, "
        f"min {w['min']:+.2f}): "
        + (
            "at or above the 0.85 goal."
            if w["mean"] >= WITHIN_GOAL
            else "below the 0.85 goal: the gauge misorders this task's wrenches within a grasp."
        )
    )
    wh = st.get("within_hand", {})
    if detailed and wh.get("mean") is not None:
        parts.append(f"With the hand-aware gauge it averages {wh['mean']:+.2f}{_ci(wh)}.")
    corr = a["q_sim"]
    parts.append(
        "Across grasps Q_sim(s0) ranks with Q at "
        + _rho(corr["q"])
        + ", with q_hand at "
        + _rho(corr["q_hand"])
        + ", with epsilon at "
        + _rho(corr["epsilon"])
        + "."
    )
    v = verdict(corr["q"])
    parts.append(
        {
            "predicts": "Q predicts the measured coverage across grasps here.",
            "against": "Q ranks the measured coverage BACKWARDS here (interval below 0).",
            "unclear": "Q does not predict the measured coverage across grasps here "
            "(its interval includes 0).",
            "undefined": "Q's across-grasp correlation is undefined here.",
        }[v]
    )
    best, clear = best_predictor(corr)
    if best is not None:
        parts.append(
            f"Best: {_LABEL[best]}"
            + (
                ", its interval above the others'."
                if clear
                else ", though its interval overlaps another's, so the ranking of predictors is "
                "not settled."
            )
        )
    if detailed:
        met, which = goal_met(corr)
        parts.append(
            f"The across-grasp goal (>= {ACROSS_GOAL} and above epsilon) is "
            + (f"met by {_LABEL[which]}." if met else "not met.")
        )
        km = a["k_m"]
        parts.append(
            f"The smallest breaking scale ranks with 1/k_m at {_rho(km['q'])}, with the hand's "
            f"at {_rho(km['q_hand'])}, with epsilon at {_rho(km['epsilon'])}."
        )
        modes = []
        if st.get("wrenches_censored_high"):
            modes.append(
                f"{st['wrenches_censored_high']} of {st['wrenches']} wrenches held at the "
                "largest scale tried (censored)"
            )
        if st.get("wrenches_broke_at_min"):
            modes.append(f"{st['wrenches_broke_at_min']} broke at the smallest scale tried")
        if st.get("median_hand_ratio") is not None:
            modes.append(
                f"measured s* is {st['median_hand_ratio']:.2g} x the hand LP's absolute "
                "prediction (median)"
            )
        if st.get("fitted_budget_n") is not None and st.get("median_budget_reference_n"):
            modes.append(
                f"fitted budget c = {st['fitted_budget_n']:.3g} N against fingertip force x "
                f"pressing links {st['median_budget_reference_n']:.3g} N"
            )
        if modes:
            parts.append("Failure modes and scales: " + "; ".join(modes) + ".")
    return " ".join(parts)


def interpretation(res: dict[str, Any]) -> str:
    """The study's paragraphs from its results ``res`` (MuJoCo in detail, then Bullet, then the
    pooled numbers, the goals and Table 1 again)."""
    parts = []
    for sim in ("mujoco", "bullet"):
        if sim not in res["statistics"]:
            continue
        st = res["statistics"][sim]
        tasks = list(st["tasks"])
        if sim == "bullet":
            counts = sorted({st["tasks"][t]["grasps"] for t in tasks})
            parts.append(
                "Bullet, on fewer grasps (a stratified subset of MuJoCo's: "
                f"{'/'.join(str(c) for c in counts)} per task; its holds are slower)."
            )
        else:
            parts.append(f"{_NAMES[sim]}.")
        for t in tasks:
            parts.append(_task_text(t.replace("_", " "), st["tasks"][t], detailed=sim == "mujoco"))
        parts.append(_task_text("Pooled", st["pooled"], detailed=False))
        if sim == "mujoco":
            met = [t for t in tasks if goal_met(st["tasks"][t]["across"]["q_sim"])[0]]
            wm = st["pooled"]["within"]["mean"]
            parts.append(
                f"Section 3's goals in MuJoCo: the across-grasp goal is met on {len(met)} of "
                f"{len(tasks)} tasks"
                + (f" ({', '.join(t.replace('_', ' ') for t in met)})" if met else "")
                + f", {'enough' if len(met) >= min(TASKS_GOAL, len(tasks)) else 'short of'} the "
                f"{min(TASKS_GOAL, len(tasks))} required; the pooled within-grasp mean is "
                + (
                    "undefined."
                    if wm is None
                    else f"{wm:+.2f} ({'at or above' if wm >= WITHIN_GOAL else 'below'} 0.85)."
                )
            )
            bests = {t: best_predictor(st["tasks"][t]["across"]["q_sim"])[0] for t in tasks}
            parts.append(
                "Best predictor by task: "
                + "; ".join(
                    f"{t.replace('_', ' ')} {_LABEL[b] if b else 'none'}" for t, b in bests.items()
                )
                + "."
            )
    t1 = res.get("table1")
    if t1 and t1.get("tasks"):
        for sim in res["simulators"]:
            r = t1["hands"]["ratchet"]["overall"][sim]
            f = t1["hands"]["force_limited"]["overall"][sim]
            parts.append(
                f"Table 1 in {_NAMES[sim]}: coverage / epsilon arm {100 * r['coverage_rate']:.0f}"
                f" / {100 * r['epsilon_rate']:.0f} % with the ratchet hand, "
                f"{100 * f['coverage_rate']:.0f} / {100 * f['epsilon_rate']:.0f} % force-limited "
                f"({r['trials_per_arm']} trials per arm)."
            )
    changed = res.get("changed_after_results") or []
    parts.append(
        "Protocol parameters changed after seeing results: "
        + ("; ".join(f"{c['parameter']} ({c['why']})" for c in changed) if changed else "none")
        + "."
    )
    return " ".join(parts)
