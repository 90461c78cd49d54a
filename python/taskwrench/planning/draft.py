"""Drafting a hand sidecar from the hand model alone, and checking a sidecar against its model.

The sidecar says what URDF and MJCF cannot: which link is the palm, which chains are fingers and
which joints close them, where the thumb's pad is, which joints are coupled. Every rule here reads
the native model (its forward kinematics and collision shapes); nothing is computed twice.

Rules (the README's "Your own hand" section states them for users):

* **Palm**: the link the user names, else the lowest common ancestor of all leaf links.
* **Fingers**: one per leaf link below the palm whose chain has a moving joint; the tip link is
  the leaf. The thumb is the finger whose chain holds the user's ``--thumb`` link.
* **Closing**: a DOF closes a finger if it flexes the finger and flexing moves the fingertip
  towards the palm centre. It flexes the finger when it turns a joint of the chain about an
  axis within ``FLEX_AXIS_DEG`` of the axis of the chain's last moving joint (a distal phalanx
  only flexes, and a finger's flexion joints are parallel); spread and abduction axes stand
  across it. It moves the tip towards the palm when sweeping it over its range brings the
  fingertip (the centre of the last link with collision shapes) nearer the palm centre (the
  centre of the palm's shapes) by at least ``CLOSING_SCORE`` of the path the tip travels; the
  direction that does is its sign.
* **Thumb pad**: on the thumb's distal link (its last link with collision shapes). ``pointing``
  runs from the distal link's joint to the centre of its shapes; the pad normal is the direction
  the distal link moves when its most distal closing joint flexes, made orthogonal to
  ``pointing``; the contact point is where the ray from the shapes' centre along that normal
  leaves their convex hull.
* **Couplings**: mimic joints and MJCF equality constraints are in the model already; actuated
  MJCF tendons are proposed as ``couplings``. A model with no coupling at all (a URDF without
  ``<mimic>`` tags, as public Barrett models come) gets two kinds of *assumed* couplings, each
  with a ``note`` saying so:

  - along every finger (the thumb too), each flexion joint follows the one before it at the
    ratio ``r = L_f / (L_l + L_f)`` of the two links' lengths (``L_l`` pivot to pivot, ``L_f``
    the follower's pivot to the far end of the shapes it carries), capped at the ratio of their
    ranges so that both reach their limits together. For the BH8-280 (70 and 50 mm; 48 and 140
    degrees) the cap gives 0.343, the published 1/3 to 0.344 breakaway coupling;
  - the spread joints of two fingers that are mirror images of each other (the tips mirror
    across the plane between the spread pivots within ``MIRROR_TOL``, over the spread's range)
    follow each other, with the sign that keeps them mirrored.
* **Clutch**: proposed only from the model's own exact couplings (mimic tags, equality
  constraints): a coupled pair on one finger whose follower lies below its leader, all with one
  ratio strictly between 0 and 1 (a breakaway distal joint turns slower than its proximal one,
  as the Barrett TorqueSwitch does). Tendon proposals and assumed couplings never make one.
* **Grasp types**: ``power`` (the palm must touch) and ``precision`` (fingertips only); a
  two-finger gripper (one finger besides the thumb, whose pads face each other) gets ``pinch``
  instead (fingertips only: the thumb's pad and the one opposing it).
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from scipy.spatial import ConvexHull, QhullError

from taskwrench import _core

__all__ = [
    "CLOSING_SCORE",
    "HandGeometry",
    "check_sidecar",
    "default_palm",
    "draft_sidecar",
    "joints_above",
    "propose_couplings",
    "sidecar_notices",
    "sidecar_text",
]

CLOSING_SCORE = 0.05  # (distance gained towards the palm) / (tip path length) for a closing DOF
FLEX_AXIS_DEG = 45.0  # a flexion joint's axis is within this of the distal joint's
SWEEP_SAMPLES = 9  # postures per DOF sweep
CONTINUOUS_SWEEP = np.pi / 2  # a continuous joint is swept over +- this, rad
CHECK_ANGLE_DEG = 45.0  # hand check: a pad normal or pointing further than this from the draft
MIRROR_TOL = 1e-3  # m: two fingers are mirror images when their links mirror within this


def shape_points(shape: dict[str, Any]) -> np.ndarray:
    """Points on a collision shape's surface whose convex hull is (or closely encloses) it.

    Parameters
    ----------
    shape : dict
        One entry of ``HandModel.collision_shapes``.

    Returns
    -------
    (n, 3) float, metres, in the shape's frame.
    """
    kind, h = shape["type"], np.asarray(shape["half_sizes"], dtype=float)
    if kind == "box":
        return np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)]) * h
    a = np.linspace(0, 2 * np.pi, 16, endpoint=False)
    ring = np.column_stack([np.cos(a), np.sin(a), np.zeros_like(a)])
    if kind == "cylinder":
        r, half = h[0], h[1]
        return np.vstack([ring * r + [0, 0, -half], ring * r + [0, 0, half]])
    if kind in ("sphere", "capsule"):
        r = h[0]
        half = h[1] if kind == "capsule" else 0.0
        i = np.arange(48) + 0.5
        phi, theta = np.arccos(1 - 2 * i / 48), np.pi * (1 + 5**0.5) * i
        unit = np.column_stack(
            [np.cos(theta) * np.sin(phi), np.sin(theta) * np.sin(phi), np.cos(phi)]
        )
        return np.vstack([unit * r + [0, 0, -half], unit * r + [0, 0, half]])
    return np.asarray(shape["points"], dtype=float)


@dataclass
class HandGeometry:
    """The tree and geometry facts the drafting rules need, read once from a native hand."""

    hand: _core.HandModel
    joints: list[dict[str, Any]]
    parent_joint: list[int]  # per link, -1 for the root
    children: list[list[int]]  # per link, child links
    points: list[np.ndarray]  # per link, (n, 3) surface points in the link frame (maybe empty)

    @classmethod
    def of(cls, hand: _core.HandModel) -> HandGeometry:
        joints = list(hand.joints)
        n = len(hand.link_names)
        parent_joint, children = [-1] * n, [[] for _ in range(n)]
        for j, joint in enumerate(joints):
            parent_joint[joint["child_link"]] = j
            children[joint["parent_link"]].append(joint["child_link"])
        pts: list[list[np.ndarray]] = [[] for _ in range(n)]
        for shape in hand.collision_shapes:
            T = np.asarray(shape["origin"])
            p = shape_points(shape)
            pts[shape["link_index"]].append(p @ T[:3, :3].T + T[:3, 3])
        points = [np.vstack(p) if p else np.zeros((0, 3)) for p in pts]
        return cls(hand, joints, parent_joint, children, points)

    def link(self, name: str, what: str) -> int:
        names = list(self.hand.link_names)
        if name not in names:
            raise ValueError(f"{what}: expected a link of hand {self.hand.name!r}, got {name!r}")
        return names.index(name)

    def chain(self, top: int, bottom: int) -> list[int] | None:
        """Links from ``top`` (exclusive) down to ``bottom`` (inclusive), or None."""
        out, cur = [], bottom
        while cur != top:
            if self.parent_joint[cur] < 0:
                return None
            out.append(cur)
            cur = self.joints[self.parent_joint[cur]]["parent_link"]
        return out[::-1]

    def leaves_below(self, link: int) -> list[int]:
        if not self.children[link]:
            return [link]
        return [leaf for c in self.children[link] for leaf in self.leaves_below(c)]

    def centre(self, link: int) -> np.ndarray:
        p = self.points[link]
        return (p.min(axis=0) + p.max(axis=0)) / 2 if len(p) else np.zeros(3)

    def geometry_link(self, chain: list[int]) -> int:
        """The last link of a chain with collision shapes (the chain's end if none has)."""
        with_shapes = [link for link in chain if len(self.points[link])]
        return with_shapes[-1] if with_shapes else chain[-1]

    def chain_dofs(self, chain: list[int]) -> list[int]:
        """Actuated DOFs that move a chain's links (mimic joints count for their leader)."""
        dofs = []
        for link in chain:
            j = self.joints[self.parent_joint[link]]
            d = j["dof"] if j["dof"] >= 0 else self.dof_of_joint(j.get("mimic"))
            if d is not None and d >= 0 and d not in dofs:
                dofs.append(d)
        return dofs

    def dof_of_joint(self, name: str | None) -> int | None:
        if not name:
            return None
        for j in self.joints:
            if j["name"] == name:
                return j["dof"]
        return None

    def reference(self) -> np.ndarray:
        """A posture inside the limits, as near 0 as they allow, (n_dofs,) rad or m."""
        lo, hi = np.asarray(self.hand.lower_limits), np.asarray(self.hand.upper_limits)
        return np.clip(np.zeros(self.hand.n_dofs), lo, hi)

    def sweep(self, dof: int) -> np.ndarray:
        lo, hi = self.hand.lower_limits[dof], self.hand.upper_limits[dof]
        lo = lo if np.isfinite(lo) else -CONTINUOUS_SWEEP
        hi = hi if np.isfinite(hi) else CONTINUOUS_SWEEP
        return np.linspace(lo, hi, SWEEP_SAMPLES)

    def world(self, q: np.ndarray, link: int, point: np.ndarray) -> np.ndarray:
        T = np.asarray(self.hand.link_poses(q))[link]
        return T[:3, :3] @ point + T[:3, 3]

    def closing_score(self, dof: int, tip_link: int, palm: int, q0: np.ndarray) -> float:
        """(distance to the palm centre lost) / (tip path) when DOF ``dof`` sweeps upwards."""
        tip, centre = self.centre(tip_link), self.centre(palm)
        path = []
        for value in self.sweep(dof):
            q = q0.copy()
            q[dof] = value
            poses = np.asarray(self.hand.link_poses(q))
            Tt, Tp = poses[tip_link], poses[palm]
            path.append((Tt[:3, :3] @ tip + Tt[:3, 3], Tp[:3, :3] @ centre + Tp[:3, 3]))
        tips = np.array([t for t, _ in path])
        dist = np.array([np.linalg.norm(t - c) for t, c in path])
        length = np.linalg.norm(np.diff(tips, axis=0), axis=1).sum()
        return float((dist[0] - dist[-1]) / length) if length > 1e-9 else 0.0

    def axis_world(self, joint: dict[str, Any], q0: np.ndarray) -> np.ndarray:
        parent = np.asarray(self.hand.link_poses(q0))[joint["parent_link"]]
        origin = np.asarray(joint["origin"])
        return parent[:3, :3] @ origin[:3, :3] @ np.asarray(joint["axis"])

    def closing(self, chain: list[int], palm: int, q0: np.ndarray) -> dict[int, float]:
        """The DOFs that close a chain and their signs (+1 or -1), distal last (see the module
        docstring for the rule)."""
        moving = [
            self.joints[self.parent_joint[link]]
            for link in chain
            if self.joints[self.parent_joint[link]]["type"] != "fixed"
        ]
        if not moving:
            return {}
        flex = self.axis_world(moving[-1], q0)
        cos_min = np.cos(np.radians(FLEX_AXIS_DEG))
        tip = self.geometry_link(chain)
        out: dict[int, float] = {}
        for d in self.chain_dofs(chain):
            driven = [
                j
                for j in moving
                if j["dof"] == d or (j["dof"] < 0 and self.dof_of_joint(j["mimic"]) == d)
            ]
            parallel = any(abs(self.axis_world(j, q0) @ flex) >= cos_min for j in driven)
            score = self.closing_score(d, tip, palm, q0)
            if parallel and abs(score) >= CLOSING_SCORE:
                out[d] = 1.0 if score > 0 else -1.0
        return out


def _lca(geo: HandGeometry, links: list[int]) -> int:
    def ancestors(link: int) -> list[int]:
        out = [link]
        while geo.parent_joint[out[-1]] >= 0:
            out.append(geo.joints[geo.parent_joint[out[-1]]]["parent_link"])
        return out

    common = ancestors(links[0])
    for link in links[1:]:
        mine = set(ancestors(link))
        common = [a for a in common if a in mine]
    return common[0]


def default_palm(hand: _core.HandModel) -> str:
    """The drafted palm: the lowest common ancestor of all leaf links."""
    geo = HandGeometry.of(hand)
    leaves = [i for i in range(len(hand.link_names)) if not geo.children[i]]
    return hand.link_names[_lca(geo, leaves)]


def joints_above(hand: _core.HandModel, link: str) -> list[str]:
    """The moving joints between the root and ``link`` (an arm or wrist the hand hangs from)."""
    geo = HandGeometry.of(hand)
    chain = geo.chain(0, geo.link(link, "link")) or []
    return [
        geo.joints[geo.parent_joint[i]]["name"]
        for i in chain
        if geo.joints[geo.parent_joint[i]]["type"] != "fixed"
    ]


def _ray_exit(points: np.ndarray, origin: np.ndarray, direction: np.ndarray) -> np.ndarray:
    """Where the ray origin + t direction (t >= 0) leaves the convex hull of ``points``."""
    try:
        eq = ConvexHull(points).equations  # a . x + b <= 0 inside, unit a
    except (QhullError, ValueError):
        return origin
    a, b = eq[:, :3], eq[:, 3]
    speed = a @ direction
    ahead = speed > 1e-12
    t = (-(b[ahead] + a[ahead] @ origin)) / speed[ahead]
    return origin + max(float(t.min()), 0.0) * direction if len(t) else origin


def _unit(v: np.ndarray) -> np.ndarray:
    n = np.linalg.norm(v)
    return v / n if n > 1e-12 else v


def thumb_pad(
    geo: HandGeometry, thumb_chain: list[int], tip_link: int, palm: int, q0: np.ndarray
) -> dict[str, list[float]]:
    """The drafted thumb pad in the tip link frame: contact_point, contact_normal, pointing."""
    distal = geo.geometry_link(thumb_chain)
    poses = np.asarray(geo.hand.link_poses(q0))
    Td = poses[distal]
    centre_w = Td[:3, :3] @ geo.centre(distal) + Td[:3, 3]
    pivot_w = Td[:3, 3]  # the distal link's frame sits on its joint (URDF convention)
    pointing = _unit(centre_w - pivot_w)
    if np.linalg.norm(centre_w - pivot_w) < 1e-6:
        # The shapes are centred on the joint: take their longest principal axis instead.
        p = geo.points[distal] - geo.centre(distal)
        axis = np.linalg.svd(p, full_matrices=False)[2][0] if len(p) > 2 else np.array([0, 0, 1])
        pointing = _unit(Td[:3, :3] @ axis)
    # Velocity of the distal shapes' centre under the most distal closing DOF.
    closing = geo.closing(thumb_chain, palm, q0)
    if closing:
        dof, sign = list(closing.items())[-1]
    else:
        dof = geo.chain_dofs(thumb_chain)[-1]
        sign = np.sign(geo.closing_score(dof, distal, palm, q0)) or 1.0
    step = 1e-4 * sign
    q1 = q0.copy()
    q1[dof] += step
    T1 = np.asarray(geo.hand.link_poses(q1))[distal]
    velocity = (T1[:3, :3] @ geo.centre(distal) + T1[:3, 3]) - centre_w
    normal = _unit(velocity - velocity.dot(pointing) * pointing)
    pts_w = geo.points[distal] @ Td[:3, :3].T + Td[:3, 3]
    point_w = _ray_exit(pts_w, centre_w, normal)
    Tt = poses[tip_link]
    R, t = Tt[:3, :3], Tt[:3, 3]
    # Rounded to 10 um and 1e-4 (the ray and the sweeps leave noise below that); + 0.0 turns a
    # rounded -0.0 into 0.0.
    return {
        "contact_point": [round(float(x), 5) + 0.0 for x in R.T @ (point_w - t)],
        "contact_normal": [round(float(x), 4) + 0.0 for x in R.T @ normal],
        "pointing": [round(float(x), 4) + 0.0 for x in R.T @ pointing],
    }


def _pivot(geo: HandGeometry, joint: dict[str, Any], poses: np.ndarray) -> np.ndarray:
    return poses[joint["child_link"]][:3, 3]  # the child frame sits on its joint (URDF)


def _across(v: np.ndarray, axis: np.ndarray) -> np.ndarray:
    return v - (v @ axis) * axis


def _carried_points(geo: HandGeometry, chain: list[int], k: int, poses: np.ndarray) -> np.ndarray:
    """World points of the shapes on chain links ``k`` onwards, (n, 3) m."""
    pts = [geo.points[link] @ poses[link][:3, :3].T + poses[link][:3, 3] for link in chain[k:]]
    pts = [p for p in pts if len(p)]
    return np.vstack(pts) if pts else np.zeros((0, 3))


def _range(joint: dict[str, Any]) -> float:
    lo, hi = float(joint["lower"]), float(joint["upper"])
    return hi - lo if np.isfinite(lo) and np.isfinite(hi) else np.inf


def _flexion_couplings(
    geo: HandGeometry, chain: list[int], closing: dict[int, float], poses: np.ndarray, q0
) -> dict[str, dict[str, Any]]:
    """Each flexion joint of a chain follows the one before it (module docstring, rule 1)."""
    flex = [
        (k, geo.joints[geo.parent_joint[link]])
        for k, link in enumerate(chain)
        if geo.joints[geo.parent_joint[link]]["dof"] in closing
    ]
    out: dict[str, dict[str, Any]] = {}
    for (_, lead), (k, follow) in zip(flex, flex[1:]):
        axis = _unit(geo.axis_world(lead, q0))
        pivot_l, pivot_f = _pivot(geo, lead, poses), _pivot(geo, follow, poses)
        length_l = float(np.linalg.norm(_across(pivot_f - pivot_l, axis)))
        nxt = next((j for kk, j in flex if kk > k), None)
        if nxt is not None:
            length_f = float(np.linalg.norm(_across(_pivot(geo, nxt, poses) - pivot_f, axis)))
        else:
            pts = _carried_points(geo, chain, k, poses)
            if not len(pts):
                continue
            rel = np.array([_across(p - pivot_f, axis) for p in pts])
            u = _unit(rel.mean(axis=0))
            length_f = float(max((rel @ u).max(), 0.0))
        if length_l <= 1e-6 or length_f <= 1e-6:
            continue
        ratio = length_f / (length_l + length_f)
        cap = _range(follow) / _range(lead) if np.isfinite(_range(lead)) else np.inf
        capped = cap < ratio
        ratio = min(ratio, cap)
        sign = closing[follow["dof"]] / closing[lead["dof"]]
        out[follow["name"]] = {
            "follows": lead["name"],
            "ratio": round(float(sign * ratio), 4),
            "offset": 0.0,
            "note": "assumed by hand init: the distal joint follows its proximal one at "
            f"{length_f * 1000:.0f} / ({length_l * 1000:.0f} + {length_f * 1000:.0f}) mm of "
            "link length"
            + (" capped at the ratio of their ranges" if capped else "")
            + "; delete this entry if the real joints move independently",
        }
    return out


def _mirror_error(
    geo: HandGeometry,
    chains: tuple[list[int], list[int]],
    dofs: tuple[int, int],
    sign: float,
    q0: np.ndarray,
) -> float:
    """Largest distance (m) between one finger's links mirrored and the other's, over the first
    spread's range, the second at ``sign`` times the first (inf: outside its range)."""
    (ca, cb), (a, b) = chains, dofs
    lo_b, hi_b = geo.hand.lower_limits[b], geo.hand.upper_limits[b]
    worst = 0.0
    for v in geo.sweep(a)[:: max(1, SWEEP_SAMPLES // 4)]:
        q = q0.copy()
        q[a], q[b] = v, sign * v
        if not lo_b - 1e-9 <= q[b] <= hi_b + 1e-9:
            return np.inf
        poses = np.asarray(geo.hand.link_poses(q))
        pa = poses[ca[0]][:3, 3]
        pb = poses[cb[0]][:3, 3]
        n = _unit(pa - pb)
        m = (pa + pb) / 2
        for la, lb in zip(ca, cb):
            xa = poses[la][:3, :3] @ geo.centre(la) + poses[la][:3, 3]
            xb = poses[lb][:3, :3] @ geo.centre(lb) + poses[lb][:3, 3]
            mirrored = xa - 2 * ((xa - m) @ n) * n
            worst = max(worst, float(np.linalg.norm(mirrored - xb)))
    return worst


def propose_couplings(hand: _core.HandModel, palm: str | None = None) -> dict[str, dict[str, Any]]:
    """Couplings assumed for a hand whose model has none (the module docstring's rule): each
    distal joint follows its proximal one at a ratio from the links' lengths, the spreads of
    mirror-image fingers follow each other.

    Parameters
    ----------
    hand : HandModel
        Kinematics only (``load_hand(..., kinematics_only=True)``).
    palm : str, optional
        The palm link; default :func:`default_palm`.

    Returns
    -------
    dict
        ``{follower joint: {"follows", "ratio", "offset", "note"}}``, empty when the model
        couples any joint itself (its couplings are then taken as complete).
    """
    geo = HandGeometry.of(hand)
    if any(j.get("mimic") for j in geo.joints):
        return {}
    leaves = [i for i in range(len(hand.link_names)) if not geo.children[i]]
    palm_i = geo.link(palm, "palm") if palm is not None else _lca(geo, leaves)
    q0 = geo.reference()
    poses = np.asarray(hand.link_poses(q0))
    out: dict[str, dict[str, Any]] = {}
    spreads: list[tuple[list[int], int]] = []
    owners: dict[int, int] = {}
    chains = []
    for leaf in geo.leaves_below(palm_i):
        chain = geo.chain(palm_i, leaf)
        if not chain or not geo.chain_dofs(chain):
            continue
        closing = geo.closing(chain, palm_i, q0)
        if not closing:
            continue
        chains.append((chain, closing))
        for d in geo.chain_dofs(chain):
            owners[d] = owners.get(d, 0) + 1
    for chain, closing in chains:
        out.update(_flexion_couplings(geo, chain, closing, poses, q0))
        own = [d for d in geo.chain_dofs(chain) if d not in closing and owners[d] == 1]
        if len(own) == 1:
            spreads.append((chain, own[0]))
    used: set[int] = set()
    names = list(hand.dof_names)
    for i, (ca, a) in enumerate(spreads):
        for cb, b in spreads[i + 1 :]:
            if a in used or b in used or len(ca) != len(cb):
                continue
            if abs(hand.lower_limits[a] - hand.lower_limits[b]) > 1e-9:
                continue
            if abs(hand.upper_limits[a] - hand.upper_limits[b]) > 1e-9:
                continue
            for sign in (1.0, -1.0):
                if _mirror_error(geo, (ca, cb), (a, b), sign, q0) < MIRROR_TOL:
                    used |= {a, b}
                    out[names[b]] = {
                        "follows": names[a],
                        "ratio": sign,
                        "offset": 0.0,
                        "note": "assumed by hand init: the two fingers are mirror images, so "
                        "their spreads move together (one motor, as on the Barrett); delete "
                        "this entry if they spread independently",
                    }
                    break
    return out


def sidecar_text(doc: dict[str, Any]) -> str:
    """The sidecar as JSON (indent 2), each coupling on one line, so that a proposal is deleted
    by deleting its line (and a trailing comma before it, if it was the last)."""
    couplings = doc.get("couplings")
    if not couplings:
        return json.dumps(doc, indent=2) + "\n"
    marker = "__couplings__"
    text = json.dumps({**doc, "couplings": marker}, indent=2)
    lines = ",\n".join(f"    {json.dumps(j)}: {json.dumps(c)}" for j, c in couplings.items())
    return text.replace(json.dumps(marker), "{\n" + lines + "\n  }") + "\n"


def draft_sidecar(
    hand: _core.HandModel,
    thumb: str,
    palm: str | None = None,
    couplings: dict[str, dict[str, Any]] | None = None,
    model_file: str | None = None,
    mjcf_body: str | None = None,
) -> dict[str, Any]:
    """Draft a complete hand sidecar from a hand model (see the module docstring for the rules).

    Parameters
    ----------
    hand : HandModel
        The kinematic model, loaded without a sidecar (``load_hand(..., kinematics_only=True)``),
        with ``couplings`` already applied so that coupled joints are not DOFs of their own.
    thumb : str
        A link of the thumb chain (its tip, or any link on it whose leaf is unique).
    palm : str, optional
        The palm link. Default: the lowest common ancestor of all leaf links.
    couplings : dict, optional
        Couplings to record (``{joint: {"follows", "ratio", "offset"}}``).
    model_file, mjcf_body : str, optional
        Recorded in the sidecar for the reader.

    Returns
    -------
    dict
        The sidecar, ready for ``json.dump``.

    Raises
    ------
    ValueError
        An unknown thumb or palm link, a thumb not below the palm, a thumb link whose leaf is not
        unique, or no finger with a closing joint besides the thumb.
    """
    geo = HandGeometry.of(hand)
    names = list(hand.link_names)
    dof_names = list(hand.dof_names)
    all_leaves = [i for i in range(len(names)) if not geo.children[i]]
    palm_i = geo.link(palm, "palm") if palm is not None else _lca(geo, all_leaves)
    thumb_i = geo.link(thumb, "thumb")
    if geo.chain(palm_i, thumb_i) is None:
        raise ValueError(
            f"thumb: expected a link below the palm {names[palm_i]!r}, got {thumb!r} (pass --palm)"
        )
    thumb_leaves = geo.leaves_below(thumb_i)
    if len(thumb_leaves) != 1:
        raise ValueError(
            f"thumb: expected a link with one leaf below it, got {thumb!r} with "
            f"{[names[i] for i in thumb_leaves]} (name the thumb's tip link)"
        )
    thumb_tip = thumb_leaves[0]
    q0 = geo.reference()
    proposed = {} if couplings else propose_couplings(hand, names[palm_i])
    fingers, thumb_finger = [], None
    for leaf in geo.leaves_below(palm_i):
        chain = geo.chain(palm_i, leaf)
        if not chain:
            continue
        dofs = geo.chain_dofs(chain)
        if not dofs:
            continue
        closing = {
            dof_names[d]: sign
            for d, sign in geo.closing(chain, palm_i, q0).items()
            if dof_names[d] not in proposed
        }
        if not closing:
            continue
        finger = {"name": names[leaf], "tip_link": names[leaf], "closing": closing}
        fingers.append(finger)
        if leaf == thumb_tip:
            thumb_finger = finger
    fingers = _gripper_fingers(geo, palm_i, fingers, thumb_finger, q0)
    if not [f for f in fingers if f is not thumb_finger]:
        raise ValueError(
            f"hand {hand.name!r}: expected a finger besides the thumb with a joint that closes "
            "it (moves its tip towards the palm centre), got none"
        )
    thumb_chain = geo.chain(palm_i, thumb_tip)
    assert thumb_chain is not None
    doc: dict[str, Any] = {"format": "taskwrench.hand/1", "name": hand.name}
    if model_file:
        doc["mjcf" if mjcf_body else "urdf"] = model_file
    if mjcf_body:
        doc["mjcf_body"] = mjcf_body
    doc["palm_link"] = names[palm_i]
    doc["thumb"] = {
        "tip_link": names[thumb_tip],
        "note": "drafted by taskwrench hand init: pad on the side the distal link flexes towards",
        **thumb_pad(geo, thumb_chain, thumb_tip, palm_i, q0),
    }
    doc["fingers"] = fingers
    if len(fingers) == 2:
        doc["grasp_types"] = {"pinch": {"fingertips_only": True}}
    else:
        doc["grasp_types"] = {
            "power": {"palm_contact": True},
            "precision": {"fingertips_only": True},
        }
    every = {**(couplings or {}), **proposed}
    if every:
        doc["couplings"] = {
            j: {k: v for k, v in c.items() if k in ("follows", "ratio", "offset", "note")}
            for j, c in every.items()
        }
    clutch = _clutch(geo, palm_i, fingers, skip=set(couplings or {}))
    if clutch:
        doc["clutch"] = clutch
    return doc


def _gripper_fingers(
    geo: HandGeometry,
    palm: int,
    fingers: list[dict[str, Any]],
    thumb: dict[str, Any] | None,
    q0: np.ndarray,
) -> list[dict[str, Any]]:
    """A gripper (every finger closed by one and the same actuated DOF) keeps two fingers: the
    thumb and the one whose tip lies farthest from the palm centre, the opposing jaw. The other
    leaves are the bars of its linkages (a four-bar's spring link dangles where its loop is cut),
    which carry no pad."""
    dofs = {d for f in fingers for d in f["closing"]}
    if len(dofs) != 1 or len(fingers) <= 2 or thumb is None:
        return fingers
    names = list(geo.hand.link_names)
    poses = np.asarray(geo.hand.link_poses(q0))
    centre = poses[palm][:3, :3] @ geo.centre(palm) + poses[palm][:3, 3]

    def reach(finger: dict[str, Any]) -> float:
        chain = geo.chain(palm, names.index(finger["tip_link"])) or []
        link = geo.geometry_link(chain)
        tip = poses[link][:3, :3] @ geo.centre(link) + poses[link][:3, 3]
        return float(np.linalg.norm(tip - centre))

    jaw = max((f for f in fingers if f is not thumb), key=reach)
    return [f for f in fingers if f is thumb or f is jaw]


def _clutch(
    geo: HandGeometry, palm: int, fingers: list[dict[str, Any]], skip: set[str]
) -> dict[str, Any] | None:
    names = list(geo.hand.link_names)
    pairs, ratios, limits = [], set(), []
    for finger in fingers:
        chain = geo.chain(palm, names.index(finger["tip_link"])) or []
        chain_joints = [geo.joints[geo.parent_joint[link]] for link in chain]
        for k, follower in enumerate(chain_joints):
            leader = follower.get("mimic")
            if not leader or follower["name"] in skip or not 0 < follower["multiplier"] < 1:
                continue
            above = [j["name"] for j in chain_joints[:k]]
            if leader in above:
                pairs.append({"proximal": leader, "distal": follower["name"]})
                ratios.add(round(follower["multiplier"], 9))
                limits.append(follower["upper"])
    if not pairs or len(ratios) != 1:
        return None
    return {
        "note": "drafted: each coupled distal joint keeps closing alone once its proximal link "
        "is stopped (Barrett TorqueSwitch); delete this block if the hand has no clutch",
        "pairs": pairs,
        "ratio": ratios.pop(),
        "distal_limit": float(min(limits)),
    }


def check_sidecar(hand: _core.HandModel) -> list[str]:
    """Problems of a loaded hand's sidecar, one line each saying what to change (empty: none).

    The native loader already refused unknown names, a missing thumb chain and malformed
    members; this checks what only the geometry shows: closing signs, the thumb pad's side and
    direction, fingers without closing joints, grasp types. What is worth knowing but wrong in
    no way (a sampled preshape grid, assumed couplings) is in :func:`sidecar_notices`.

    Parameters
    ----------
    hand : HandModel
        Loaded with its sidecar.

    Returns
    -------
    list of str
    """
    geo = HandGeometry.of(hand)
    names, dof_names = list(hand.link_names), list(hand.dof_names)
    palm = names.index(hand.palm_link)
    q0 = geo.reference()
    problems = []
    for i, finger in enumerate(hand.fingers):
        tip = names.index(finger["tip_link"])
        if finger["tip_link"] == hand.thumb_tip_link:
            continue  # the planner places the thumb from the preshape: its closing is not used
        chain = geo.chain(palm, tip) or [tip]
        tip_geom = geo.geometry_link(chain)
        rate = np.asarray(finger["closing"])
        for d in np.flatnonzero(rate):
            score = geo.closing_score(int(d), tip_geom, palm, q0) * np.sign(rate[d])
            if score <= -CLOSING_SCORE:
                problems.append(
                    f"fingers[{i}] ({finger['name']}): closing {dof_names[d]} moves the tip away "
                    f"from the palm centre: change its rate to {-rate[d]:g}"
                )
            elif score < CLOSING_SCORE:
                problems.append(
                    f"fingers[{i}] ({finger['name']}): {dof_names[d]} hardly moves the tip "
                    f"towards the palm (score {score:.2f} < {CLOSING_SCORE}): remove it from "
                    "closing if it spreads the finger"
                )
            elif int(d) not in geo.closing(chain, palm, q0):
                problems.append(
                    f"fingers[{i}] ({finger['name']}): {dof_names[d]} turns about an axis more "
                    f"than {FLEX_AXIS_DEG:.0f} degrees from the finger's flexion axis: remove it "
                    "from closing if it spreads the finger"
                )
    thumb_tip = names.index(hand.thumb_tip_link)
    thumb_chain = geo.chain(palm, thumb_tip) or [thumb_tip]
    drafted = thumb_pad(geo, thumb_chain, thumb_tip, palm, q0)
    for key in ("contact_normal", "pointing"):
        have, want = np.asarray(getattr(hand, f"thumb_{key}")), np.asarray(drafted[key])
        angle = np.degrees(np.arccos(np.clip(have @ want, -1, 1)))
        if angle > CHECK_ANGLE_DEG:
            problems.append(
                f"thumb.{key}: {np.round(have, 3).tolist()} is {angle:.0f} degrees from the side "
                f"the thumb flexes towards; the drafted value is {drafted[key]}"
            )
    have = np.asarray(hand.thumb_contact_point)
    distal = geo.geometry_link(thumb_chain)
    if len(geo.points[distal]):
        T = (
            np.linalg.inv(np.asarray(hand.link_poses(q0))[thumb_tip])
            @ np.asarray(hand.link_poses(q0))[distal]
        )
        pts = geo.points[distal] @ T[:3, :3].T + T[:3, 3]
        lo, hi = pts.min(axis=0) - 0.005, pts.max(axis=0) + 0.005
        if np.any(have < lo) or np.any(have > hi):
            problems.append(
                f"thumb.contact_point: {np.round(have, 4).tolist()} m lies more than 5 mm off the "
                f"distal link's shapes; the drafted value is {drafted['contact_point']}"
            )
    closed = {int(d) for f in hand.fingers for d in np.flatnonzero(np.asarray(f["closing"]))}
    for leaf in geo.leaves_below(palm):
        chain = geo.chain(palm, leaf) or []
        if leaf != thumb_tip and geo.chain_dofs(chain) and not closed & set(geo.chain_dofs(chain)):
            problems.append(
                f"link {names[leaf]!r}: its chain has moving joints but no finger closes it: "
                "add a finger for it (taskwrench hand init drafts one)"
            )
    if not list(hand.grasp_types):
        problems.append('grasp_types: none: add "power" and "precision" (see hand init)')
    return problems


def sidecar_notices(hand: _core.HandModel) -> list[str]:
    """What a user should know about a loaded hand's sidecar that is no problem: the preshape
    grid is sampled, couplings are assumptions of ``hand init``.

    Parameters
    ----------
    hand : HandModel
        Loaded with its sidecar.

    Returns
    -------
    list of str
        One line each.
    """
    from taskwrench.planning.models import DEFAULT_PRESHAPES, preshape_grid_size

    notices = []
    grid = preshape_grid_size(hand)
    if grid > DEFAULT_PRESHAPES:
        notices.append(
            f"the preshape grid has {grid:,} postures, so the search samples "
            f'{DEFAULT_PRESHAPES} of them: couple joints that move together ("couplings" in '
            "the sidecar) or choose the sample size with --preshapes N"
        )
    try:
        doc = json.loads(Path(hand.sidecar_path).read_text())
    except (OSError, ValueError):
        doc = {}
    for joint, c in (doc.get("couplings") or {}).items():
        if isinstance(c, dict) and str(c.get("note", "")).startswith("assumed"):
            notices.append(
                f"couplings.{joint}: assumed by hand init ({joint} = {c.get('ratio')} x "
                f"{c.get('follows')}); delete its line if the real hand differs"
            )
    return notices
