"""The frame policy of task wrench clusters, shared by planning and validation.

The planner and the simulator both take disturbances in the object frame with torques about the
object's centre of mass. A cluster about another point is refused (its torques mean something
else, and Q or the simulated load would be silently wrong) unless the caller asks for the shift
(``shift_to_com=True``; CLI: ``--shift-to-com``), which moves the torques with
:func:`taskwrench.twc.frames.shift_reference`. A reference point within
:data:`REFERENCE_TOLERANCE` of the COM is used as it is.

A task recorded on *another* instance of the object (a third-party hammer whose mesh axes differ
from those of the one demonstrated) is in that instance's frame. :func:`frame_report` sets the
task's main directions beside the object's principal axes so the mismatch shows, and
:func:`rotate_task` (CLI: ``plan --task-rotation``) re-expresses the task in this object's frame
without converting the file again.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
from scipy.spatial.transform import Rotation

from taskwrench import _core
from taskwrench._quaternion import to_rotation
from taskwrench.tolerances import TASK_REFERENCE
from taskwrench.twc import TaskWrenchCluster, load_twc

__all__ = [
    "OBJECT_FRAMES",
    "REFERENCE_TOLERANCE",
    "about_center",
    "frame_report",
    "parse_rotation",
    "resolve_task",
    "rotate_task",
]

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


def parse_rotation(values: Any, name: str = "task_rotation") -> np.ndarray:
    """A rotation given as a (w, x, y, z) quaternion (4 numbers, normalised here) or a rotation
    vector (3 numbers, axis times angle in rad), as a matrix.

    Parameters
    ----------
    values : sequence of 3 or 4 float, or a string of them separated by commas or spaces
    name : str
        The argument's name, for messages.

    Returns
    -------
    (3, 3) float
        A proper rotation.

    Raises
    ------
    ValueError
        Not 3 or 4 finite numbers, or a zero quaternion.
    """
    if isinstance(values, str):
        parts = values.replace(",", " ").split()
        try:
            values = [float(x) for x in parts]
        except ValueError:
            raise ValueError(
                f"{name}: expected 4 numbers (quaternion w,x,y,z) or 3 (rotation vector, rad), "
                f"got {values!r}"
            ) from None
    v = np.asarray(values, dtype=float).ravel()
    if v.size not in (3, 4) or not np.all(np.isfinite(v)):
        raise ValueError(
            f"{name}: expected 4 numbers (quaternion w,x,y,z) or 3 (rotation vector, rad), got "
            f"{v.tolist()}"
        )
    if v.size == 3:
        return Rotation.from_rotvec(v).as_matrix()
    if np.linalg.norm(v) < 1e-12:
        raise ValueError(f"{name}: expected a non-zero quaternion, got {v.tolist()}")
    return to_rotation(v / np.linalg.norm(v), name).as_matrix()


def rotate_task(task: TaskWrenchCluster, rotation: Any) -> TaskWrenchCluster:
    """The task re-expressed in this object's frame, turned about its own reference point.

    Parameters
    ----------
    task : TaskWrenchCluster
        Disturbances in the frame of the object they were recorded on.
    rotation : (3, 3) float, or 3 or 4 numbers (:func:`parse_rotation`)
        R: the recorded object's axes in this object's frame (a wrench's force f becomes R f).

    Returns
    -------
    TaskWrenchCluster
        Still in the frame ``"object"`` (now this object's), torques about the same physical
        point (the reference point does not move: the rotation is about it); the step is in
        ``metadata.history`` (``"transform"``).
    """
    R = np.asarray(rotation, dtype=float)
    if R.shape != (3, 3):
        R = parse_rotation(rotation)
    c = np.asarray(task.reference_point, dtype=float)
    return task.transformed(R, translation=c - R @ c, frame=task.metadata.frame)


def _axes(matrix: np.ndarray, descending: bool) -> tuple[np.ndarray, np.ndarray]:
    values, vectors = np.linalg.eigh(matrix)
    order = np.argsort(values)[::-1] if descending else np.argsort(values)
    vectors = vectors[:, order]
    # One sign per axis: its largest component positive, so the print does not flip.
    signs = np.sign(vectors[np.argmax(np.abs(vectors), axis=0), range(3)])
    return values[order], vectors * np.where(signs == 0, 1.0, signs)


def frame_report(task: TaskWrenchCluster, obj: _core.PlanningObject) -> list[str]:
    """The task's main force directions beside the object's principal axes, both in the object
    frame, and the angle between the task's first direction and the object's nearest axis.

    Parameters
    ----------
    task : TaskWrenchCluster
    obj : PlanningObject

    Returns
    -------
    list of str
        Lines to print: the object's axes (longest first: smallest moment of inertia), the
        task's force directions (largest spread about the origin first) and mean force.
    """
    inertia = np.asarray(obj.mass.inertia, dtype=float)
    _, obj_axes = _axes(inertia, descending=False)
    f = np.asarray(task.wrenches, dtype=float)[:, :3]
    moment = f.T @ f / max(len(f), 1)
    spread, task_axes = _axes(moment, descending=True)
    mean = f.mean(axis=0)

    def fmt(v: np.ndarray) -> str:
        return "[" + ", ".join(f"{x:+.2f}" for x in v) + "]"

    first = task_axes[:, 0]
    cosines = np.abs(obj_axes.T @ first)
    nearest = int(np.argmax(cosines))
    angle = float(np.degrees(np.arccos(np.clip(cosines[nearest], -1, 1))))
    return [
        "object principal axes (long to short): "
        + "  ".join(fmt(obj_axes[:, i]) for i in range(3)),
        "task force directions (main first):   "
        + "  ".join(fmt(task_axes[:, i]) for i in range(3))
        + f"; mean force {fmt(mean)} N",
        f"the task's main force direction is {angle:.0f} degrees from the object's "
        f"{('longest', 'middle', 'shortest')[nearest]} axis"
        + (
            " (a task recorded on another object whose axes differ: --task-rotation)"
            if angle > 20
            else ""
        ),
    ]
