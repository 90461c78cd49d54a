"""MJCF hands: the kinematic tree and collision geometry of a MuJoCo model, read with the
``mujoco`` package (its own compiler resolves defaults, includes, units and meshes).

The result is a *hand description*: plain lists of links and joints in the URDF convention (one
joint per link, the child frame at the joint), which :func:`taskwrench._core.build_hand` turns
into the same native ``HandModel`` a URDF gives. Forward kinematics then comes from the native
model only.

What is taken:

* bodies below the chosen root body, and their hinge and slide joints with ranges (a body with
  several joints becomes a chain of frame links, one joint each; unlimited hinges are
  continuous); ball and free joints are refused (a free joint marks an object, not a hand part);
* collision geoms (``contype`` or ``conaffinity`` non-zero): box, sphere, capsule, cylinder,
  ellipsoid (as points on its surface, a convex hull) and mesh (its convex hull, as MuJoCo
  collides it); planes, height fields and SDFs are skipped with a note;
* joint equality constraints (``y = a0 + a1 x``, active at load) as mimic couplings, and tendon
  equality constraints on a two-joint fixed tendon the same way, since both are exact;
* actuated two-joint fixed tendons as *proposed* couplings (equal shares of the tendon length),
  which :func:`taskwrench.planning.draft.draft_sidecar` writes into the sidecar.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from taskwrench._extras import import_extra
from taskwrench._quaternion import to_rotation

__all__ = ["MjcfHand", "default_root_body", "read_mjcf"]

# mjtJoint, mjtGeom, mjtEq, mjtWrap and mjtTrn values (stable across MuJoCo releases).
_FREE, _BALL, _SLIDE, _HINGE = 0, 1, 2, 3
_SPHERE, _CAPSULE, _ELLIPSOID, _CYLINDER, _BOX, _MESH = 2, 3, 4, 5, 6, 7
_EQ_JOINT, _EQ_TENDON = 2, 3
_WRAP_JOINT = 1
_TRN_TENDON = 3
ELLIPSOID_POINTS = 64  # surface points standing for an ellipsoid's convex hull


@dataclass
class MjcfHand:
    """A hand read from an MJCF file.

    Attributes
    ----------
    description : dict
        ``{"name", "source", "links": [...], "joints": [...]}`` for ``_core.build_hand``.
    root_body : str
        The body the hand hangs from (its own joints to its parent are dropped).
    couplings : dict
        Proposed couplings ``{joint: {"follows": leader, "ratio": r, "offset": o, "note": ...}}``
        from actuated fixed tendons; exact couplings (equality constraints) are mimics inside
        ``description`` already.
    notes : list of str
        What was skipped and why.
    """

    description: dict[str, Any]
    root_body: str
    couplings: dict[str, dict[str, Any]] = field(default_factory=dict)
    notes: list[str] = field(default_factory=list)


def _load(path: str | Path) -> Any:
    mujoco = import_extra("mujoco", "mujoco", "loading an MJCF hand")
    p = Path(path)
    if not p.is_file():
        raise ValueError(f"hand MJCF '{p}': expected a readable MJCF file, got no such file")
    try:
        return mujoco.MjModel.from_xml_path(str(p))
    except ValueError as error:
        # MuJoCo's message already says the element and line; keep it whole.
        raise ValueError(f"hand MJCF '{p}': MuJoCo rejects it: {error}") from None


def _pose(pos: np.ndarray, quat_wxyz: np.ndarray) -> np.ndarray:
    """4x4 pose of a MuJoCo position and (w, x, y, z) quaternion (MuJoCo's order is ours)."""
    T = np.eye(4)
    T[:3, :3], T[:3, 3] = to_rotation(quat_wxyz, "quat").as_matrix(), pos
    return T


def _translation(v: np.ndarray) -> np.ndarray:
    T = np.eye(4)
    T[:3, 3] = v
    return T


def _name(model: Any, kind: str, i: int, fallback: str) -> str:
    name = getattr(model, kind)(i).name
    return name or f"{fallback}{i}"


def _children(model: Any) -> dict[int, list[int]]:
    kids: dict[int, list[int]] = {}
    for b in range(1, model.nbody):
        kids.setdefault(int(model.body_parentid[b]), []).append(b)
    return kids


def _moving_joints(model: Any, body: int) -> list[int]:
    start, count = int(model.body_jntadr[body]), int(model.body_jntnum[body])
    return [j for j in range(start, start + count) if model.jnt_type[j] in (_SLIDE, _HINGE)]


def default_root_body(model: Any) -> int:
    """The body a hand hangs from when the user names none: the parent of the first body (in
    depth-first file order) with a hinge or slide joint, skipping free-floating subtrees
    (objects); the first such body itself when its parent is the world."""
    kids = _children(model)

    def walk(b: int) -> int | None:
        for c in kids.get(b, []):
            start, count = int(model.body_jntadr[c]), int(model.body_jntnum[c])
            if any(model.jnt_type[j] == _FREE for j in range(start, start + count)):
                continue
            if _moving_joints(model, c):
                return c
            found = walk(c)
            if found is not None:
                return found
        return None

    first = walk(0)
    if first is None:
        raise ValueError("expected a body with hinge or slide joints (the hand), got none")
    parent = int(model.body_parentid[first])
    return first if parent == 0 else parent


def _shape(model: Any, g: int, offset: np.ndarray, notes: list[str], body: str) -> dict | None:
    kind, size = int(model.geom_type[g]), np.asarray(model.geom_size[g], dtype=float)
    origin = offset @ _pose(model.geom_pos[g], model.geom_quat[g])
    # MJCF geom sizes are half sizes, as the hand description's are: passed on unchanged.
    if kind == _BOX:
        return {"type": "box", "origin": origin, "half_sizes": size}
    if kind == _SPHERE:
        return {"type": "sphere", "origin": origin, "half_sizes": [size[0], 0.0, 0.0]}
    if kind == _CAPSULE:
        return {"type": "capsule", "origin": origin, "half_sizes": [size[0], size[1], 0.0]}
    if kind == _CYLINDER:
        return {"type": "cylinder", "origin": origin, "half_sizes": [size[0], size[1], 0.0]}
    if kind == _ELLIPSOID:
        # A Fibonacci sphere scaled to the semi-axes: evenly spread, deterministic points.
        i = np.arange(ELLIPSOID_POINTS) + 0.5
        phi = np.arccos(1 - 2 * i / ELLIPSOID_POINTS)
        theta = np.pi * (1 + 5**0.5) * i
        unit = np.column_stack(
            [np.cos(theta) * np.sin(phi), np.sin(theta) * np.sin(phi), np.cos(phi)]
        )
        return {"type": "convex_hull", "origin": origin, "points": unit * size}
    if kind == _MESH:
        m = int(model.geom_dataid[g])
        start, count = int(model.mesh_vertadr[m]), int(model.mesh_vertnum[m])
        points = np.asarray(model.mesh_vert[start : start + count], dtype=float)
        return {"type": "convex_hull", "origin": origin, "points": points}
    notes.append(f"body {body!r}: geom {g} of type {kind} skipped (not a convex hand shape)")
    return None


def read_mjcf(path: str | Path, body: str | None = None) -> MjcfHand:
    """Read a hand from an MJCF file: the subtree under ``body``.

    Parameters
    ----------
    path : path
        The MJCF (``.xml``) file; it may hold a whole scene (tables, objects, an arm).
    body : str, optional
        The body the hand hangs from (usually the palm or a mount). Its joints to its parent
        are dropped, so it is the hand's fixed root. Default: :func:`default_root_body`.

    Returns
    -------
    MjcfHand

    Raises
    ------
    ValueError
        A file MuJoCo rejects (its message, with the line), an unknown body name, no hand in
        the file, a ball or free joint inside the hand.
    """
    model = _load(path)
    notes: list[str] = []
    if body is None:
        root = default_root_body(model)
    else:
        root = next((b for b in range(model.nbody) if model.body(b).name == body), -1)
        if root < 0:
            names = [model.body(b).name for b in range(1, model.nbody)]
            raise ValueError(f"hand MJCF '{path}': body: expected one of {names}, got {body!r}")
    kids = _children(model)
    links: list[dict[str, Any]] = []
    joints: list[dict[str, Any]] = []
    joint_of: dict[int, str] = {}  # MuJoCo joint id -> our joint name

    def add_body(b: int, parent_link: int, parent_offset: np.ndarray) -> None:
        name = _name(model, "body", b, "body")
        body_in_parent = parent_offset @ _pose(model.body_pos[b], model.body_quat[b])
        moving = _moving_joints(model, b)
        start, count = int(model.body_jntadr[b]), int(model.body_jntnum[b])
        for j in range(start, start + count):
            if model.jnt_type[j] in (_FREE, _BALL):
                kind = "free" if model.jnt_type[j] == _FREE else "ball"
                raise ValueError(
                    f"hand MJCF '{path}': joint {_name(model, 'joint', j, 'joint')!r} of body "
                    f"{name!r}: expected hinge or slide joints in the hand, got a {kind} joint "
                    "(name the hand's root body with --body)"
                )
        link, offset = parent_link, body_in_parent
        for k, j in enumerate(moving):
            pivot = np.asarray(model.jnt_pos[j], dtype=float)
            jname = _name(model, "joint", j, "joint")
            child = len(links)
            links.append(
                {"name": name if k == len(moving) - 1 else f"{name}__{jname}", "shapes": []}
            )
            hinge = model.jnt_type[j] == _HINGE
            limited = bool(model.jnt_limited[j])
            lo, hi = (float(v) for v in model.jnt_range[j]) if limited else (-np.inf, np.inf)
            joints.append(
                {
                    "name": jname,
                    "type": ("revolute" if limited else "continuous") if hinge else "prismatic",
                    "parent": link,
                    "child": child,
                    "origin": offset @ _translation(pivot),
                    "axis": np.asarray(model.jnt_axis[j], dtype=float),
                    "lower": lo,
                    "upper": hi,
                    "mimic": None,
                }
            )
            joint_of[j] = jname
            link, offset = child, _translation(-pivot)
        if not moving:
            child = len(links)
            links.append({"name": name, "shapes": []})
            joints.append(
                {
                    "name": f"{name}__fixed",
                    "type": "fixed",
                    "parent": link,
                    "child": child,
                    "origin": offset,
                    "axis": np.array([1.0, 0.0, 0.0]),
                    "lower": 0.0,
                    "upper": 0.0,
                    "mimic": None,
                }
            )
            link, offset = child, np.eye(4)
        add_geoms(b, link, offset, name)
        for c in kids.get(b, []):
            add_body(c, link, offset)

    def add_geoms(b: int, link: int, offset: np.ndarray, name: str) -> None:
        start, count = int(model.body_geomadr[b]), int(model.body_geomnum[b])
        for g in range(start, start + count):
            if model.geom_contype[g] == 0 and model.geom_conaffinity[g] == 0:
                continue  # visual only
            shape = _shape(model, g, offset, notes, name)
            if shape is not None:
                links[link]["shapes"].append(shape)

    root_name = _name(model, "body", root, "body")
    links.append({"name": root_name, "shapes": []})
    add_geoms(root, 0, np.eye(4), root_name)
    for c in kids.get(root, []):
        add_body(c, 0, np.eye(4))
    if not joint_of:
        raise ValueError(
            f"hand MJCF '{path}': expected hinge or slide joints below body {root_name!r}, got none"
        )
    by_name = {jt["name"]: jt for jt in joints}

    def tendon_joints(t: int) -> list[tuple[str, float]] | None:
        start, count = int(model.tendon_adr[t]), int(model.tendon_num[t])
        out = []
        for w in range(start, start + count):
            if model.wrap_type[w] != _WRAP_JOINT:
                return None  # a spatial tendon: no linear coupling
            j = int(model.wrap_objid[w])
            if j not in joint_of:
                return None
            out.append((joint_of[j], float(model.wrap_prm[w])))
        return out

    constrained_tendons = set()
    for e in range(model.neq):
        if not model.eq_active0[e]:
            continue
        kind, a, b = int(model.eq_type[e]), int(model.eq_obj1id[e]), int(model.eq_obj2id[e])
        coef = np.asarray(model.eq_data[e][:5], dtype=float)
        if kind == _EQ_JOINT and a in joint_of and b in joint_of:
            if np.any(coef[2:] != 0):
                notes.append(
                    f"equality {e}: joint {joint_of[a]!r} follows {joint_of[b]!r} by a polynomial; "
                    "kept its linear part"
                )
            by_name[joint_of[a]]["mimic"] = {
                "joint": joint_of[b],
                "multiplier": float(coef[1]),
                "offset": float(coef[0]),
            }
        elif kind == _EQ_TENDON and b < 0:
            pair = tendon_joints(a)
            if pair and len(pair) == 2 and pair[1][1] != 0:
                (lead, ca), (follow, cb) = pair
                # ca q_lead + cb q_follow = a0 exactly.
                by_name[follow]["mimic"] = {
                    "joint": lead,
                    "multiplier": -ca / cb,
                    "offset": float(coef[0]) / cb,
                }
                constrained_tendons.add(a)
        elif kind in (_EQ_JOINT, _EQ_TENDON):
            notes.append(f"equality {e}: not a coupling between two hand joints; skipped")
    couplings: dict[str, dict[str, Any]] = {}
    actuated = {
        int(model.actuator_trnid[i][0])
        for i in range(model.nu)
        if int(model.actuator_trntype[i]) == _TRN_TENDON
    }
    for t in sorted(actuated - constrained_tendons):
        pair = tendon_joints(t)
        if not pair or len(pair) != 2 or pair[1][1] == 0:
            continue
        (lead, ca), (follow, cb) = pair
        if by_name[follow]["mimic"] is not None:
            continue
        couplings[follow] = {
            "follows": lead,
            "ratio": ca / cb,
            "offset": 0.0,
            "note": f"proposed from actuated tendon {_name(model, 'tendon', t, 'tendon')!r}: "
            "equal shares of its length",
        }
    description = {
        "name": Path(path).stem,
        "source": str(path),
        "links": links,
        "joints": joints,
    }
    return MjcfHand(description, root_name, couplings, notes)
