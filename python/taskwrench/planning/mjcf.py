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
  which :func:`taskwrench.planning.draft.draft_sidecar` writes into the sidecar;
* closed linkages (``connect`` equalities between two hand bodies, as a parallel gripper's
  four-bars): the *passive* joints (no actuator drives them, directly or through a tendon, and
  no equality couples them) are solved for, with MuJoCo's kinematics, at ``LOOP_SAMPLES``
  postures of each driving joint, and each becomes a mimic of the driving joint that moves it
  most, on the fitted line (exact for a parallelogram; the largest departure from the line is
  in the notes, and a fit worse than ``LOOP_FIT_TOL`` is refused). Passive joints no loop holds
  stay DOFs (a model without actuators says nothing about which joints are driven).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from taskwrench._extras import import_extra
from taskwrench._quaternion import to_rotation

__all__ = ["MjcfHand", "default_root_body", "hand_name", "read_mjcf"]

# mjtJoint, mjtGeom, mjtEq, mjtWrap and mjtTrn values (stable across MuJoCo releases).
_FREE, _BALL, _SLIDE, _HINGE = 0, 1, 2, 3
_SPHERE, _CAPSULE, _ELLIPSOID, _CYLINDER, _BOX, _MESH = 2, 3, 4, 5, 6, 7
_EQ_CONNECT, _EQ_JOINT, _EQ_TENDON = 0, 2, 3
_WRAP_JOINT = 1
_TRN_JOINT, _TRN_TENDON = 0, 3
_OBJ_BODY = 1
LOOP_SAMPLES = 9  # postures of the driving joint a closed linkage is solved at
LOOP_FIT_TOL = 0.02  # rad or m: a passive joint's largest departure from its fitted line
ELLIPSOID_POINTS = 64  # surface points standing for an ellipsoid's convex hull


