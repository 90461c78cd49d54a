"""Grasp planning for a task (paper section 2.6): load an object and a hand, describe the search
with a :class:`PlanRequest`, and get ranked :class:`GraspResult` objects back.

Quick tour::

    from taskwrench import planning
    hand = planning.load_hand("barrett")
    obj = planning.load_object("pencil.ply")            # pencil.regions.json beside it
    task = taskwrench.load_twc("writing.csv").shifted(obj.center)
    result = planning.plan(hand, obj, task, planning.PlanRequest(objective="coverage"))
    print(result.table())
    result.save_json("plan.json")
    planning.plot_grasp(result.best, hand, obj, "best.png")
"""

from taskwrench.planning.hand_coverage import (
    contact_jacobians,
    hand_gauges,
    hand_scales,
    q_hand,
    q_hand_curve,
)
from taskwrench.planning.models import (
    BUNDLED_HANDS,
    default_preshapes,
    hand_files,
    load_hand,
    load_object,
    load_recorded_hand,
)
from taskwrench.planning.plotting import grasp_html, plot_grasp, plot_q_k
from taskwrench.planning.request import OBJECTIVES, PlanRequest
from taskwrench.planning.result import GraspResult, PlanResult, load_plan_json
from taskwrench.planning.search import optimize, plan, rerank, resolve_task

__all__ = [
    "BUNDLED_HANDS",
    "OBJECTIVES",
    "GraspResult",
    "PlanRequest",
    "PlanResult",
    "contact_jacobians",
    "default_preshapes",
    "grasp_html",
    "hand_files",
    "hand_gauges",
    "hand_scales",
    "load_hand",
    "load_object",
    "load_plan_json",
    "load_recorded_hand",
    "optimize",
    "plan",
    "plot_grasp",
    "plot_q_k",
    "q_hand",
    "q_hand_curve",
    "rerank",
    "resolve_task",
]
