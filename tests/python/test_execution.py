"""Simulated task execution (Table 1 in simulation): discrimination, seeding, bad input, CLI."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from taskwrench import TaskWrenchCluster, _core
from taskwrench.assets import asset_path
from taskwrench.cli import main
from taskwrench.validation import execute_grasp, validate

R, LENGTH, SEG, RINGS = 0.02, 0.2, 48, 21  # a 40 x 200 mm rod, 0.25 kg at 1000 kg/m^3
QUICK = {"settle_time": 0.3}  # s: shorter hold, the sequences below are short too


def _cylinder() -> _core.TriangleMesh:
    a = 2 * np.pi * np.arange(SEG) / SEG
    zs = np.linspace(-LENGTH / 2, LENGTH / 2, RINGS)
    verts = [[R * np.cos(t), R * np.sin(t), z] for z in zs for t in a]
    verts += [[0, 0, -LENGTH / 2], [0, 0, LENGTH / 2]]
    tris = []
    for i in range(RINGS - 1):
        for j in range(SEG):
            p, q = i * SEG + j, i * SEG + (j + 1) % SEG
            tris += [[p, q, q + SEG], [p, q + SEG, p + SEG]]
    bottom, top = len(verts) - 2, len(verts) - 1
    for j in range(SEG):
        tris += [
            [bottom, (j + 1) % SEG, j],
            [top, (RINGS - 1) * SEG + j, (RINGS - 1) * SEG + (j + 1) % SEG],
        ]
    return _core.TriangleMesh(np.array(verts), np.array(tris))


@pytest.fixture(scope="module")
def barrett():
    return _core.load_hand(str(asset_path("hands", "barrett_bh8_280.urdf")), None, [])


@pytest.fixture(scope="module")
def rod():
    mesh = _cylinder()
    return _core.PlanningObject(mesh, _core.load_thumb_regions(mesh), 1000.0)


def _grasp_at_ring(hand, obj, ring: int) -> dict:
    """Thumb on (r, 0, z_ring) pointing round the shaft; the fingers close opposite. Ring 10 is
    mid-height (three fingers wrap the rod round its COM); ring 1 is 10 mm from the bottom face,
    where F1 or F2 (25 mm off the thumb's plane) passes beyond the face."""
    preshape = np.zeros(hand.n_dofs)
    preshape[hand.dof_index("f3_prox_joint")] = 0.3
    request = _core.PlanRequest()
    request.preshapes = preshape[None, :]
    g = _core._auto_grasp(
        hand, obj, request, _core.GraspCandidate(ring * SEG, np.array([0.0, 1.0, 0.0]), 0.0, 0)
    )
    assert g["rejection"] == "none"
    g["touching"] = len(g["contacts"])
    return g


def _push(force, samples: int = 40, lever=None) -> np.ndarray:
    """A force (N) at the COM ramped in over 0.1 s at 100 Hz, or applied at `lever` (m from the
    COM, object frame) as force plus torque."""
    ramp = np.minimum(1.0, np.arange(1, samples + 1) / 10.0)[:, None]
    w = np.zeros((samples, 6))
    w[:, :3] = ramp * np.asarray(force, float)
    if lever is not None:
        w[:, 3:] = np.cross(np.asarray(lever, float), w[:, :3])
    return w


def test_enclosing_grasp_holds_a_small_disturbance_and_fails_far_above_20_newtons(barrett, rod):
    good = _grasp_at_ring(barrett, rod, 10)
    assert good["touching"] == 3
    small = execute_grasp(barrett, rod, good, _push([2.0, 0.0, 2.0]), **QUICK)
    assert small.success, (small.failure, small.max_slip_distance, small.max_slip_angle)
    assert small.max_slip_distance < 0.5 * small.slip_distance_threshold
    assert small.slip_trace.shape == (40, 2)
    np.testing.assert_allclose(small.torque_limits[barrett.joint_names.index("f1_prox_joint")], 2.4)
    # Friction can give at most mu x the squeeze (3 fingers x ~20 N): 200 N along the axis wins.
    big = execute_grasp(barrett, rod, good, _push([0.0, 0.0, 200.0]), **QUICK)
    assert not big.success and big.failure == "disturbance"
    assert 0 < big.failure_time <= 0.4


def test_bullet_says_which_links_press_after_closing_through_the_one_protocol(barrett, rod):
    # The enclosing grasp: its three fingers wrap the rod, so each finger's links press on it;
    # the end grasp (two fingers beyond the face) has fewer pressing links.
    good, end = _grasp_at_ring(barrett, rod, 10), _grasp_at_ring(barrett, rod, 1)
    req = _core.ExecutionRequest()
    state = _core._closing_state(barrett, rod, good["wrist"], good["joints"], req)
    fingers = {link.link.split("_")[0] for link in state.links}
    assert {"f1", "f2", "f3"} <= fingers, [(c.link, c.force) for c in state.links]
    assert all(c.force > 0.05 and c.points >= 1 for c in state.links)
    assert req.close_time <= state.close_duration <= req.max_close_time
    assert state.weight == pytest.approx(float(rod.mass.mass) * 9.80665)
    fewer = _core._closing_state(barrett, rod, end["wrist"], end["joints"], req)
    assert len(fewer.links) < len(state.links)


def test_seeded_trials_discriminate_a_centred_from_an_end_grasp(barrett, rod):
    centred, end = _grasp_at_ring(barrett, rod, 10), _grasp_at_ring(barrett, rod, 1)
    assert end["touching"] == 2  # thumb and one finger only
    # 10 N sideways at the top end of the rod: a torque of 1 N m about the COM.
    task = _push([10.0, 0.0, 0.0], samples=30, lever=[0.0, 0.0, 0.1])
    res = validate(
        barrett, rod, [centred, end], task, trials=4, seed=3, progress=False, threads=2, **QUICK
    )
    assert res.success_rates.shape == (2,)
    assert res.grasps[0].success_rate == 1.0
    assert res.grasps[1].success_rate == 0.0
    assert res.slip_mm == 10.0 and res.slip_deg == 10.0 and res.seed == 3
    for t in res.grasps[0].trials:
        assert np.linalg.norm(t.perturbation.translation) <= 0.003
        assert abs(t.perturbation.friction_scale - 1.0) <= 0.2


def test_seeded_validation_repeats_and_ignores_thread_count(barrett, rod):
    g = _grasp_at_ring(barrett, rod, 10)
    task = _push([3.0, -2.0, 1.0], samples=15)
    a = validate(barrett, rod, [g], task, trials=2, seed=7, threads=1, progress=False, **QUICK)
    b = validate(barrett, rod, [g], task, trials=2, seed=7, threads=2, progress=False, **QUICK)
    c = validate(barrett, rod, [g], task, trials=2, seed=8, threads=1, progress=False, **QUICK)
    for ta, tb in zip(a.grasps[0].trials, b.grasps[0].trials):
        assert ta.seed == tb.seed
        assert ta.max_slip_distance == tb.max_slip_distance
        np.testing.assert_array_equal(ta.slip_trace, tb.slip_trace)
    assert a.grasps[0].trials[0].seed != c.grasps[0].trials[0].seed
    assert not np.array_equal(
        a.grasps[0].trials[0].perturbation.translation,
        c.grasps[0].trials[0].perturbation.translation,
    )


def test_a_planned_force_closure_grasp_on_the_mouse_holds_under_gravity_alone():
    """Regression: the mouse's best planned grasp (force closure, palm and three fingertips) used
    to drop at 'settle' with no disturbance at all: the planner leaves the palm up to ~0.6 mm
    inside the object (plus Bullet margins), nothing removed that overlap while the object was
    static, and phase 2 removed it in one step, kicking the object into the ratcheted fingers
    (slip 10 mm / 10 deg within 0.19 s). The object now starts touching the palm: it holds,
    drifting a few degrees at most while gravity loads the fingers."""
    from taskwrench import load_twc, planning

    obj = planning.load_object(str(asset_path("objects", "mouse.ply")))
    twc = load_twc(str(asset_path("tasks", "mouse_sliding.csv")))
    req = planning.PlanRequest(max_candidates=600, top=5, progress=False)
    # The box-link Barrett the regression was found on: the true-shape hand's top 20 of these
    # 600 candidates have no grasp with the palm and all three distal links (its best enclosing
    # one, the palm, F1's proximal and F2's and F3's distal links, rotates the mouse 10 degrees
    # at 'settle' without a perturbation and holds 5 of 5 seeded trials in both simulators).
    hand = planning.load_hand("barrett_boxes")
    # The best of the top 5 with the palm and all three fingers (the top one, palm and a single
    # finger, is force closure only through the palm patch's torsional friction, which Bullet's
    # one-point face contacts cannot give: see execution.hpp).
    enclosing = [
        g
        for g in planning.plan(hand, obj, twc, req).grasps
        if {"palm", "f1_dist_link", "f2_dist_link", "f3_dist_link"} <= set(g.contact_link_names)
    ]
    assert enclosing
    g = enclosing[0]
    assert g.epsilon > 0 and g.force_closure
    res = execute_grasp(hand, obj, g, np.zeros((10, 6)), sample_rate=100.0)
    assert res.success, (res.failure, res.failure_time, res.settle_slip_distance)
    assert res.settle_slip_distance < 0.003 and res.settle_slip_angle < np.radians(6.0)


@pytest.mark.slow  # Table 1's full search of the plug, then 30 trials in two simulators
def test_a_planned_plug_grasp_against_the_palm_is_not_kicked_out_at_release():
    """Regression: every Table 1 plug trial dropped at 'settle', before any disturbance. The
    fingers closed on a STATIC plug, where their squeezes need not balance and a proximal link
    touching near its own joint axis piled up ~2 kN; at release the unbalanced squeeze kicked the
    60 g plug (1.7 rad/s in the first step) and it fell within ~35 ms. Even this grasp, the
    best-covering one that presses the plug against the palm with three fingers (force closure),
    lost 7 of 10 trials that way (hold_object_while_closing=True still does). The fingers now
    close on the free plug (no gravity until they have closed), which they move by up to ~14 mm
    and ~22 degrees to where their squeezes balance, so no trial is kicked out at release.

    That drift is now judged (close_slip_distance / close_slip_angle, 10 mm / 15 degrees): where
    the fingers pushed the plug beyond it, the grasp that holds is not the planned one and the
    trial fails with phase "closing" (measured on this grasp: 6 of 10 in Bullet, 4 of 10 in
    MuJoCo). With the drift not judged (inf), the trials hold as before. The plan is Table 1's
    own (full settings, seed 0, last demonstration held out)."""
    from taskwrench.experiments.common import FULL, plan_held_out
    from taskwrench.planning import load_hand, rerank

    hand = load_hand("barrett")
    p = plan_held_out(hand, "plug_insertion", FULL, 0)
    palm = [
        g
        for g in rerank(p.result, "coverage").grasps
        if g.force_closure and "palm" in set(g.contact_link_names)
    ]
    assert palm, "no force-closure plug grasp against the palm"
    req = _core.ExecutionRequest()
    runs = {}
    for sim in ("bullet", "mujoco"):
        v = validate(
            hand,
            p.obj,
            [palm[0]],
            np.zeros((10, 6)),
            trials=10,
            seed=0,
            progress=False,
            simulator=sim,
        )
        runs[sim] = trials = v.grasps[0].trials
        # No trial is kicked out at release.
        kicked = [t.seed for t in trials if t.failure == "settle" and t.failure_time < 0.1]
        assert not kicked, (sim, kicked)
        # "closing" exactly where the drift crossed a closing threshold, with the thresholds
        # recorded.
        for t in trials:
            beyond = (
                t.close_slip_distance > req.close_slip_distance
                or t.close_slip_angle > req.close_slip_angle
            )
            assert (t.failure == "closing") == beyond, (sim, t.to_dict(trace=False))
            assert t.close_slip_distance_threshold == req.close_slip_distance
            assert t.close_slip_angle_threshold == req.close_slip_angle
    assert any(t.failure == "closing" for t in runs["bullet"])
    # Not judged: the drifted trials go on and the free-object closing holds the plug.
    free = validate(
        hand,
        p.obj,
        [palm[0]],
        np.zeros((10, 6)),
        trials=10,
        seed=0,
        progress=False,
        close_slip_distance=math.inf,
        close_slip_angle=math.inf,
    )
    assert sum(t.success for t in free.grasps[0].trials) >= 9
    assert not any(t.failure == "closing" for t in free.grasps[0].trials)
    held = validate(
        hand,
        p.obj,
        [palm[0]],
        np.zeros((10, 6)),
        trials=10,
        seed=0,
        progress=False,
        hold_object_while_closing=True,
    )
    assert sum(not t.success for t in held.grasps[0].trials) >= 5
    mj_held = [t for t in runs["mujoco"] if t.failure != "closing"]
    assert mj_held and all(t.success for t in mj_held)
    assert np.median([t.settle_slip_angle for t in mj_held]) < np.radians(2.0)


def test_a_cluster_with_gravity_included_is_applied_as_recorded(barrett, rod):
    """The weight in the samples replaces the world's: a cluster holding exactly the rod's weight
    (-z, object frame) behaves like no disturbance with world gravity."""
    g = _grasp_at_ring(barrett, rod, 10)
    weight = rod.mass.mass * 9.80665
    w = np.zeros((20, 6))
    w[:, 2] = -weight
    twc = TaskWrenchCluster(
        w, gravity="included", sample_rate=100.0, reference_point=tuple(rod.center)
    )
    with_weight = execute_grasp(barrett, rod, g, twc, **QUICK)
    without = execute_grasp(barrett, rod, g, np.zeros((20, 6)), **QUICK)
    assert with_weight.success and without.success
    assert abs(with_weight.max_slip_distance - without.max_slip_distance) < 2e-4
    unknown = TaskWrenchCluster(w, sample_rate=100.0)
    with pytest.raises(ValueError, match="task_gravity"):
        execute_grasp(barrett, rod, g, unknown, **QUICK)


def test_validation_follows_the_planner_frame_policy(barrett, rod):
    """A cluster about a point 5 mm from the COM is refused, as the planner refuses it; with
    shift_to_com its torques are moved by twc.frames.shift_reference, exactly."""
    from taskwrench.twc.frames import shift_reference

    g = _grasp_at_ring(barrett, rod, 10)
    w = _push([0.5, 0.0, 0.0], samples=10)
    ref = np.asarray(rod.center) + [0.0, 0.0, 0.005]
    twc = TaskWrenchCluster(w, gravity="removed", sample_rate=100.0, reference_point=tuple(ref))
    with pytest.raises(ValueError, match=r"5\.0 mm away.*--shift-to-com"):
        execute_grasp(barrett, rod, g, twc, **QUICK)
    shifted = execute_grasp(barrett, rod, g, twc, shift_to_com=True, **QUICK)
    by_hand = execute_grasp(barrett, rod, g, shift_reference(w, ref, rod.center), **QUICK)
    assert shifted.max_slip_distance == by_hand.max_slip_distance
    np.testing.assert_array_equal(shifted.slip_trace, by_hand.slip_trace)


def test_bad_input_is_refused_with_a_clear_message(barrett, rod):
    g = _grasp_at_ring(barrett, rod, 10)
    task = _push([1.0, 0.0, 0.0], samples=5)
    with pytest.raises(ValueError, match="task"):
        validate(barrett, rod, [g], np.zeros((0, 6)), trials=1, progress=False)
    with pytest.raises(ValueError, match="slip_distance"):
        validate(barrett, rod, [g], task, trials=1, slip_mm=0.0, progress=False)
    with pytest.raises(ValueError, match="slip_angle"):
        validate(barrett, rod, [g], task, trials=1, slip_deg=-5.0, progress=False)
    with pytest.raises(ValueError, match="trials"):
        validate(barrett, rod, [g], task, trials=0, progress=False)
    with pytest.raises(ValueError, match="joints"):
        execute_grasp(barrett, rod, {"wrist": g["wrist"], "joints": np.zeros(7)}, task)
    bad = dict(g, wrist=np.full((4, 4), np.nan))
    with pytest.raises(ValueError, match="wrist"):
        execute_grasp(barrett, rod, bad, task)
    with pytest.raises(ValueError, match="unknown field"):
        execute_grasp(barrett, rod, g, task, settle_tme=0.1)


def _plan_file(tmp_path, grasps, hand="barrett_bh8_280", obj_path=""):
    """A plan file of the format written before plans recorded their hand's files (the hand is
    found by its name) holding auto-grasps: what validate reads (wrist, joints) is the
    auto-grasp's; the metrics, which it does not read, are left at zero."""

    def grasp(i, g):
        return {
            "rank": i + 1,
            "candidate_index": i,
            "thumb_vertex": 0,
            "thumb_site": [0.0, 0.0, 0.0],
            "thumb_direction": [0.0, 0.0, 1.0],
            "pitch": 0.0,
            "preshape": np.asarray(g["dofs"]).tolist(),
            "wrist": np.asarray(g["wrist"]).tolist(),
            "dofs": np.asarray(g["dofs"]).tolist(),
            "joints": np.asarray(g["joints"]).tolist(),
            "contact_points": [],
            "contact_normals": [],
            "contact_links": [],
            "contact_link_names": [],
            "contact_depths": [],
            "friction": 1.0,
            "q": 0.0,
            "epsilon": 0.0,
            "volume": 0.0,
            "k_m": None,
            "force_closure": False,
            "gws_rank": 0,
            "score": 0.0,
            "curve_ks": [],
            "curve_q": [],
            "rho": 1.0,
            "k": 1.0,
            "center": [0.0, 0.0, 0.0],
            "seed": 0,
            "hand": hand,
            "object": obj_path,
        }

    doc = {
        "format": "taskwrench.plan/1",
        "grasps": [grasp(i, g) for i, g in enumerate(grasps)],
        "candidates": len(grasps),
        "evaluated": len(grasps),
        "valid": len(grasps),
        "rejected": {},
        "contact_seconds": 0.0,
        "hull_seconds": 0.0,
        "coverage_seconds": 0.0,
        "wall_seconds": 0.0,
        "threads": 1,
        "cancelled": False,
        "rho": 1.0,
        "k": 1.0,
        "ks": [],
        "seed": 0,
        "objective": "coverage",
        "method": "exhaustive",
        "hand": hand,
        "object": obj_path,
        "center": [0.0, 0.0, 0.0],
        "n_disturbances": 0,
    }
    path = tmp_path / "plan.json"
    path.write_text(json.dumps(doc))
    return path


def test_cli_validates_a_plan_file_and_refuses_another_hands(tmp_path, barrett, rod, capsys):
    mesh_path = tmp_path / "rod.ply"
    _core.save_mesh(rod.mesh, str(mesh_path))
    g = _grasp_at_ring(barrett, rod, 10)
    plan = _plan_file(tmp_path, [g], obj_path=str(mesh_path))
    task = tmp_path / "push.csv"
    TaskWrenchCluster(
        _push([2.0, 0.0, 0.0], samples=10),
        gravity="removed",
        sample_rate=100.0,
        reference_point=tuple(rod.center),
    ).save(task)
    out = tmp_path / "validation.json"
    code = main(
        [
            "validate",
            "--grasps",
            str(plan),
            "--task",
            str(task),
            "--trials",
            "1",
            "--seed",
            "2",
            "--out",
            str(out),
            "--no-progress",
        ]
    )
    assert code == 0
    doc = json.loads(out.read_text())
    assert doc["format"] == "taskwrench.validation/1"
    assert doc["seed"] == 2 and doc["trials"] == 1 and doc["slip_mm"] == 10.0
    assert doc["grasps"][0]["success_rate"] == 1.0

    capsys.readouterr()
    # A plan recorded for the Shadow hand, validated with the Barrett: refused by name...
    shadow = _plan_file(tmp_path, [g], hand="shadow_hand", obj_path=str(mesh_path))
    assert (
        main(
            [
                "validate",
                "--grasps",
                str(shadow),
                "--task",
                str(task),
                "--trials",
                "1",
                "--hand",
                "barrett",
                "--no-progress",
            ]
        )
        == 2
    )
    assert "planned for hand 'shadow_hand'" in capsys.readouterr().err
    # ...and with the hand it names, by its joint count.
    assert (
        main(
            [
                "validate",
                "--grasps",
                str(shadow),
                "--task",
                str(task),
                "--trials",
                "1",
                "--no-progress",
            ]
        )
        == 2
    )
    assert "joint values" in capsys.readouterr().err
    short = _plan_file(tmp_path, [dict(g, joints=np.zeros(4))], obj_path=str(mesh_path))
    assert (
        main(
            [
                "validate",
                "--grasps",
                str(short),
                "--task",
                str(task),
                "--trials",
                "1",
                "--no-progress",
            ]
        )
        == 2
    )
    assert "joint values" in capsys.readouterr().err


def test_validate_refuses_an_existing_output_before_running(tmp_path, capsys):
    # The grasp file itself, or an existing --out without --force, is refused at once (exit 2)
    # and left as it was.
    from taskwrench.cli import main

    existing = tmp_path / "validation.json"
    existing.write_text("{}")
    grasps = tmp_path / "plan.json"
    grasps.write_text("{}")
    base = ["validate", "--grasps", str(grasps), "--task", "mouse_sliding", "--trials", "1"]
    assert main([*base, "--out", str(existing)]) == 2
    assert "pass --force" in capsys.readouterr().err
    assert existing.read_text() == "{}"
    assert main([*base, "--out", str(grasps), "--force"]) == 2
    assert "is the input" in capsys.readouterr().err
    assert grasps.read_text() == "{}"