@dataclass
class MjcfHand:
    """A hand read from an MJCF file.

    Attributes
    ----------
    description : dict
        ``{"name", "source", "links": [...], "joints": [...]}`` for ``_core.build_hand``: the
        dict form of ``_core.HandDescription`` (``HandDescription.from_dict`` reads it).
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


GENERIC_STEMS = ("right_hand", "left_hand", "hand", "scene", "model", "robot")


def hand_name(model: Any, path: str | Path) -> str:
    """The hand's name: the model's own (``<mujoco model="...">``) when it has one, else the
    file's stem, or its folder's name when the stem says nothing (Menagerie keeps
    ``shadow_hand/right_hand.xml``, ``leap_hand/right_hand.xml``)."""
    names = bytes(model.names)
    own = names[: names.index(b"\0")].decode("utf-8", "replace") if b"\0" in names else ""
    if own and own != "MuJoCo Model":
        return own
    p = Path(path)
    if p.stem.lower() in GENERIC_STEMS and p.resolve().parent.name:
        return p.resolve().parent.name
    return p.stem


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


def _close_loops(
    model: Any,
    path: str | Path,
    joint_of: dict[int, str],
    by_name: dict[str, dict[str, Any]],
    hand_bodies: set[int],
    tendon_joints: Any,
    notes: list[str],
) -> None:
    """Passive joints of closed linkages become mimics of their driving joint (see the module
    docstring)."""
    import mujoco
    from scipy.optimize import least_squares

    if model.nu == 0:
        return  # a kinematic file: nothing says which joints are driven
    driven = set()
    for i in range(model.nu):
        kind, target = int(model.actuator_trntype[i]), int(model.actuator_trnid[i][0])
        if kind == _TRN_JOINT and target in joint_of:
            driven.add(joint_of[target])
        elif kind == _TRN_TENDON:
            driven |= {j for j, _ in tendon_joints(target) or []}
    passive = [
        j for j, name in joint_of.items() if name not in driven and by_name[name]["mimic"] is None
    ]
    if not passive:
        return
    loops = [
        e
        for e in range(model.neq)
        if model.eq_active0[e]
        and int(model.eq_type[e]) == _EQ_CONNECT
        and int(model.eq_objtype[e]) == _OBJ_BODY
        and int(model.eq_obj1id[e]) in hand_bodies
        and int(model.eq_obj2id[e]) in hand_bodies
    ]
    data = mujoco.MjData(model)
    name_to_id = {name: j for j, name in joint_of.items()}

    def limits(j: int) -> tuple[float, float]:
        if model.jnt_limited[j]:
            return float(model.jnt_range[j][0]), float(model.jnt_range[j][1])
        return -np.inf, np.inf

    def reference(j: int) -> float:
        lo, hi = limits(j)
        return float(np.clip(0.0, lo, hi))

    def pose(values: dict[int, float]) -> None:
        q = dict(values)
        for _ in range(len(joint_of)):  # mimics of mimics: settle in as many passes
            for j, name in joint_of.items():
                m = by_name[name]["mimic"]
                if m is not None and name_to_id[m["joint"]] in q:
                    q[j] = m["offset"] + m["multiplier"] * q[name_to_id[m["joint"]]]
        for j, v in q.items():
            data.qpos[model.jnt_qposadr[j]] = v
        mujoco.mj_kinematics(model, data)

    def residual(x: np.ndarray, fixed: dict[int, float], unknown: list[int]) -> np.ndarray:
        pose({**fixed, **dict(zip(unknown, x))})
        out = []
        for e in loops:
            b1, b2 = int(model.eq_obj1id[e]), int(model.eq_obj2id[e])
            a1, a2 = model.eq_data[e][0:3], model.eq_data[e][3:6]
            p1 = data.xpos[b1] + data.xmat[b1].reshape(3, 3) @ a1
            p2 = data.xpos[b2] + data.xmat[b2].reshape(3, 3) @ a2
            out.append(p1 - p2)
        return np.concatenate(out) if out else np.zeros(0)

    held: set[int] = set()
    if loops and any(limits(j)[0] >= limits(j)[1] for j in passive):
        notes.append("connect equalities: a passive joint has an empty range; loops not solved")
        loops = []
    if loops:
        drivers = [
            j for j, name in joint_of.items() if j not in passive and by_name[name]["mimic"] is None
        ]
        lo_b = [limits(j)[0] for j in passive]
        hi_b = [limits(j)[1] for j in passive]
        best: dict[int, tuple[float, int, np.ndarray, np.ndarray]] = {}
        for d in drivers:
            lo, hi = limits(d)
            lo, hi = (lo, hi) if np.isfinite(lo) and np.isfinite(hi) else (-np.pi / 2, np.pi / 2)
            values = np.linspace(lo, hi, LOOP_SAMPLES)
            base = {j: reference(j) for j in drivers}
            x = np.array([reference(j) for j in passive])
            rows = []
            for v in values:
                fixed = {**base, d: float(v)}
                fit = least_squares(
                    residual, x, args=(fixed, passive), bounds=(lo_b, hi_b), xtol=1e-15,
                    ftol=1e-15, gtol=1e-15, diff_step=1e-7,
                )  # fmt: skip
                if np.abs(fit.fun).max(initial=0.0) > 1e-7:
                    rows = []
                    break
                x = fit.x
                rows.append(x.copy())
            if not rows:
                continue
            solved = np.array(rows)
            for k, j in enumerate(passive):
                span = float(np.ptp(solved[:, k]))
                if span > 1e-9 and span > best.get(j, (0.0,))[0]:
                    best[j] = (span, d, values, solved[:, k])
        for j, (_, d, values, q) in best.items():
            slope, offset = np.polyfit(values, q, 1)
            worst = float(np.abs(offset + slope * values - q).max())
            if worst > LOOP_FIT_TOL:
                raise ValueError(
                    f"hand MJCF '{path}': joint {joint_of[j]!r}: expected a closed linkage "
                    f"that moves it nearly linearly with {joint_of[d]!r}, got a departure of "
                    f"{worst:.3f} from the best line"
                )
            by_name[joint_of[j]]["mimic"] = {
                "joint": joint_of[d],
                "multiplier": float(slope),
                "offset": float(offset) if abs(offset) > 1e-9 else 0.0,
            }
            held.add(j)
            notes.append(
                f"joint {joint_of[j]!r}: passive, closed by a connect equality: follows "
                f"{joint_of[d]!r} x {slope:.4g} (largest departure {worst:.2g})"
            )
    loose = [joint_of[j] for j in passive if j not in held]
    if loose and loops:
        notes.append(
            f"joints {loose}: no actuator or equality drives them and no loop holds them: kept "
            "as DOFs of their own"
        )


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

    hand_bodies: set[int] = {root}

    def add_body(b: int, parent_link: int, parent_offset: np.ndarray) -> None:
        hand_bodies.add(b)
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
                    "parent_link": link,
                    "child_link": child,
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
                    "parent_link": link,
                    "child_link": child,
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
    _close_loops(model, path, joint_of, by_name, hand_bodies, tendon_joints, notes)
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
        if (by_name[lead]["mimic"] or {}).get("joint") == follow:
            continue  # an equality couples the two already (a gripper's split tendon)
        couplings[follow] = {
            "follows": lead,
            "ratio": ca / cb,
            "offset": 0.0,
            "note": f"proposed from actuated tendon {_name(model, 'tendon', t, 'tendon')!r}: "
            "equal shares of its length",
        }
    description = {
        "name": hand_name(model, path),
        "source": str(path),
        "links": links,
        "joints": joints,
    }
    return MjcfHand(description, root_name, couplings, notes)
