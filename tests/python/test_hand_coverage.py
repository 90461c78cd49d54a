"""The hand-aware prediction (issue 23, sec. 1b): ``hand_scales`` is exact to an independent LP
oracle on planned Barrett grasps, meets closed forms on a two-finger pinch, becomes the paper's
gauge when the torque limits vanish, and refuses bad input by name."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import linprog

from taskwrench import _core, load_twc, primitive_wrenches
from taskwrench.assets import asset_path
from taskwrench.planning import (
    GraspResult,
    PlanRequest,
    contact_jacobians,
    hand_gauges,
    hand_scales,
    load_hand,
    load_object,
    plan,
    q_hand,
    q_hand_curve,
)

RTOL = 1e-6  # the LP answers agree to this (relative)


# --------------------------------------------------------------------------- fixtures
@pytest.fixture(scope="module")
def barrett():
    return load_hand("barrett")


@pytest.fixture(scope="module")
def mouse():
    return load_object(asset_path("objects", "mouse.ply"))


@pytest.fixture(scope="module")
def mouse_task(mouse):
    return load_twc(asset_path("tasks", "mouse_sliding.csv"))


@pytest.fixture(scope="module")
def mouse_grasps(barrett, mouse, mouse_task):
    """A few planned mouse grasps, with fingers pressing (links moved by joints): force-closure
    ones first, so that gauges of arbitrary wrenches are finite."""
    request = PlanRequest(max_candidates=300, top=30, progress=False)
    grasps = plan(barrett, mouse, mouse_task, request).grasps
    assert len(grasps) >= 4
    ordered = [g for g in grasps if g.force_closure] + [g for g in grasps if not g.force_closure]
    return ordered[:6]


def _wrenches(rng, task_wrenches, n):
    """Task disturbances and random wrenches of the same size (N, N m)."""
    picks = task_wrenches[rng.integers(0, len(task_wrenches), n // 2)]
    scale = np.abs(task_wrenches).max(axis=0) + 1e-3
    rand = rng.normal(size=(n - n // 2, 6)) * scale
    return np.vstack([picks, rand])


# --------------------------------------------------------------------------- the oracle
def _fd_jacobians(grasp, hand, directions=None, h=1e-6):
    """Contact Jacobians by central differences of the forward kinematics along each row of
    ``directions`` in joint space (default: every joint alone): each contact point moves
    rigidly with its link. Returns (n_contacts, 3, n_directions)."""
    joints = np.asarray(grasp.joints, dtype=float)
    if directions is None:
        directions = np.eye(joints.size)
    poses = np.asarray(hand.link_poses_from_joints(joints, grasp.wrist))
    local = []
    for p, link in zip(grasp.contact_points, grasp.contact_links, strict=True):
        T = poses[int(link)]
        local.append(np.linalg.solve(T, np.append(p, 1.0)))
    out = np.zeros((grasp.n_contacts, 3, len(directions)))
    for j, d in enumerate(directions):
        plus = np.asarray(hand.link_poses_from_joints(joints + h * d, grasp.wrist))
        minus = np.asarray(hand.link_poses_from_joints(joints - h * d, grasp.wrist))
        for c, link in enumerate(grasp.contact_links):
            delta = (plus[int(link)] - minus[int(link)]) @ local[c]
            out[c, :, j] = delta[:3] / (2 * h)
    return out


def _dof_directions(hand, h=1e-3):
    """(n_dofs, n_joints): how every joint moves per unit of each actuated DOF, from the hand's
    own mimic map (``HandModel.joint_positions``), and each DOF's leader joint."""
    q0 = np.zeros(hand.n_dofs)
    rows = []
    for d in range(hand.n_dofs):
        e = np.zeros(hand.n_dofs)
        e[d] = h
        rows.append((hand.joint_positions(q0 + e) - hand.joint_positions(q0 - e)) / (2 * h))
    leaders = [hand.joint_names.index(name) for name in hand.dof_names]
    return np.asarray(rows), leaders


