"""A hand-aware coverage prediction beside the paper's (issue 23, sec. 1b).

The paper's gauge ``g(w)`` (:meth:`taskwrench.GraspWrenchSpace.gauge`) is the total normal contact
force a grasp needs to resist a disturbance ``w``: one budget, the same for every grasp. A real
hand's budget depends on its configuration: which links press, their levers and the joint torque
limits. Here, for a planned grasp and its hand at the planned configuration, each disturbance
``w`` gets the largest scale the hand can resist,

.. math::

    s_\\text{hand}(w) = \\max \\{ s \\ge 0 : G f = -s w,\\ f_c \\in \\text{FC}_c,\\
    |(J^T f)_j| \\le \\tau_j \\text{ for every moving joint } j \\},

one small linear programme per disturbance (``scipy.optimize.linprog``, HiGHS):

* ``f_c`` is the force contact ``c`` applies to the object, a non-negative combination of its
  ``cone_edges`` linearised friction cone edges (:meth:`taskwrench.Contacts.cone_edges`, each
  with normal component 1, so the coefficients' sum is the normal force);
* ``G`` is the grasp matrix of the grasp wrench space: the contact force ``f`` at ``p`` gives the
  wrench ``[f, (p - c) x f]`` about the torque reference ``c`` (``GraspResult.center``, the COM),
  in the object frame, the columns of :func:`taskwrench.primitive_wrenches` (the torque rows are
  divided by ``rho`` in the LP, which does not change its answer);
* ``J`` stacks the contacts' Jacobians at the planned joints (:func:`contact_jacobians`): the
  torque a contact force puts on a revolute joint is ``(axis x (p - origin)) . f``, on a
  prismatic one ``axis . f``; a contact on the palm (the root link, held by the arm) loads no
  joint, so its force is limited by friction alone.

**The hand it models** is the force-limited (backdrivable) hand of the coverage protocol: every
moving joint holds with at most its torque limit. The default, non-backdrivable Barrett of the
Table 1 protocol ratchets its closing joints, so its holding is not bounded by these limits.

**Per joint, not per DOF** (``motors="joint"``, the default). Every moving joint, mimic
followers included, is constrained by its own limit. That is how both simulators drive a hand
(``execution.hpp``, ``mujoco_scene``): one motor per moving joint with its own torque limit, the
mimic couplings not enforced once a link stalls (the Barrett clutch), so this is the model of the
coverage protocol's experiment. ``motors="dof"`` models one motor per actuated DOF driving its
mimic followers rigidly: the DOF's generalised force ``tau_leader + sum multiplier *
tau_follower`` against the leader's limit (a real one-motor finger without a clutch).
The joints' position limits are ignored: a joint resting on its stop could take more torque one
way, which this LP does not credit.

**Comparable with the paper's k.** The protocol's torque limit of every joint is ``fingertip_force``
times a lever of the joint (:func:`taskwrench._core._joint_torque_limits`, execution.hpp), so
``s_hand`` grows linearly with ``fingertip_force``. :func:`hand_gauges` divides that out:
``g_hand(w) = fingertip_force / s_hand(w)`` in N is the fingertip force the hand needs to resist
``w``, the hand's analogue of ``g(w)`` (the total normal force needed), and
``Q_hand(k)`` (:func:`q_hand_curve`) is the share of disturbances with ``g_hand <= k``, the
analogue of the paper's ``Q(k)`` (eq. 9) with ``k`` read as the fingertip force, as the paper's
``f_max = 20 N`` is the Barrett's. With ``fingertip_force = F`` the hand resists ``w`` at scale
``s`` exactly when ``s * g_hand(w) <= F``.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from scipy.optimize import linprog

from taskwrench import _core
from taskwrench.planning.result import GraspResult

__all__ = ["contact_jacobians", "hand_gauges", "hand_scales", "q_hand", "q_hand_curve"]

_MOVING = ("revolute", "continuous", "prismatic")


def _default_fingertip_force() -> float:
    """The protocol's fingertip force (N), read from the native request: one definition."""
    return float(_core.ExecutionRequest().fingertip_force)


