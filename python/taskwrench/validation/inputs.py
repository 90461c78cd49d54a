"""What an execution takes in: a grasp in any accepted form, and the disturbance sequence of a
task or of the benchmark's directional protocol, with the gravity policy (the package docstring
of :mod:`taskwrench.validation` explains it)."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from taskwrench import _core
from taskwrench.planning.task_frame import about_center
from taskwrench.simulators import check_protocol
from taskwrench.twc import TaskWrenchCluster
from taskwrench.twc.cluster import as_wrench_array

__all__ = ["PROTOCOL_PARAMETERS", "as_grasp", "protocol_sequence", "task_sequence"]

_GRAVITY = ("included", "removed")
#: The parameters of the disturbance protocols (recorded in ``ValidationResult.options`` beside
#: the execution options; not execution options themselves).
PROTOCOL_PARAMETERS = ("demonstration", "shift_to_com", "directions_factor", "direction_seconds")


def as_grasp(
    hand: _core.HandModel, grasp: Any, name: str = "grasp"
) -> tuple[np.ndarray, np.ndarray]:
    """(wrist (4, 4), joints (n_joints,)) from a grasp in any of the accepted forms.

    Parameters
    ----------
    hand : HandModel
    grasp : tuple, dict or object
        ``(wrist, joints)``; a dict with ``"wrist"`` and ``"joints"``; or any object with
        ``wrist`` and ``joints`` attributes (``taskwrench.planning.GraspResult``, the native
        ``_GraspResult``). ``wrist``: (4, 4) pose of the hand's root link in the object frame, m.
        ``joints``: every joint's value (``hand.joint_names`` order), or the hand's ``n_dofs``
        actuated values, expanded by the URDF's mimic coupling.
    """
    if isinstance(grasp, dict):
        try:
            wrist, joints = grasp["wrist"], grasp["joints"]
        except KeyError as error:
            raise ValueError(
                f"{name}: expected the keys 'wrist' and 'joints', missing {error}"
            ) from None
    elif hasattr(grasp, "wrist") and hasattr(grasp, "joints"):
        wrist, joints = grasp.wrist, grasp.joints
    elif isinstance(grasp, (tuple, list)) and len(grasp) == 2:
        wrist, joints = grasp
    else:
        raise ValueError(
            f"{name}: expected (wrist, joints), a dict or an object with 'wrist' and "
            f"'joints', got {type(grasp).__name__}"
        )
    w = np.asarray(wrist, dtype=float)
    if w.shape != (4, 4):
        raise ValueError(f"{name}.wrist: expected a (4, 4) pose, got shape {w.shape}")
    q = np.asarray(joints, dtype=float).ravel()
    n_joints = len(hand.joint_names)
    if q.size != n_joints:
        if q.size == hand.n_dofs:
            q = np.asarray(hand.joint_positions(q), dtype=float)
        else:
            raise ValueError(
                f"{name}.joints: expected {n_joints} joint values (every joint of "
                f"hand {hand.name!r}) or {hand.n_dofs} DOF values, got {q.size}"
            )
    return np.ascontiguousarray(w), np.ascontiguousarray(q)


def task_sequence(
    task: Any,
    obj: _core.PlanningObject,
    sample_rate: float | None = None,
    task_gravity: str | None = None,
    demonstration: int | None = None,
    shift_to_com: bool = False,
) -> tuple[np.ndarray, float, str]:
    """The disturbance sequence of a task: (wrenches (K, 6), sample rate Hz, task gravity).

    Parameters
    ----------
    task : TaskWrenchCluster or (K, 6) array
        Disturbances, N and N m, object frame. A cluster follows the planner's frame policy
        (:func:`taskwrench.planning.task_frame.about_center`): about a point farther than 1 mm
        from the object's COM it is refused unless ``shift_to_com``; an array's torques must
        already be about the COM.
    obj : PlanningObject
    sample_rate : float, Hz, optional
        Default: the cluster's ``metadata.sample_rate``, else the median spacing of its
        timestamps, else 100 Hz (the paper's rate).
    task_gravity : {"included", "removed"}, optional
        Overrides the cluster's ``metadata.gravity``; for an array the default is "removed".
    demonstration : int, optional
        Keep only the samples of this demonstration (a cluster's ``labels``): a held-out
        demonstration.
    shift_to_com : bool, default False
        Move a cluster's torques to the object's COM instead of refusing a cluster about
        another point (CLI: ``--shift-to-com``).
    """
    if task_gravity is not None and task_gravity not in _GRAVITY:
        raise ValueError(f"task_gravity: expected 'included' or 'removed', got {task_gravity!r}")
    if isinstance(task, TaskWrenchCluster):
        task = about_center(task, obj.center, shift_to_com)
        m = task.metadata
        w = np.array(task.wrenches, dtype=float)
        if demonstration is not None:
            if task.labels is None:
                raise ValueError("demonstration: the task has no demonstration labels")
            keep = np.asarray(task.labels) == int(demonstration)
            if not keep.any():
                raise ValueError(
                    f"demonstration: no sample has label {demonstration} "
                    f"(labels present: {sorted(set(np.asarray(task.labels).tolist()))})"
                )
            w = w[keep]
        gravity = task_gravity or m.gravity
        if gravity not in _GRAVITY:
            raise ValueError(
                f"task: its metadata says gravity {m.gravity!r}; pass task_gravity='included' "
                "(the samples hold the object's weight) or 'removed' (they do not)"
            )
        rate = sample_rate or m.sample_rate
        if rate is None and task.timestamps is not None and len(task.timestamps) > 1:
            rate = 1.0 / float(np.median(np.diff(task.timestamps)))
    else:
        w = np.array(as_wrench_array(task, "task"), dtype=float)
        gravity = task_gravity or "removed"
        rate = sample_rate
    if demonstration is not None and not isinstance(task, TaskWrenchCluster):
        raise ValueError("demonstration: only a TaskWrenchCluster has demonstrations")
    if w.shape[0] < 1:
        raise ValueError("task: expected at least one disturbance sample, got 0")
    rate = _core.ExecutionRequest().sample_rate if rate is None else float(rate)
    if not (math.isfinite(rate) and rate > 0):
        raise ValueError(f"sample_rate: expected a number > 0 (Hz), got {rate}")
    return np.ascontiguousarray(w), rate, gravity


def protocol_sequence(
    protocol, task, obj, sample_rate, task_gravity, demonstration, options, shift_to_com=False
):
    """The disturbance sequence of a protocol: (wrenches (K, 6), rate Hz, task gravity, the
    options left for the simulator, the protocol's parameters as used).

    ``task``: the task's sequence (see :func:`taskwrench.validation.task_sequence`).
    ``directions``: :func:`taskwrench.simulators.protocols.directions_sequence` for the object's
    mass (``object_density`` x volume when that option is set), with ``directions_factor`` and
    ``direction_seconds`` taken from ``options``; ``task`` may then be None.
    """
    from taskwrench.simulators.protocols import (
        DIRECTION_SECONDS,
        DIRECTIONS_FACTOR,
        directions_sequence,
    )

    options = dict(options)
    factor = options.pop("directions_factor", None)
    seconds = options.pop("direction_seconds", None)
    if check_protocol(protocol) == "task":
        if factor is not None or seconds is not None:
            raise ValueError(
                "directions_factor, direction_seconds: only protocol='directions' takes them"
            )
        if task is None:
            raise ValueError("task: protocol='task' needs a disturbance sequence, got None")
        return (
            *task_sequence(task, obj, sample_rate, task_gravity, demonstration, shift_to_com),
            options,
            {"demonstration": demonstration, "shift_to_com": bool(shift_to_com)},
        )
    mass = _core._execution_object_mass(obj, float(options.get("object_density") or 0.0))
    factor = DIRECTIONS_FACTOR if factor is None else factor
    seconds = DIRECTION_SECONDS if seconds is None else seconds
    w, rate, gravity = directions_sequence(mass, options.get("gravity"), factor, seconds)
    params = {"directions_factor": float(factor), "direction_seconds": float(seconds)}
    return w, rate, gravity, options, params