def _oracle_scale(grasp, hand, w, limits, directions=None, cone_edges=8):
    """s_hand(w) from the DUAL LP (strong duality), solved by interior point:

        min sum_j L_j (u_j + v_j)  s.t.  g_k . y + sum_j (u_j - v_j) t_jk >= 0  (every edge k),
                                          (S w) . y >= 1,   u, v >= 0,  y free,

    with g_k the scaled primitive wrenches of the GWS and t_jk the torque edge k's force puts on
    motor j (a joint, or a direction in joint space) through finite-difference Jacobians. inf
    when the dual is infeasible."""
    contacts = grasp.contacts()
    g = np.asarray(primitive_wrenches(contacts, grasp.center, grasp.rho, cone_edges))
    forces = g[:, :3]
    jac = _fd_jacobians(grasp, hand, directions)
    contact_of = np.repeat(np.arange(grasp.n_contacts), cone_edges)
    t = np.einsum("kx,kxj->jk", forces, jac[contact_of])  # (n_motors, n * m)
    moving = [j for j in range(len(limits)) if np.any(np.abs(t[j]) > 1e-12)]
    t = t[moving]
    L = np.asarray(limits)[moving]
    nj = len(moving)
    sw = np.concatenate([w[:3], w[3:] / grasp.rho])
    # variables [y (6), u (nj), v (nj)]
    cost = np.concatenate([np.zeros(6), L, L])
    a_ub = -np.hstack([g, t.T, -t.T])
    b_ub = np.zeros(g.shape[0])
    a_ub = np.vstack([a_ub, np.concatenate([-sw, np.zeros(2 * nj)])])
    b_ub = np.append(b_ub, -1.0)
    bounds = [(None, None)] * 6 + [(0, None)] * (2 * nj)
    res = linprog(cost, A_ub=a_ub, b_ub=b_ub, bounds=bounds, method="highs-ipm")
    if res.status == 2:
        return math.inf
    assert res.status == 0, res.message
    return res.fun


def test_contact_jacobians_match_finite_differences(barrett, mouse_grasps):
    for g in mouse_grasps:
        J = contact_jacobians(g, barrett)
        assert J.shape == (g.n_contacts, 3, len(barrett.joint_names))
        np.testing.assert_allclose(J, _fd_jacobians(g, barrett), atol=1e-8)
        # A finger contact is moved by its joints; the palm's by none.
        for c, name in enumerate(g.contact_link_names):
            assert (np.abs(J[c]).max() > 1e-3) == (name != barrett.palm_link)


def test_scales_are_exact_to_the_dual_lp_oracle(barrett, mouse_grasps, mouse_task):
    rng = np.random.default_rng(23)
    limits = np.asarray(_core._joint_torque_limits(barrett, 20.0))
    checked_finite = 0
    for g in mouse_grasps:
        w = _wrenches(rng, mouse_task.wrenches, 12)
        got = hand_scales(g, barrett, w, fingertip_force=20.0)
        for i, row in enumerate(w):
            want = _oracle_scale(g, barrett, row, limits)
            if math.isinf(want):
                assert math.isinf(got[i]), (i, got[i])
            else:
                checked_finite += 1
                assert got[i] == pytest.approx(want, rel=RTOL, abs=1e-9), (g.position, i)
    assert checked_finite >= 30  # the oracle had finite answers to compare


