"""The one place that reads a :class:`~taskwrench.HandModel`'s kinematic tree and shapes.

The native ``HandModel`` exposes its collision shapes (``collision_shapes``), joint names, DOF
limits and forward kinematics to Python, but not its joint records (type, axis, origin, parent and
child link, range, mimic coupling). Until it does, :func:`hand_description` reads those from the
URDF the hand was loaded from (``hand.urdf_path``) and checks them against the model: every joint
name in ``hand.joint_names`` order, and the forward kinematics of the tree rebuilt here against
``hand.link_poses_from_joints`` at a non-trivial posture, so a URDF that does not describe this
hand is refused instead of simulated. Shape types and size conventions are translated here only,
so a change of the native shape types touches this file alone.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from pathlib import Path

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


def _floats(text: str | None, n: int, what: str, default: tuple[float, ...]) -> np.ndarray:
    if text is None:
        return np.array(default, dtype=float)
    try:
        v = np.array([float(t) for t in text.split()], dtype=float)
    except ValueError:
        raise ValueError(f"{what}: expected {n} numbers, got {text!r}") from None
    if v.size != n or not np.all(np.isfinite(v)):
        raise ValueError(f"{what}: expected {n} finite numbers, got {text!r}")
    return v


def _rpy(r: float, p: float, y: float) -> np.ndarray:
    cr, sr, cp, sp, cy, sy = (
        math.cos(r),
        math.sin(r),
        math.cos(p),
        math.sin(p),
        math.cos(y),
        math.sin(y),
    )
    rx = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    ry = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
    rz = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
    return rz @ ry @ rx


def _origin(el: ET.Element | None, what: str) -> np.ndarray:
    T = np.eye(4)
    if el is None:
        return T
    T[:3, 3] = _floats(el.get("xyz"), 3, f"{what} origin xyz", (0.0, 0.0, 0.0))
    T[:3, :3] = _rpy(*_floats(el.get("rpy"), 3, f"{what} origin rpy", (0.0, 0.0, 0.0)))
    return T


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


def hand_description(hand) -> HandDescription:
    """The tree of ``hand`` (see the module docstring for where each part comes from).

    Raises
    ------
    ValueError
        The URDF is missing or does not describe this hand (joint names, structure or forward
        kinematics differ); the message names the file.
    """
    path = Path(str(getattr(hand, "urdf_path", "")))
    if not path.is_file():
        raise ValueError(
            f"hand: the MuJoCo scene reads the joint tree from the hand's URDF, and "
            f"{str(path)!r} is not a file"
        )
    try:
        root_el = ET.parse(path).getroot()
    except ET.ParseError as error:
        raise ValueError(f"hand: {path} is not valid XML: {error}") from None
    link_names = list(hand.link_names)
    link_index = {n: i for i, n in enumerate(link_names)}
    by_name = {}
    for el in root_el.findall("joint"):
        by_name[el.get("name")] = el
    joints: list[JointInfo] = []
    names = list(hand.joint_names)
    for name in names:
        el = by_name.get(name)
        if el is None:
            raise ValueError(f"hand: joint {name!r} of the model is not in {path}")
        kind = el.get("type", "")
        if kind not in _JOINT_TYPES:
            raise ValueError(
                f"hand: {path}: joint {name!r} has type {kind!r}, expected one of {_JOINT_TYPES}"
            )
        parent = el.find("parent")
        child = el.find("child")
        p = link_index.get(parent.get("link") if parent is not None else None)
        c = link_index.get(child.get("link") if child is not None else None)
        if p is None or c is None:
            raise ValueError(f"hand: {path}: joint {name!r} names a link the model does not have")
        axis = _floats(
            el.find("axis").get("xyz") if el.find("axis") is not None else None,
            3,
            f"{path}: joint {name!r} axis",
            (1.0, 0.0, 0.0),
        )
        if kind != "fixed":
            n = float(np.linalg.norm(axis))
            if n < 1e-12:
                raise ValueError(f"hand: {path}: joint {name!r} has a zero axis")
            axis = axis / n
        lower, upper = -math.inf, math.inf
        lim = el.find("limit")
        if kind in ("revolute", "prismatic") and lim is not None:
            lower = float(lim.get("lower", 0.0))
            upper = float(lim.get("upper", 0.0))
        mimic, mult, off = -1, 1.0, 0.0
        mim = el.find("mimic")
        if mim is not None:
            leader = mim.get("joint")
            if leader not in names:
                raise ValueError(f"hand: {path}: joint {name!r} mimics unknown joint {leader!r}")
            mimic = names.index(leader)
            mult = float(mim.get("multiplier", 1.0))
            off = float(mim.get("offset", 0.0))
        joints.append(
            JointInfo(
                name,
                kind,
                p,
                c,
                _origin(el.find("origin"), f"{path}: joint {name!r}"),
                axis,
                lower,
                upper,
                mimic,
                mult,
                off,
            )
        )
    parent_joint = [-1] * len(link_names)
    for j, info in enumerate(joints):
        parent_joint[info.child] = j
    roots = [i for i, pj in enumerate(parent_joint) if pj < 0]
    if len(roots) != 1:
        raise ValueError(
            f"hand: {path}: expected one root link, got {[link_names[i] for i in roots]}"
        )
    shapes: list[list[ShapeInfo]] = [[] for _ in link_names]
    for d in hand.collision_shapes:
        shapes[int(d["link_index"])].append(_shape(d))
    links = [LinkInfo(n, parent_joint[i], shapes[i]) for i, n in enumerate(link_names)]
    desc = HandDescription(str(hand.name), links, joints, roots[0])
    _check_kinematics(hand, desc, path)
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


def _check_kinematics(hand, desc: HandDescription, path: Path) -> None:
    # A posture away from 0 and from the limits exercises every axis and origin.
    n = len(desc.joints)
    values = np.array([0.3 + 0.05 * (j % 5) for j in range(n)])
    mine = link_poses(desc, values)
    theirs = np.asarray(hand.link_poses_from_joints(values), dtype=float)
    err = float(np.abs(mine - theirs).max())
    if err > 1e-6:
        raise ValueError(
            f"hand: {path} does not describe the loaded hand {hand.name!r}: its forward "
            f"kinematics differ by {err:.3g}"
        )
