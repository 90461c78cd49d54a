"""The one place the simulators read a :class:`~taskwrench.HandModel`'s kinematic tree and shapes.

Everything comes from the loaded model, whatever file it was loaded from (URDF, or MJCF through
:func:`taskwrench.planning.load_hand`): ``hand.description()`` is the native
``_core.HandDescription`` the model was built from (links with their collision shapes, joints
with type, parent and child link, origin, axis, range and mimic coupling). No record is copied
into Python classes: ``HandDescription``, ``JointInfo``, ``LinkInfo`` and ``ShapeInfo`` here are
the native classes. What this module adds is the check that the simulators can build the tree
(shape types) and that the tree rebuilt from the records reproduces the model's own forward
kinematics (``hand.link_poses_from_joints``) at a non-trivial posture, so the simulators never
build a hand that differs from the one the planner used.
"""

from __future__ import annotations

import math

import numpy as np

from taskwrench import _core

__all__ = ["HandDescription", "JointInfo", "LinkInfo", "ShapeInfo", "hand_description"]

#: A hand's tree as the simulators build it (``hand.description()``).
HandDescription = _core.HandDescription
#: One joint (``parent``/``child`` link indices, ``origin``, ``axis``, ``lower``, ``upper``,
#: ``mimic`` index or -1, ``multiplier``, ``offset``).
JointInfo = _core.HandJoint
#: One link (``name``, ``parent_joint``, ``shapes``).
LinkInfo = _core.HandLink
#: One collision shape (``type``, ``pose``, ``half_sizes``, ``points``).
ShapeInfo = _core.HandShape

# The shapes the simulators build (the native planes and triangle meshes are not hand shapes).
_SHAPE_TYPES = ("box", "cylinder", "capsule", "sphere", "convex_hull")


def joint_transform(j: JointInfo, value: float) -> np.ndarray:
    """Child link frame in the parent link frame at this joint value, (4, 4)."""
    M = np.eye(4)
    if j.type in ("revolute", "continuous"):
        a = np.asarray(j.axis, dtype=float)
        K = np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
        M[:3, :3] = np.eye(3) + math.sin(value) * K + (1 - math.cos(value)) * K @ K
    elif j.type == "prismatic":
        M[:3, 3] = value * np.asarray(j.axis, dtype=float)
    return np.asarray(j.origin) @ M


def hand_description(hand: _core.HandModel) -> HandDescription:
    """The tree of ``hand`` (``hand.description()``), checked for the simulators.

    Raises
    ------
    ValueError
        A collision shape the simulators cannot build, or a tree whose forward kinematics
        differ from the model's.
    """
    desc = hand.description()
    for link in desc.links:
        for shape in link.shapes:
            if shape.type not in _SHAPE_TYPES:
                raise ValueError(
                    f"hand: link {link.name!r}: collision shape type {shape.type!r} is not one "
                    "the simulators build"
                )
    _check_kinematics(hand, desc)
    return desc


def link_poses(
    desc: HandDescription, values: np.ndarray, root: np.ndarray | None = None
) -> np.ndarray:
    """World poses of every link, (n_links, 4, 4), for every joint's value."""
    joints = desc.joints
    poses: list[np.ndarray | None] = [None] * len(desc.links)
    poses[desc.root] = np.eye(4) if root is None else np.asarray(root, dtype=float)
    pending = list(range(len(joints)))
    while pending:
        rest = []
        for j in pending:
            info = joints[j]
            if poses[info.parent] is None:
                rest.append(j)
                continue
            poses[info.child] = poses[info.parent] @ joint_transform(info, float(values[j]))
        if len(rest) == len(pending):
            raise ValueError("hand: the joint tree has a link that no chain reaches")
        pending = rest
    return np.array(poses)


def _check_kinematics(hand: _core.HandModel, desc: HandDescription) -> None:
    # A posture away from 0 and from the limits exercises every axis and origin.
    n = len(desc.joints)
    values = np.array([0.3 + 0.05 * (j % 5) for j in range(n)])
    mine = link_poses(desc, values)
    theirs = np.asarray(hand.link_poses_from_joints(values), dtype=float)
    err = float(np.abs(mine - theirs).max())
    if err > 1e-6:
        raise ValueError(
            f"hand: the joint records of {hand.name!r} do not reproduce its forward "
            f"kinematics (they differ by {err:.3g})"
        )