def test_per_dof_scales_are_exact_to_the_dual_lp_oracle(barrett, mouse_grasps, mouse_task):
    """motors="dof": one motor per actuated DOF moving its mimics, with the leader's limit."""
    rng = np.random.default_rng(7)
    joint_limits = np.asarray(_core._joint_torque_limits(barrett, 20.0))
    directions, leaders = _dof_directions(barrett)
    limits = joint_limits[leaders]
    checked_finite = 0
    differs = 0
    for g in mouse_grasps:
        w = _wrenches(rng, mouse_task.wrenches, 8)
        got = hand_scales(g, barrett, w, fingertip_force=20.0, motors="dof")
        per_joint = hand_scales(g, barrett, w, fingertip_force=20.0)
        differs += int(np.any(np.abs(got - per_joint) > 1e-3 * np.abs(per_joint)))
        for i, row in enumerate(w):
            want = _oracle_scale(g, barrett, row, limits, directions)
            if math.isinf(want):
                assert math.isinf(got[i]), (i, got[i])
            else:
                checked_finite += 1
                assert got[i] == pytest.approx(want, rel=RTOL, abs=1e-9), (g.position, i)
    assert checked_finite >= 20
    assert differs >= 1  # the two motor models are different models


def test_torque_limits_bind_on_planned_grasps(barrett, mouse_grasps, mouse_task):
    """With the protocol's limits the hand resists less than with none (same normal budget)."""
    w = mouse_task.wrenches[:16]
    n_joints = len(barrett.joint_names)
    tighter = 0
    for g in mouse_grasps:
        budget = 200.0
        free = hand_scales(
            g, barrett, w, torque_limits=np.full(n_joints, np.inf), normal_force_budget=budget
        )
        limited = hand_scales(g, barrett, w, fingertip_force=20.0, normal_force_budget=budget)
        assert np.all(limited <= free * (1 + RTOL))
        tighter += int(np.any(limited < free * (1 - 1e-3)))
    assert tighter >= 1


def test_without_torque_limits_the_scale_is_the_paper_gauge(barrett, mouse_grasps, mouse_task):
    """No torque limits and a total normal force budget B: s = B / g(w), g the GWS gauge."""
    rng = np.random.default_rng(5)
    n_joints = len(barrett.joint_names)
    compared = 0
    for g in mouse_grasps:
        w = _wrenches(rng, mouse_task.wrenches, 10)
        gauge = np.asarray(g.wrench_space(8).gauge(w))
        for budget in (1.0, 7.5):
            s = hand_scales(
                g, barrett, w, torque_limits=np.full(n_joints, np.inf), normal_force_budget=budget
            )
            finite = np.isfinite(gauge) & (gauge > 0)
            np.testing.assert_allclose(s[finite], budget / gauge[finite], rtol=RTOL)
            assert np.all(s[np.isinf(gauge)] == 0.0)
            compared += int(finite.sum())
        # Huge but finite limits do not bind: the same answer.
        s = hand_scales(
            g, barrett, w, torque_limits=np.full(n_joints, 1e7), normal_force_budget=1.0
        )
        np.testing.assert_allclose(s[finite], 1.0 / gauge[finite], rtol=RTOL)
    assert compared >= 30


def test_hand_gauges_normalise_out_the_fingertip_force(barrett, mouse_grasps, mouse_task):
    w = mouse_task.wrenches[:10]
    g = mouse_grasps[0]
    s10 = hand_scales(g, barrett, w, fingertip_force=10.0)
    s20 = hand_scales(g, barrett, w, fingertip_force=20.0)
    np.testing.assert_allclose(s20, 2.0 * s10, rtol=RTOL)
    gauges = hand_gauges(g, barrett, w)
    finite = np.isfinite(s10) & (s10 > 0)
    np.testing.assert_allclose(gauges[finite], 10.0 / s10[finite], rtol=RTOL)
    default = _core.ExecutionRequest().fingertip_force
    np.testing.assert_allclose(
        hand_scales(g, barrett, w), hand_scales(g, barrett, w, fingertip_force=default)
    )