def _check_grasp(grasp: Any, hand: Any) -> None:
    if not isinstance(grasp, GraspResult):
        raise ValueError(f"grasp: expected a GraspResult, got {type(grasp).__name__}")
    if not isinstance(hand, _core.HandModel):
        raise ValueError(f"hand: expected a taskwrench HandModel, got {type(hand).__name__}")
    n = grasp.n_contacts
    if n == 0:
        raise ValueError("grasp: expected a grasp with at least one contact, got none")
    links = np.asarray(grasp.contact_links)
    if links.shape != (n,):
        raise ValueError(
            f"grasp.contact_links: expected ({n},) link indices (one per contact), "
            f"got shape {links.shape}"
        )
    names = hand.link_names
    bad = [int(i) for i in links if not 0 <= int(i) < len(names)]
    if bad:
        raise ValueError(
            f"grasp.contact_links: expected link indices of hand '{hand.name}' "
            f"(0 to {len(names) - 1}), got {bad[0]}"
        )
    if len(grasp.contact_link_names) == n:
        for i, name in zip(links, grasp.contact_link_names, strict=True):
            if names[int(i)] != name:
                raise ValueError(
                    f"grasp.contact_link_names: expected links of hand '{hand.name}', got "
                    f"{name!r} at index {int(i)}, where the hand has {names[int(i)]!r}"
                )
    n_joints = len(hand.joint_names)
    joints = np.asarray(grasp.joints, dtype=float)
    if joints.shape != (n_joints,):
        raise ValueError(
            f"grasp.joints: expected {n_joints} values (every joint of hand '{hand.name}'), "
            f"got shape {joints.shape}"
        )
    for name in ("joints", "wrist", "contact_points", "contact_normals", "center"):
        if not np.all(np.isfinite(np.asarray(getattr(grasp, name), dtype=float))):
            raise ValueError(f"grasp.{name}: expected finite values, got NaN or inf")
    if not (math.isfinite(grasp.friction) and grasp.friction >= 0):
        raise ValueError(f"grasp.friction: expected a finite mu >= 0, got {grasp.friction}")
    if not (math.isfinite(grasp.rho) and grasp.rho > 0):
        raise ValueError(f"grasp.rho: expected a finite torque scale > 0 (m), got {grasp.rho}")


def _disturbances(disturbances: Any) -> np.ndarray:
    if isinstance(disturbances, _core.Disturbances):
        disturbances = disturbances.wrenches
    try:
        w = np.asarray(disturbances, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(
            f"disturbances: expected an (N, 6) array of wrenches, got {type(disturbances).__name__}"
        ) from None
    if w.ndim != 2 or w.shape[1] != 6:
        raise ValueError(f"disturbances: expected an (N, 6) array, got shape {w.shape}")
    if w.shape[0] == 0:
        raise ValueError("disturbances: expected at least one wrench, got none")
    if not np.all(np.isfinite(w)):
        raise ValueError("disturbances: expected finite values, got NaN or inf")
    return w


def _cone_edges(cone_edges: Any) -> int:
    if isinstance(cone_edges, bool) or not isinstance(cone_edges, (int, np.integer)):
        raise ValueError(f"cone_edges: expected an integer >= 3, got {cone_edges!r}")
    if cone_edges < 3:
        raise ValueError(f"cone_edges: expected an integer >= 3, got {cone_edges}")
    return int(cone_edges)


def _positive(value: Any, name: str) -> float:
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name}: expected a number > 0, got {value!r}") from None
    if not (math.isfinite(x) and x > 0):
        raise ValueError(f"{name}: expected a finite number > 0, got {value!r}")
    return x


