"""Why a grasp dropped while settling: the consistency trials' settle drops, each with the MuJoCo
closing replayed under the trial's perturbation (which planned contacts formed, with what force),
and their counts."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

__all__ = ["drop_counts", "lost_before_disturbance", "settle_drops", "why_dropped"]

# The failure phases of a grasp that did not hold its object through settling: pushed beyond the
# closing-drift thresholds while closing, or dropped under the weight.
_LOST = ("closing", "settle")


def lost_before_disturbance(trial: Any) -> bool:
    """Whether a trial did not hold its object through settling: it failed while closing
    (pushed beyond the closing-drift thresholds) or while settling (dropped under the weight).
    The one rule of planner-execution consistency (Table 1 and ``bench_settle.py``)."""
    return trial.failure in _LOST


def why_dropped(hand: Any, obj: Any, grasps: list[Any], result: Any) -> dict[Any, Any]:
    """For every MuJoCo closing or settle failure, replayed through the closing phase with the trial's
    perturbation: the planned contact links that did not form, the normal force and contact
    points of every link touching the object, the net force of the squeeze and how long the
    closing lasted."""
    from taskwrench.simulators.mujoco_exec import closing_diagnosis

    req = result.replay_options()
    out = {}
    for g, gv in zip(grasps, result.grasps):
        for i, t in enumerate(gv.trials):
            if not lost_before_disturbance(t):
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


def settle_drops(result: Any, why: dict[Any, Any]) -> list[dict[str, Any]]:
    """Every trial of ``result`` (a validation) that failed while closing or settling (``phase``):
    when, the object's drift while closing and settling (mm, degrees), and the replay of
    :func:`why_dropped` for that (grasp, trial) when ``why`` has one."""
    return [
        {
            "grasp": g.index,
            "trial": i,
            "phase": t.failure,
            "failure_time_s": float(t.failure_time),
            "close_slip_mm": 1000 * float(t.close_slip_distance),
            "close_slip_deg": math.degrees(t.close_slip_angle),
            "settle_slip_mm": 1000 * float(t.settle_slip_distance),
            "settle_slip_deg": math.degrees(t.settle_slip_angle),
            **why.get((g.index, i), {}),
        }
        for g in result.grasps
        for i, t in enumerate(g.trials)
        if lost_before_disturbance(t)
    ]


def drop_counts(drops: list[dict[str, Any]]) -> dict[str, int]:
    """Of the replayed drops: how many had a planned contact missing after closing, and how many
    ended as a pinch between at most two links (which the weight turns about their line)."""
    return {
        "drops_with_a_planned_contact_missing": sum(
            bool(d.get("planned_links_missing")) for d in drops
        ),
        "drops_as_a_two_link_pinch": sum(len(d.get("links_after_closing", ())) <= 2 for d in drops),
    }