def test_q_hand_curve_is_the_empirical_cdf_of_the_hand_gauges(barrett, mouse_grasps, mouse_task):
    w = mouse_task.wrenches[:24]
    g = mouse_grasps[1]
    ks = np.array([0.0, 1.0, 5.0, 20.0, 100.0, 1e4])
    gauges = hand_gauges(g, barrett, w)
    curve = q_hand(g, barrett, w, ks)
    np.testing.assert_allclose(curve, [(gauges <= k).mean() for k in ks])
    assert np.all(np.diff(curve) >= 0)
    # The same role as the paper's gauges: fed those, it is the paper's Q-k curve.
    gws = g.wrench_space()
    paper = np.asarray(gws.gauge(w))
    ks_pos = ks[1:]
    np.testing.assert_allclose(q_hand_curve(paper, ks_pos), gws.coverage_curve(w, ks_pos))
    weights = np.linspace(0.5, 2.0, len(w))
    np.testing.assert_allclose(
        q_hand_curve(paper, ks_pos, weights), gws.coverage_curve(w, ks_pos, weights)
    )
    d = _core.Disturbances(w, weights)
    np.testing.assert_allclose(q_hand(g, barrett, d, ks), q_hand_curve(gauges, ks, weights))


# --------------------------------------------------------------------------- the pinch
D = 0.02  # m: contacts at x = -+D
H = 0.08  # m: the joints sit H above their contacts (the lever of a normal force)
MU = 0.5


def _pinch_hand(mimic: bool, height: float = H):
    """A palm (root) and two one-link fingers on revolute joints about y, ``height`` right above
    their contacts: a normal (x) force f has torque -height f_x about its joint, a tangential one
    none."""

    def origin(x):
        T = np.eye(4)
        T[:3, 3] = (x, 0.0, height)
        return T

    joints = [
        {
            "name": "j1",
            "type": "revolute",
            "parent_link": 0,
            "child_link": 1,
            "origin": origin(-D),
            "axis": [0.0, 1.0, 0.0],
            "lower": -1.0,
            "upper": 1.0,
            "mimic": None,
        },
        {
            "name": "j2",
            "type": "revolute",
            "parent_link": 0,
            "child_link": 2,
            "origin": origin(D),
            "axis": [0.0, 1.0, 0.0],
            "lower": -1.0,
            "upper": 1.0,
            "mimic": {"joint": "j1", "multiplier": -1.0, "offset": 0.0} if mimic else None,
        },
    ]
    desc = {
        "name": "pinch",
        "source": "test",
        "links": [{"name": n, "shapes": []} for n in ("palm", "f1", "f2")],
        "joints": joints,
    }
    return _core.build_hand(desc)


def _grasp(hand, points, normals, links, center=(0.0, 0.0, 0.0), friction=MU):
    points = np.asarray(points, dtype=float)
    n_joints = len(hand.joint_names)
    return GraspResult(
        position=1,
        candidate_index=0,
        thumb_vertex=0,
        thumb_site=points[0],
        thumb_direction=np.array([1.0, 0.0, 0.0]),
        pitch=0.0,
        preshape=np.zeros(hand.n_dofs),
        wrist=np.eye(4),
        dofs=np.zeros(hand.n_dofs),
        joints=np.zeros(n_joints),
        contact_points=points,
        contact_normals=np.asarray(normals, dtype=float),
        contact_links=np.asarray(links, dtype=int),
        contact_link_names=tuple(hand.link_names[i] for i in links),
        contact_depths=np.zeros(len(points)),
        friction=friction,
        q=0.0,
        epsilon=0.0,
        volume=0.0,
        k_m=math.inf,
        force_closure=False,
        gws_rank=0,
        score=0.0,
        curve_ks=np.zeros(0),
        curve_q=np.zeros(0),
        rho=D,
        k=1.0,
        center=np.asarray(center, dtype=float),
        seed=0,
        hand=hand.name,
        object="box",
    )


def _pinch(hand):
    return _grasp(hand, [(-D, 0, 0), (D, 0, 0)], [(1, 0, 0), (-1, 0, 0)], [1, 2])