def contact_jacobians(grasp: GraspResult, hand: _core.HandModel) -> np.ndarray:
    """Jacobians of the grasp's contact points with respect to every joint, at the planned
    configuration.

    Parameters
    ----------
    grasp : GraspResult
        The planned grasp: ``wrist`` (the root link's pose in the object frame), ``joints``
        (every joint's value), ``contact_points`` and ``contact_links``.
    hand : HandModel
        The hand the grasp was planned with.

    Returns
    -------
    (n_contacts, 3, n_joints) float
        ``J[c, :, j]`` is the velocity (object frame, m/s) of the point of contact ``c``'s link
        that coincides with the contact, per unit velocity of joint ``j`` (rad/s, or m/s for a
        prismatic joint); joints in ``HandModel.joint_names`` order. Zero for fixed joints and
        for joints not between the root and the contact's link (every column of a palm
        contact). The torque a contact force ``f`` (N, object frame) puts on joint ``j`` is
        ``J[c, :, j] . f``.

    Raises
    ------
    ValueError
        A grasp without contacts, a contact on a link the hand does not have, joint values of
        the wrong size, non-finite values.
    """
    _check_grasp(grasp, hand)
    return _jacobians(grasp, hand)


def _jacobians(grasp: GraspResult, hand: _core.HandModel) -> np.ndarray:
    joints = hand.joints
    poses = np.asarray(hand.link_poses_from_joints(grasp.joints, grasp.wrist))
    parent_joint = {jt.child_link: j for j, jt in enumerate(joints)}
    points = np.asarray(grasp.contact_points, dtype=float)
    out = np.zeros((points.shape[0], 3, len(joints)))
    for c, (p, link) in enumerate(zip(points, grasp.contact_links, strict=True)):
        j = parent_joint.get(int(link))
        while j is not None:
            jt = joints[j]
            if jt.type in _MOVING:
                # The child frame is the joint frame after the motion: a rotation about (or a
                # slide along) the axis leaves the axis, and a rotation the origin, in place.
                child = poses[jt.child_link]
                axis = child[:3, :3] @ np.asarray(jt.axis, dtype=float)
                if jt.type == "prismatic":
                    out[c, :, j] = axis
                else:
                    out[c, :, j] = np.cross(axis, p - child[:3, 3])
            j = parent_joint.get(jt.parent_link)
    return out


def _torque_limits(hand: _core.HandModel, fingertip_force: Any, torque_limits: Any) -> np.ndarray:
    n_joints = len(hand.joint_names)
    if torque_limits is None:
        force = _positive(fingertip_force, "fingertip_force")
        return np.asarray(_core._joint_torque_limits(hand, force), dtype=float)
    if fingertip_force is not None:
        raise ValueError(
            "fingertip_force: expected None when torque_limits is given (the limits are then "
            f"used as they are), got {fingertip_force!r}"
        )
    limits = np.asarray(torque_limits, dtype=float)
    if limits.shape != (n_joints,):
        raise ValueError(
            f"torque_limits: expected ({n_joints},) values (every joint of hand '{hand.name}'), "
            f"got shape {limits.shape}"
        )
    if np.any(np.isnan(limits)) or np.any(limits < 0):
        raise ValueError(
            "torque_limits: expected values >= 0 (N m, or N; inf for none), got NaN or < 0"
        )
    return limits


