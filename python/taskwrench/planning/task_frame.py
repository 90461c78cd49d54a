"""The frame policy of task wrench clusters, shared by planning and validation.

The planner and the simulator both take disturbances in the object frame with torques about the
object's centre of mass. A cluster about another point is refused (its torques mean something
else, and Q or the simulated load would be silently wrong) unless the caller asks for the shift
(``shift_to_com=True``; CLI: ``--shift-to-com``), which moves the torques with
:func:`taskwrench.twc.frames.shift_reference`. A reference point within
:data:`REFERENCE_TOLERANCE` of the COM is used as it is.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from taskwrench import _core
from taskwrench.tolerances import TASK_REFERENCE
from taskwrench.twc import TaskWrenchCluster, load_twc

__all__ = ["OBJECT_FRAMES", "REFERENCE_TOLERANCE", "about_center", "resolve_task"]

# How far (m) a TWC's torque reference point may sit from the object's COM and still be used as
# it is (taskwrench.tolerances).
REFERENCE_TOLERANCE = TASK_REFERENCE
OBJECT_FRAMES = ("object",)


def about_center(
    task: TaskWrenchCluster, center: Any, shift_to_com: bool = False
) -> TaskWrenchCluster:
    """The cluster in the object frame with torques about ``center``, by the frame policy.

    Parameters
    ----------
    task : TaskWrenchCluster
        Disturbances, N and N*m.
    center : (3,) float, m
        The object's centre of mass (``PlanningObject.center``).
    shift_to_com : bool, default False
        Move the torques of a cluster about another point to ``center`` instead of refusing it.

    Returns
    -------
    TaskWrenchCluster
        ``task`` itself, or its shifted copy.

    Raises
    ------
    ValueError
        A cluster in another frame, or about a point farther than 1 mm from ``center`` without
        ``shift_to_com`` (naming the file and the offset).
    """
    meta = task.metadata
    name = meta.source or meta.task or "task wrench cluster"
    if meta.frame not in OBJECT_FRAMES:
        raise ValueError(
            f"task {name}: expected disturbances in the object frame ('object'), got frame "
            f"{meta.frame!r}; transform the cluster with TaskWrenchCluster.transformed first"
        )
    c = np.asarray(center, dtype=float)
    ref = np.asarray(task.reference_point, dtype=float)
    offset = float(np.linalg.norm(ref - c))
    if offset <= REFERENCE_TOLERANCE:
        return task
    if shift_to_com:
        return task.shifted(c)
    raise ValueError(
        f"task {name}: expected torques about the object's centre of mass "
        f"{np.round(c, 5).tolist()} m, got reference point {np.round(ref, 5).tolist()} m "
        f"({1000 * offset:.1f} mm away); use task.shifted(obj.center) or shift_to_com=True "
        f"(CLI: --shift-to-com)"
    )


def resolve_task(
    task: Any, obj: _core.PlanningObject, shift_to_com: bool = False
) -> tuple[_core.Disturbances, str]:
    """The task's disturbances about the object's COM, checked.

    Parameters
    ----------
    task : TaskWrenchCluster, path to a TWC file, Disturbances or (L, 6) array
        Disturbances (N, N*m) in the object frame. A cluster goes through :func:`about_center`;
        arrays and Disturbances are taken to be about ``obj.center`` already.
    obj : PlanningObject
    shift_to_com : bool, default False
        See :func:`about_center`.

    Returns
    -------
    (Disturbances, str)
        The native disturbances and a description of where they came from.

    Raises
    ------
    ValueError
        A cluster in another frame or about another point (naming the file), or an array of the
        wrong shape or with non-finite values.
    """
    if isinstance(task, (str, Path)):
        task = load_twc(task)
    if isinstance(task, TaskWrenchCluster):
        meta = task.metadata
        return about_center(task, obj.center, shift_to_com).disturbances, (
            meta.source or meta.task or "task wrench cluster"
        )
    if isinstance(task, _core.Disturbances):
        return task, f"{len(task)} disturbances"
    w = np.asarray(task, dtype=float)
    if w.ndim != 2 or w.shape[1] != 6 or w.shape[0] == 0:
        raise ValueError(
            f"task: expected a TaskWrenchCluster or an (L >= 1, 6) array of "
            f"disturbances, got shape {w.shape}"
        )
    if not np.all(np.isfinite(w)):
        raise ValueError("task: expected finite disturbances, got NaN or inf")
    return _core.Disturbances(w), f"{w.shape[0]} disturbances"