@pytest.mark.parametrize("mimic", [False, True])
def test_pinch_closed_forms(mimic):
    hand = _pinch_hand(mimic)
    grasp = _pinch(hand)
    L1, L2 = 0.6, 1.5  # N m
    limits = np.array([L1, L2])
    W = 3.0
    w = np.array(
        [
            [W, 0, 0, 0, 0, 0],  # pushes into finger 2: its normal force, lever H
            [-W, 0, 0, 0, 0, 0],  # into finger 1
            [0, 0, W, 0, 0, 0],  # along the pads: friction 2 mu N, N at the weaker finger's limit
            [0, W, 0, 0, 0, 0],
            [0, 0, 0, 0, 0, W],  # a torque about z: opposite tangential forces, lever D each
            [0, 0, 0, W, 0, 0],  # a torque about the pinch line: a point pinch cannot resist it
        ]
    )
    s = hand_scales(grasp, hand, w, torque_limits=limits)
    # The cone edges of n = +-x include +-z and +-y tangents, so the pyramid is exact here.
    tangents = np.asarray(grasp.contacts().tangents)
    assert np.allclose(np.abs(tangents[:, 2]), 1.0)
    expected = [
        L2 / (H * W),
        L1 / (H * W),
        2 * MU * min(L1, L2) / (H * W),
        2 * MU * min(L1, L2) / (H * W),
        2 * D * MU * min(L1, L2) / (H * W),
        0.0,
    ]
    np.testing.assert_allclose(s, expected, rtol=RTOL, atol=1e-12)
    # The torque limits bind: doubling one finger's limit doubles only its push.
    s2 = hand_scales(grasp, hand, w[:2], torque_limits=[L1, 2 * L2])
    np.testing.assert_allclose(s2, [2 * L2 / (H * W), L1 / (H * W)], rtol=RTOL)


def test_pinch_with_one_motor_for_both_fingers():
    """motors="dof" on the mimic pinch (j2 = -j1): one motor with j1's limit squeezes both
    fingers, so a push into either finger gets L1 / H, and a push along the pads, which needs
    both normal forces, only half of the per-joint answer."""
    hand = _pinch_hand(True)
    grasp = _pinch(hand)
    L1, L2, W = 0.6, 1.5, 3.0
    w = np.array([[W, 0, 0, 0, 0, 0], [-W, 0, 0, 0, 0, 0], [0, 0, W, 0, 0, 0]])
    s = hand_scales(grasp, hand, w, torque_limits=[L1, L2], motors="dof")
    np.testing.assert_allclose(
        s, [L1 / (H * W), L1 / (H * W), MU * L1 / (H * W)], rtol=RTOL, atol=1e-12
    )
    # Without a mimic each joint is its own DOF: the two models agree.
    free = _pinch_hand(False)
    a = hand_scales(_pinch(free), free, w, torque_limits=[L1, L2], motors="dof")
    b = hand_scales(_pinch(free), free, w, torque_limits=[L1, L2])
    np.testing.assert_allclose(a, b, rtol=RTOL)


def test_pinch_without_limits_is_the_paper_gauge():
    hand = _pinch_hand(False)
    grasp = _pinch(hand)
    w = np.array([[2.0, 0, 0, 0, 0, 0], [0, 0, 1.0, 0, 0, 0], [0, 0, 0, 0, 0, 0.01]])
    gauge = np.asarray(grasp.wrench_space(8).gauge(w))
    np.testing.assert_allclose(gauge, [2.0, 1.0 / MU, 0.01 / (D * MU)], rtol=RTOL)
    s = hand_scales(grasp, hand, w, torque_limits=[np.inf, np.inf], normal_force_budget=4.0)
    np.testing.assert_allclose(s, 4.0 / gauge, rtol=RTOL)
    # Without any bound every resisted direction is resisted at every scale.
    s = hand_scales(grasp, hand, w, torque_limits=[np.inf, np.inf])
    assert np.all(np.isinf(s))


