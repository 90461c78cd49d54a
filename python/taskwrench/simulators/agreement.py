"""Both simulators on the same grasps and trials, and where they disagree.

Trial i of grasp g meets the same perturbation in Bullet and in MuJoCo (the same seed streams),
so the two outcomes of one trial can be compared one to one.
"""

from __future__ import annotations

from typing import Any

__all__ = ["FORMAT", "compare", "outcome_label", "table"]

FORMAT = "taskwrench.validation-agreement/1"


def outcome_label(trial: Any) -> str:
    """``"success"`` or the failure phase (one of ``_core.protocol.FAILURE_PHASES``)."""
    return "success" if trial.success else str(trial.failure)


def compare(results: dict[str, Any]) -> dict[str, Any]:
    """Per grasp, each simulator's success rate; per trial, whether they agree; the disagreements.

    Parameters
    ----------
    results : dict
        ``{"bullet": ValidationResult, "mujoco": ValidationResult}`` over the same grasps, trials
        and seed.

    Returns
    -------
    dict
        ``format``, ``simulators``, ``grasps`` (per grasp: ``index``, ``success_rate`` per
        simulator, ``agreement`` (fraction of trials with the same success)), ``agreement``
        (over every trial), ``both_success``, ``both_failure``, ``only`` (successes in one
        simulator only, per simulator), ``disagreements`` (grasp, trial, seed, each simulator's
        outcome label and failure time), and ``results`` (each simulator's ``to_dict``).
    """
    names = sorted(results)
    if names != ["bullet", "mujoco"]:
        raise ValueError(f"results: expected the keys bullet and mujoco, got {names}")
    b, m = results["bullet"], results["mujoco"]
    if len(b.grasps) != len(m.grasps) or b.trials != m.trials or b.seed != m.seed:
        raise ValueError(
            "results: expected the same grasps, trials and seed in both simulators, got "
            f"{len(b.grasps)}/{len(m.grasps)} grasps, {b.trials}/{m.trials} trials, "
            f"seeds {b.seed}/{m.seed}"
        )
    grasps, disagreements = [], []
    agree = both_ok = both_fail = 0
    only = {"bullet": 0, "mujoco": 0}
    for gb, gm in zip(b.grasps, m.grasps):
        same = 0
        for t, (tb, tm) in enumerate(zip(gb.trials, gm.trials)):
            if tb.success == tm.success:
                same += 1
                both_ok += int(tb.success)
                both_fail += int(not tb.success)
                continue
            only["bullet" if tb.success else "mujoco"] += 1
            disagreements.append(
                {
                    "grasp": gb.index,
                    "trial": t,
                    "seed": int(tb.seed),
                    "bullet": outcome_label(tb),
                    "mujoco": outcome_label(tm),
                    "bullet_failure_time": None if tb.success else float(tb.failure_time),
                    "mujoco_failure_time": None if tm.success else float(tm.failure_time),
                }
            )
        agree += same
        grasps.append(
            {
                "index": gb.index,
                "success_rate": {"bullet": gb.success_rate, "mujoco": gm.success_rate},
                "agreement": same / b.trials,
            }
        )
    n = len(b.grasps) * b.trials
    return {
        "format": FORMAT,
        "simulators": ["bullet", "mujoco"],
        "trials": b.trials,
        "seed": b.seed,
        "grasps": grasps,
        "agreement": agree / n,
        "both_success": both_ok,
        "both_failure": both_fail,
        "only": only,
        "disagreements": disagreements,
        "results": {"bullet": b.to_dict(), "mujoco": m.to_dict()},
    }


def table(doc: dict[str, Any]) -> str:
    """Per grasp success in each simulator and their agreement, then the disagreements."""
    rows = [
        f"{'grasp':>5} {'bullet':>7} {'mujoco':>7} {'agree':>6}  ({doc['trials']} trials, seed {doc['seed']})"
    ]
    for g in doc["grasps"]:
        r = g["success_rate"]
        rows.append(
            f"{g['index']:>5} {100 * r['bullet']:6.1f}% {100 * r['mujoco']:6.1f}% "
            f"{100 * g['agreement']:5.1f}%"
        )
    rows.append(
        f"agreement {100 * doc['agreement']:.1f} % of trials; success in Bullet only "
        f"{doc['only']['bullet']}, in MuJoCo only {doc['only']['mujoco']}"
    )
    for d in doc["disagreements"]:
        rows.append(
            f"  grasp {d['grasp']} trial {d['trial']}: bullet {d['bullet']}, mujoco {d['mujoco']}"
        )
    return "\n".join(rows)
