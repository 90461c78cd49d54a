"""The one place that reads a :class:`~taskwrench.HandModel`'s kinematic tree and shapes.

Everything comes from the loaded model, whatever file it was loaded from (URDF, or MJCF through
:func:`taskwrench.planning.load_hand`): the joint records from ``hand.joints`` (type, parent and
child link, origin, axis, range, mimic coupling), the link names and the collision shapes from
``hand.link_names`` and ``hand.collision_shapes``. The tree rebuilt here is checked against the
model's own forward kinematics (``hand.link_poses_from_joints``) at a non-trivial posture, so the
simulators never build a hand that differs from the one the planner used. Shape types and size
conventions are translated in :func:`_shape` only, so a change of the native shape records touches
that one function.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

__all__ = ["HandDescription", "JointInfo", "LinkInfo", "ShapeInfo", "hand_description"]

_JOINT_TYPES = ("revolute", "continuous", "prismatic", "fixed")


@dataclass(frozen=True)
class ShapeInfo:
    """One collision shape in its link's frame.

    Attributes
    ----------
    type : {"box", "capsule", "cylinder", "sphere", "convex_hull"}
    pose : (4, 4) float, m
        Shape frame in the link frame (cylinders and capsules along the shape's z).
    half_sizes : (3,) float, m
        Box: half sides. Cylinder and capsule: (radius, half length of the axis or of the
        capsule's cylinder part, 0). Sphere: (radius, 0, 0). Convex hull: unused (zeros).
    points : (P, 3) float, m
        Convex hull vertices in the shape frame (empty otherwise).
    """

    type: str
    pose: np.ndarray
    half_sizes: np.ndarray
    points: np.ndarray


@dataclass(frozen=True)
class JointInfo:
    """One joint of the tree (``hand.joint_names`` order).

    Attributes
    ----------
    name : str
    type : {"revolute", "continuous", "prismatic", "fixed"}
    parent, child : int
        Link indices (``hand.link_names`` order).
    origin : (4, 4) float
        Child link frame in the parent link frame at joint value 0.
    axis : (3,) float
        Unit axis in the child (= joint) frame.
    lower, upper : float, rad or m
        Range (-inf, inf for continuous joints).
    mimic : int
        Index of the joint this one follows (-1: none); value = multiplier * leader + offset.
    multiplier, offset : float
    """

    name: str
    type: str
    parent: int
    child: int
    origin: np.ndarray
    axis: np.ndarray
    lower: float
    upper: float
    mimic: int = -1
    multiplier: float = 1.0
    offset: float = 0.0


@dataclass(frozen=True)
class LinkInfo:
    """One link: its name, the joint that moves it (-1 for the root) and its shapes."""

    name: str
    parent_joint: int
    shapes: list[ShapeInfo] = field(default_factory=list)


@dataclass(frozen=True)
class HandDescription:
    """A hand's tree as the simulators build it.

    Attributes
    ----------
    name : str
    links : list of LinkInfo
        ``hand.link_names`` order; parents before children.
    joints : list of JointInfo
        ``hand.joint_names`` order.
    root : int
        Index of the root link (the wrist, fixed in the world).
    """

    name: str
    links: list[LinkInfo]
    joints: list[JointInfo]
    root: int


def joint_transform(j: JointInfo, value: float) -> np.ndarray:
    """Child link frame in the parent link frame at this joint value, (4, 4)."""
    M = np.eye(4)
    if j.type in ("revolute", "continuous"):
        a = j.axis
        K = np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
        M[:3, :3] = np.eye(3) + math.sin(value) * K + (1 - math.cos(value)) * K @ K
    elif j.type == "prismatic":
        M[:3, 3] = value * j.axis
    return j.origin @ M


def _shape(d: dict) -> ShapeInfo:
    """One native collision shape (half sizes already, as everywhere) as ShapeInfo."""
    kind = str(d["type"])
    pose = np.asarray(d["origin"], dtype=float)
    points = np.asarray(d.get("points", np.zeros((0, 3))), dtype=float).reshape(-1, 3)
    if kind not in ("box", "cylinder", "capsule", "sphere", "convex_hull"):
        raise ValueError(f"hand: collision shape type {kind!r} is not one the simulators build")
    return ShapeInfo(kind, pose, np.asarray(d["half_sizes"], dtype=float), points)


def _matrix(value, shape: tuple[int, ...], what: str) -> np.ndarray:
    m = np.asarray(value, dtype=float)
    if m.shape != shape or not np.all(np.isfinite(m)):
        raise ValueError(f"hand: {what}: expected finite values of shape {shape}, got {m.shape}")
    return m


def hand_description(hand) -> HandDescription:
    """The tree of ``hand`` (see the module docstring for where each part comes from).

    Raises
    ------
    ValueError
        A joint record the simulators cannot build (unknown type, zero axis, a link index out of
        range, not one root), or a tree whose forward kinematics differ from the model's.
    """
    link_names = list(hand.link_names)
    records = list(hand.joints)
    names = [str(r["name"]) for r in records]
    joints: list[JointInfo] = []
    for r in records:
        name, kind = str(r["name"]), str(r["type"])
        if kind not in _JOINT_TYPES:
            raise ValueError(
                f"hand: joint {name!r} has type {kind!r}, expected one of {_JOINT_TYPES}"
            )
        p, c = int(r["parent_link"]), int(r["child_link"])
        if not (0 <= p < len(link_names) and 0 <= c < len(link_names)):
            raise ValueError(f"hand: joint {name!r} names a link index the model does not have")
        axis = _matrix(r["axis"], (3,), f"joint {name!r} axis")
        if kind != "fixed":
            n = float(np.linalg.norm(axis))
            if n < 1e-12:
                raise ValueError(f"hand: joint {name!r} has a zero axis")
            axis = axis / n
        lower, upper = -math.inf, math.inf
        if kind in ("revolute", "prismatic"):
            lower, upper = float(r["lower"]), float(r["upper"])
        mimic = -1 if r["mimic"] is None else names.index(str(r["mimic"]))
        joints.append(
            JointInfo(
                name,
                kind,
                p,
                c,
                _matrix(r["origin"], (4, 4), f"joint {name!r} origin"),
                axis,
                lower,
                upper,
                mimic,
                float(r["multiplier"]),
                float(r["offset"]),
            )
        )
    parent_joint = [-1] * len(link_names)
    for j, info in enumerate(joints):
        parent_joint[info.child] = j
    roots = [i for i, pj in enumerate(parent_joint) if pj < 0]
    if len(roots) != 1:
        raise ValueError(f"hand: expected one root link, got {[link_names[i] for i in roots]}")
    shapes: list[list[ShapeInfo]] = [[] for _ in link_names]
    for d in hand.collision_shapes:
        shapes[int(d["link_index"])].append(_shape(d))
    links = [LinkInfo(n, parent_joint[i], shapes[i]) for i, n in enumerate(link_names)]
    desc = HandDescription(str(hand.name), links, joints, roots[0])
    _check_kinematics(hand, desc)
    return desc


def link_poses(
    desc: HandDescription, values: np.ndarray, root: np.ndarray | None = None
) -> np.ndarray:
    """World poses of every link, (n_links, 4, 4), for every joint's value."""
    poses: list[np.ndarray | None] = [None] * len(desc.links)
    poses[desc.root] = np.eye(4) if root is None else np.asarray(root, dtype=float)
    pending = list(range(len(desc.joints)))
    while pending:
        rest = []
        for j in pending:
            info = desc.joints[j]
            if poses[info.parent] is None:
                rest.append(j)
                continue
            poses[info.child] = poses[info.parent] @ joint_transform(info, float(values[j]))
        if len(rest) == len(pending):
            raise ValueError("hand: the joint tree has a link that no chain reaches")
        pending = rest
    return np.array(poses)


def _check_kinematics(hand, desc: HandDescription) -> None:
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