def test_hand_gauge_of_a_finger_pressing_at_its_lever_is_the_paper_gauge():
    """The normalisation: the rule's limit of a joint is fingertip_force x its lever, so a finger
    whose normal force acts at that lever needs exactly the force the paper's gauge counts."""
    hand = _pinch_hand(False)
    grasp = _pinch(hand)
    lever = np.asarray(_core._joint_torque_limits(hand, 1.0))  # m: limit per N of fingertip force
    W = 4.0
    w = np.array([[W, 0, 0, 0, 0, 0], [-2 * W, 0, 0, 0, 0, 0]])
    paper = np.asarray(grasp.wrench_space().gauge(w))
    np.testing.assert_allclose(paper, [W, 2 * W], rtol=RTOL)
    # Pressing at H instead of the lever takes H / lever times the force.
    np.testing.assert_allclose(
        hand_gauges(grasp, hand, w), [W * H / lever[1], 2 * W * H / lever[0]], rtol=RTOL
    )
    at_lever = _pinch_hand(False, height=float(lever[0]))
    np.testing.assert_allclose(hand_gauges(_pinch(at_lever), at_lever, w), paper, rtol=RTOL)


def test_a_palm_contact_loads_no_joint():
    """The palm (root) is held by the arm: a push into it is resisted at every scale, whatever
    the finger limits."""
    hand = _pinch_hand(False)
    grasp = _grasp(
        hand, [(0, 0, D), (-D, 0, 0), (D, 0, 0)], [(0, 0, -1), (1, 0, 0), (-1, 0, 0)], [0, 1, 2]
    )
    J = contact_jacobians(grasp, hand)
    assert np.all(J[0] == 0)
    # Finger 1's contact sits H below its joint (axis y): a unit joint speed moves it along -x.
    np.testing.assert_allclose(J[1, :, 0], [-H, 0, 0], atol=1e-15)
    assert np.all(J[1, :, 1] == 0) and np.all(J[2, :, 0] == 0)
    s = hand_scales(
        grasp, hand, [[0, 0, 1.0, 0, 0, 0], [0, 0, -1.0, 0, 0, 0]], torque_limits=[0.5, 0.5]
    )
    assert math.isinf(s[0])
    # Pulling away from the palm: only the fingers' friction, 2 mu N with N = L / H.
    assert s[1] == pytest.approx(2 * MU * 0.5 / H, rel=RTOL)


def test_zero_wrench_and_unresisted_wrench():
    hand = _pinch_hand(False)
    grasp = _grasp(hand, [(-D, 0, 0)], [(1, 0, 0)], [1])
    s = hand_scales(
        grasp,
        hand,
        [[0.0] * 6, [1.0, 0, 0, 0, 0, 0], [-1.0, 0, 0, 0, 0, 0]],
        torque_limits=[1.0, 1.0],
    )
    assert math.isinf(s[0])
    assert s[1] == 0.0  # one finger pushing +x cannot resist a +x disturbance
    assert s[2] == pytest.approx(1.0 / H, rel=RTOL)
    g = hand_gauges(grasp, hand, [[1.0, 0, 0, 0, 0, 0], [0.0] * 6])
    assert math.isinf(g[0]) and g[1] == 0.0


# --------------------------------------------------------------------------- bad input
def _with(grasp, **changes):
    from dataclasses import replace

    return replace(grasp, **changes)


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [
        ({"fingertip_force": 0.0}, "fingertip_force"),
        ({"fingertip_force": -2.0}, "fingertip_force"),
        ({"fingertip_force": math.nan}, "fingertip_force"),
        ({"torque_limits": [1.0]}, "torque_limits"),
        ({"torque_limits": [1.0, math.nan]}, "torque_limits"),
        ({"torque_limits": [1.0, -1.0]}, "torque_limits"),
        ({"torque_limits": [1.0, 1.0], "fingertip_force": 5.0}, "fingertip_force"),
        ({"cone_edges": 2}, "cone_edges"),
        ({"cone_edges": 8.0}, "cone_edges"),
        ({"normal_force_budget": 0.0}, "normal_force_budget"),
        ({"motors": "finger"}, "motors"),
        ({"motors": None}, "motors"),
    ],
)
def test_bad_arguments_are_named(kwargs, name):
    hand = _pinch_hand(False)
    with pytest.raises(ValueError, match=name):
        hand_scales(_pinch(hand), hand, np.ones((2, 6)), **kwargs)