def _per_dof(
    hand: _core.HandModel, tau: np.ndarray, limits: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Joint torques (n_joints, k) to the DOFs' generalised forces (n_dofs, k), with the leader
    joints' limits: a mimic follower's torque counts ``multiplier`` times on its leader's DOF."""
    joints = hand.joints
    coupling = np.zeros((hand.n_dofs, len(joints)))
    dof_limits = np.zeros(hand.n_dofs)
    for j, jt in enumerate(joints):
        if jt.type not in _MOVING:
            continue
        if jt.dof >= 0:
            coupling[jt.dof, j] = 1.0
            dof_limits[jt.dof] = limits[j]
        elif jt.mimic_joint >= 0 and joints[jt.mimic_joint].dof >= 0:
            coupling[joints[jt.mimic_joint].dof, j] = jt.multiplier
    return coupling @ tau, dof_limits


def _motors(motors: Any) -> str:
    if not isinstance(motors, str) or motors not in ("joint", "dof"):
        raise ValueError(f'motors: expected "joint" or "dof", got {motors!r}')
    return str(motors)


class _HandLP:
    """The constraint matrices of one grasp's LP, shared by every disturbance."""

    def __init__(
        self,
        grasp: GraspResult,
        hand: _core.HandModel,
        limits: np.ndarray,
        cone_edges: int,
        normal_force_budget: float | None,
        motors: str,
    ) -> None:
        contacts = grasp.contacts()
        n = grasp.n_contacts
        # edges[c, e] = force of edge e of contact c (normal component 1).
        edges = np.stack([np.asarray(contacts.cone_edges(c, cone_edges)) for c in range(n)])
        r = np.asarray(grasp.contact_points, dtype=float) - np.asarray(grasp.center, dtype=float)
        self.rho = float(grasp.rho)
        torques = np.cross(r[:, None, :], edges) / self.rho
        # (6, n * m): the primitive wrenches in the scaled space, contact-major.
        self.a_eq_edges = np.concatenate([edges, torques], axis=2).reshape(-1, 6).T
        jac = _jacobians(grasp, hand)
        # tau[j, c * m + e] = torque on joint j of a unit coefficient of edge e of contact c.
        tau = np.einsum("cxj,cex->jce", jac, edges).reshape(len(limits), -1)
        if motors == "dof":
            tau, limits = _per_dof(hand, tau, limits)
        rows, rhs = [], []
        for j, limit in enumerate(limits):
            row = tau[j]
            scale = float(np.max(np.abs(row)))
            if scale == 0.0 or math.isinf(limit):
                continue  # no contact loads this joint, or it has no limit
            # Rows scaled to O(1): |row . x| <= limit, as row/limit . x <= 1 (or row/|row| . x <= 0).
            denom = limit if limit > 0 else scale
            rows.extend((row / denom, -row / denom))
            b = 1.0 if limit > 0 else 0.0
            rhs.extend((b, b))
        if normal_force_budget is not None:
            rows.append(np.full(tau.shape[1], 1.0 / normal_force_budget))
            rhs.append(1.0)
        n_x = self.a_eq_edges.shape[1]
        self.a_ub = np.hstack([np.asarray(rows), np.zeros((len(rows), 1))]) if rows else None
        self.b_ub = np.asarray(rhs) if rows else None
        self.c = np.zeros(n_x + 1)
        self.c[-1] = -1.0
        self.n_x = n_x

    def _solve(self, a_eq: np.ndarray, presolve: bool) -> Any:
        return linprog(
            self.c,
            A_ub=self.a_ub,
            b_ub=self.b_ub,
            A_eq=a_eq,
            b_eq=np.zeros(6),
            bounds=(0, None),
            method="highs",
            options={"presolve": presolve},
        )

    def scale(self, w: np.ndarray) -> float:
        """Largest s with s * w resisted; inf when every scale is."""
        ws = np.concatenate([w[:3], w[3:] / self.rho])
        norm = float(np.linalg.norm(ws))
        if norm == 0.0:
            return math.inf
        a_eq = np.hstack([self.a_eq_edges, (ws / norm)[:, None]])
        res = self._solve(a_eq, presolve=True)
        if res.status == 4 and "unbounded or infeasible" in res.message:
            # Presolve may stop at "unbounded or infeasible"; without it HiGHS says which.
            res = self._solve(a_eq, presolve=False)
        if res.status == 3:  # unbounded: s = 0 is always feasible, so never infeasible
            return math.inf
        if res.status != 0:
            raise _core.TaskwrenchError(f"hand LP: HiGHS failed: {res.message}")
        return max(0.0, float(res.x[-1])) / norm


def hand_scales(
    grasp: GraspResult,
    hand: _core.HandModel,
    disturbances: Any,
    *,
    fingertip_force: float | None = None,
    torque_limits: Any = None,
    cone_edges: int = _core.PlanRequest().cone_edges,
    normal_force_budget: float | None = None,
    motors: str = "joint",
) -> np.ndarray:
    """The largest scale ``s_hand(w)`` of each disturbance the hand resists (one LP each).

    See the module docstring for the LP: contact forces in their linearised friction cones
    balance ``-s w`` through the grasp matrix of ``grasp.wrench_space(cone_edges)`` and keep
    every moving joint's torque ``|J^T f|`` within its limit.

    Parameters
    ----------
    grasp : GraspResult
        A planned grasp (contacts, their links, ``joints``, ``wrist``, ``center``, ``friction``,
        ``rho``).
    hand : HandModel
        The hand it was planned with.
    disturbances : (N, 6) float or Disturbances
        Task disturbances (N, N m), object frame, torques about ``grasp.center`` (the COM).
    fingertip_force : float > 0, N, optional
        Sets the torque limits by the execution protocol's rule (fingertip force x lever,
        ``_core._joint_torque_limits``). Default: ``ExecutionRequest().fingertip_force``.
    torque_limits : (n_joints,) float >= 0, optional
        N m (N for prismatic joints), every joint in ``HandModel.joint_names`` order, used as
        they are instead of the rule (``inf``: no limit; fixed joints are ignored). Give either
        this or ``fingertip_force``.
    cone_edges : int >= 3, default 8
        Edges of each linearised friction cone.
    normal_force_budget : float > 0, N, optional
        Also bound the sum of the normal contact forces, as the paper's L1 UGWS does: with no
        torque limits (``torque_limits`` all ``inf``), ``s_hand = budget / g(w)``, ``g`` being
        :meth:`GraspWrenchSpace.gauge`.
    motors : {"joint", "dof"}, default "joint"
        Which torques the limits bound: every moving joint's (the simulators' drive), or every
        actuated DOF's generalised force with its mimic followers rigidly coupled (the leader's
        limit); see the module docstring.

    Returns
    -------
    (N,) float
        ``s_hand(w_i) >= 0``, dimensionless: the hand resists ``s * w_i`` for every
        ``0 <= s <= s_hand(w_i)``. ``0`` where no positive scale is resisted, ``inf`` where
        every scale is (a disturbance the palm, held by the arm, resists alone; a zero wrench).

    Raises
    ------
    ValueError
        Wrong shapes, NaN, no disturbances, a grasp without contacts, a contact on a link the
        hand does not have, ``fingertip_force <= 0``, bad ``torque_limits``, ``cone_edges < 3``,
        ``normal_force_budget <= 0``, an unknown ``motors`` (naming the argument).
    TaskwrenchError
        HiGHS failed on an LP.
    """
    _check_grasp(grasp, hand)
    w = _disturbances(disturbances)
    m = _cone_edges(cone_edges)
    kind = _motors(motors)
    if torque_limits is None and fingertip_force is None:
        fingertip_force = _default_fingertip_force()
    limits = _torque_limits(hand, fingertip_force, torque_limits)
    budget = (
        None
        if normal_force_budget is None
        else _positive(normal_force_budget, "normal_force_budget")
    )
    lp = _HandLP(grasp, hand, limits, m, budget, kind)
    return np.array([lp.scale(row) for row in w])


def hand_gauges(
    grasp: GraspResult,
    hand: _core.HandModel,
    disturbances: Any,
    *,
    cone_edges: int = _core.PlanRequest().cone_edges,
    motors: str = "joint",
) -> np.ndarray:
    """The fingertip force the hand needs to resist each disturbance: the hand's analogue of
    :meth:`GraspWrenchSpace.gauge`.

    ``g_hand(w) = F / s_hand(w)`` with the torque limits of the protocol's rule at fingertip
    force ``F`` (:func:`hand_scales`); the limits, hence ``s_hand``, are proportional to ``F``,
    so ``g_hand`` does not depend on it. A hand whose fingertip force is ``F`` resists ``s * w``
    exactly when ``s * g_hand(w) <= F``: ``g_hand`` plays the role of the paper's ``g(w)``
    (the total normal force needed) with the fingertip force as ``k``.

    Parameters
    ----------
    grasp, hand, disturbances, cone_edges, motors
        As in :func:`hand_scales`.

    Returns
    -------
    (N,) float, N
        ``g_hand(w_i) >= 0``; ``inf`` where no fingertip force suffices (``s_hand = 0``), ``0``
        where any does (``s_hand = inf``).

    Raises
    ------
    ValueError, TaskwrenchError
        As :func:`hand_scales`.
    """
    force = _default_fingertip_force()
    s = hand_scales(
        grasp, hand, disturbances, fingertip_force=force, cone_edges=cone_edges, motors=motors
    )
    with np.errstate(divide="ignore"):
        return np.where(s == 0.0, math.inf, force / s)


def _ks(ks: Any) -> np.ndarray:
    k = np.asarray(ks, dtype=float)
    if k.ndim != 1 or k.size == 0:
        raise ValueError(f"ks: expected a non-empty (m,) array, got shape {k.shape}")
    if not np.all(np.isfinite(k)) or np.any(k < 0):
        raise ValueError("ks: expected finite values >= 0 (N), got NaN, inf or < 0")
    return k


def _weights(weights: Any, n: int) -> np.ndarray:
    if weights is None:
        return np.ones(n)
    wt = np.asarray(weights, dtype=float)
    if wt.shape != (n,):
        raise ValueError(f"weights: expected ({n},) values (one per gauge), got shape {wt.shape}")
    if not np.all(np.isfinite(wt)) or np.any(wt < 0) or wt.sum() <= 0:
        raise ValueError("weights: expected finite values >= 0 with a positive sum")
    return wt


def q_hand_curve(gauges: Any, ks: Any, weights: Any = None) -> np.ndarray:
    """``Q_hand(k)``: the (weighted) share of disturbances whose hand gauge is at most ``k``, at
    every ``k`` of ``ks`` (the analogue of the paper's Q-k curve, eq. 9).

    Parameters
    ----------
    gauges : (N,) float >= 0, N
        :func:`hand_gauges` (``inf`` allowed). Paper gauges from
        :meth:`GraspWrenchSpace.gauge` give the paper's curve the same way.
    ks : (m,) float >= 0, N
        Fingertip forces.
    weights : (N,) float >= 0, optional
        Sample weights with a positive sum (default: every disturbance counts 1).

    Returns
    -------
    (m,) float in [0, 1]

    Raises
    ------
    ValueError
        Empty or non-1-D inputs, NaN or negative gauges, negative or non-finite ``ks``, weights
        of the wrong length, negative or summing to 0.
    """
    g = np.asarray(gauges, dtype=float)
    if g.ndim != 1 or g.size == 0:
        raise ValueError(f"gauges: expected a non-empty (N,) array, got shape {g.shape}")
    if np.any(np.isnan(g)) or np.any(g < 0):
        raise ValueError("gauges: expected values >= 0 (inf allowed), got NaN or < 0")
    k = _ks(ks)
    wt = _weights(weights, g.shape[0])
    covered = g[None, :] <= k[:, None]
    return (covered * wt[None, :]).sum(axis=1) / wt.sum()


def q_hand(
    grasp: GraspResult,
    hand: _core.HandModel,
    disturbances: Any,
    ks: Any,
    *,
    cone_edges: int = _core.PlanRequest().cone_edges,
    weights: Any = None,
    motors: str = "joint",
) -> np.ndarray:
    """``Q_hand`` at every fingertip force of ``ks``: :func:`q_hand_curve` of
    :func:`hand_gauges`.

    Parameters
    ----------
    grasp, hand, disturbances, cone_edges, motors
        As in :func:`hand_scales`.
    ks : (m,) float >= 0, N
        Fingertip forces.
    weights : (N,) float >= 0, optional
        Sample weights; default: those of ``disturbances`` when it is a weighted
        ``Disturbances``, else every disturbance counts 1.

    Returns
    -------
    (m,) float in [0, 1]

    Raises
    ------
    ValueError, TaskwrenchError
        As :func:`hand_scales` and :func:`q_hand_curve`.
    """
    _ks(ks)
    if weights is None and isinstance(disturbances, _core.Disturbances):
        weights = disturbances.weights
    if weights is not None:
        _weights(weights, _disturbances(disturbances).shape[0])
    gauges = hand_gauges(grasp, hand, disturbances, cone_edges=cone_edges, motors=motors)
    return q_hand_curve(gauges, ks, weights)