@pytest.mark.parametrize(
    ("w", "pattern"),
    [
        (np.ones((3, 5)), r"disturbances: .*\(N, 6\)"),
        (np.ones(6), r"disturbances: .*\(N, 6\)"),
        (np.zeros((0, 6)), "disturbances: expected at least one"),
        (np.full((2, 6), np.nan), "disturbances: expected finite"),
        ([[1, 2, 3, 4, 5, math.inf]], "disturbances: expected finite"),
        ("wrenches", "disturbances"),
    ],
)
def test_bad_disturbances_are_named(w, pattern):
    hand = _pinch_hand(False)
    with pytest.raises(ValueError, match=pattern):
        hand_scales(_pinch(hand), hand, w, torque_limits=[1.0, 1.0])


def test_bad_grasps_are_named(barrett):
    hand = _pinch_hand(False)
    grasp = _pinch(hand)
    w = np.ones((1, 6))
    empty = _with(
        grasp,
        contact_points=np.zeros((0, 3)),
        contact_normals=np.zeros((0, 3)),
        contact_links=np.zeros(0, dtype=int),
        contact_link_names=(),
    )
    cases = [
        (empty, hand, "grasp: expected a grasp with at least one contact"),
        (_with(grasp, contact_links=np.array([1, 7])), hand, "grasp.contact_links"),
        (_with(grasp, contact_links=np.array([1, -1])), hand, "grasp.contact_links"),
        (_with(grasp, contact_links=np.array([1])), hand, "grasp.contact_links"),
        (_with(grasp, contact_link_names=("f1", "thumb")), hand, "grasp.contact_link_names"),
        (_with(grasp, joints=np.zeros(5)), hand, "grasp.joints"),
        (_with(grasp, joints=np.array([0.0, math.nan])), hand, "grasp.joints"),
        (
            _with(grasp, contact_points=np.array([[math.nan, 0, 0], [D, 0, 0]])),
            hand,
            "grasp.contact_points",
        ),
        (_with(grasp, rho=0.0), hand, "grasp.rho"),
        (grasp, barrett, "grasp"),  # planned with another hand: its joints do not fit
        ({"contact_points": []}, hand, "grasp: expected a GraspResult"),
        (grasp, "barrett", "hand: expected a taskwrench HandModel"),
    ]
    for g, h, pattern in cases:
        with pytest.raises(ValueError, match=pattern):
            hand_scales(g, h, w, torque_limits=[1.0, 1.0])
        with pytest.raises(ValueError, match=pattern.split(":")[0]):
            contact_jacobians(g, h)


@pytest.mark.parametrize(
    ("args", "pattern"),
    [
        (([], [1.0]), "gauges"),
        (([[1.0]], [1.0]), "gauges"),
        (([math.nan], [1.0]), "gauges"),
        (([-1.0], [1.0]), "gauges"),
        (([1.0], []), "ks"),
        (([1.0], [math.inf]), "ks"),
        (([1.0], [-1.0]), "ks"),
        (([1.0, 2.0], [1.0], [1.0]), "weights"),
        (([1.0, 2.0], [1.0], [0.0, 0.0]), "weights"),
        (([1.0, 2.0], [1.0], [1.0, -1.0]), "weights"),
    ],
)
def test_bad_curve_inputs_are_named(args, pattern):
    with pytest.raises(ValueError, match=pattern):
        q_hand_curve(*args)


def test_q_hand_checks_ks_before_solving():
    hand = _pinch_hand(False)
    with pytest.raises(ValueError, match="ks"):
        q_hand(_pinch(hand), hand, np.ones((2, 6)), [-1.0])
