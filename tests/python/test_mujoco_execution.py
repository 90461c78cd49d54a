"""Execution in MuJoCo: the scene against the hand model, discrimination, seeding, the shared
perturbations, the directions protocol, convergence, both simulators, bad input and the CLI."""

from __future__ import annotations

import json

import mujoco
import numpy as np
import pytest
from test_execution import _cylinder, _grasp_at_ring, _plan_file, _push

from taskwrench import TaskWrenchCluster, _core
from taskwrench.assets import asset_path
from taskwrench.cli import main
from taskwrench.simulators.agreement import compare
from taskwrench.simulators.hand_adapter import hand_description
from taskwrench.simulators.mujoco_scene import SCENE_DEFAULTS, build_scene, closing_rates
from taskwrench.validation import as_grasp, execute_grasp, validate

QUICK = {"settle_time": 0.3}
MJ = {"simulator": "mujoco", **QUICK}


@pytest.fixture(scope="module")
def barrett():
    return _core.load_hand(str(asset_path("hands", "barrett_bh8_280.urdf")), None, [])


@pytest.fixture(scope="module")
def rod():
    mesh = _cylinder()
    return _core.PlanningObject(mesh, _core.load_thumb_regions(mesh), 1000.0)


@pytest.mark.parametrize("urdf", ["barrett_bh8_280.urdf", "shadow_hand.urdf"])
def test_the_scene_puts_every_link_where_the_hand_model_does(urdf, rod):
    hand = _core.load_hand(str(asset_path("hands", urdf)), None, [])
    desc = hand_description(hand)
    rng = np.random.default_rng(5)
    lo, hi = np.asarray(hand.lower_limits), np.asarray(hand.upper_limits)
    q = np.asarray(hand.joint_positions(lo + rng.uniform(0.2, 0.8, lo.size) * (hi - lo)))
    wrist = np.eye(4)
    wrist[:3, :3] = np.linalg.qr(rng.normal(size=(3, 3)))[0] * [1, 1, 1]
    if np.linalg.det(wrist[:3, :3]) < 0:
        wrist[:3, 0] *= -1
    wrist[:3, 3] = [0.3, -0.1, 0.2]
    limits = np.asarray(_core._joint_torque_limits(hand, 20.0))
    # Backdrivable: every moving joint is a MuJoCo joint, set to q below.
    scene = build_scene(
        hand,
        desc,
        rod,
        wrist,
        q,
        q,
        limits,
        friction=1.0,
        closing_speed=1.0,
        locked=[False] * q.size,
        mass=0.25,
        settings=SCENE_DEFAULTS,
    )
    data = mujoco.MjData(scene.model)
    data.qpos[scene.qpos_adr] = q[scene.joints]
    mujoco.mj_kinematics(scene.model, data)
    expected = np.asarray(hand.link_poses_from_joints(q, wrist))
    for i, name in enumerate(hand.link_names):
        b = mujoco.mj_name2id(scene.model, mujoco.mjtObj.mjOBJ_BODY, name)
        np.testing.assert_allclose(data.xpos[b], expected[i, :3, 3], atol=1e-9, err_msg=name)
        np.testing.assert_allclose(data.xmat[b].reshape(3, 3), expected[i, :3, :3], atol=1e-9)
    # Every joint that closes a finger is actuated, with the Bullet harness's torque limit.
    rates = closing_rates(hand, desc)
    for j, a in zip(scene.joints, scene.actuator_of):
        assert scene.model.actuator_forcerange[a, 1] == pytest.approx(limits[j])
    assert np.count_nonzero(scene.rates) == np.count_nonzero(rates)


def test_enclosing_grasp_holds_a_small_push_and_fails_far_above_its_squeeze(barrett, rod):
    good = _grasp_at_ring(barrett, rod, 10)
    small = execute_grasp(barrett, rod, good, _push([2.0, 0.0, 2.0]), **MJ)
    assert small.success, (small.failure, small.settle_slip_distance, small.max_slip_distance)
    assert small.max_slip_distance < 0.5 * small.slip_distance_threshold
    assert small.slip_trace.shape == (40, 2)
    np.testing.assert_allclose(small.torque_limits[barrett.joint_names.index("f1_prox_joint")], 2.4)
    # Along the axis only friction holds: at most mu x the squeeze. The ratchet keeps the squeeze
    # the fingers reached while closing, which in MuJoCo sums to 170-290 N of normal force on
    # this rod (links pressing near their joints), so 200 N still holds and 800 N slides out.
    big = execute_grasp(barrett, rod, good, _push([0.0, 0.0, 800.0]), **MJ)
    assert not big.success and big.failure == "disturbance"


def test_a_poor_grasp_fails_under_a_large_torque_that_the_enclosing_grasp_holds(barrett, rod):
    centred, end = _grasp_at_ring(barrett, rod, 10), _grasp_at_ring(barrett, rod, 1)
    # 30 N sideways at the rod's top end: 3 N m about the COM, against two contacts 10 mm from
    # the bottom face (thumb and one finger) or three fingers round the COM.
    task = _push([30.0, 0.0, 0.0], samples=30, lever=[0.0, 0.0, 0.1])
    res = validate(
        barrett, rod, [centred, end], task, trials=3, seed=3, progress=False, threads=2, **MJ
    )
    assert res.simulator == "mujoco" and res.protocol == "task"
    assert res.grasps[0].success_rate == 1.0
    assert res.grasps[1].success_rate == 0.0
    assert all(t.failure in _core.protocol.FAILURE_PHASES for t in res.grasps[1].trials)


def test_seeded_mujoco_runs_repeat_exactly_for_any_thread_count(barrett, rod):
    g = _grasp_at_ring(barrett, rod, 10)
    task = _push([3.0, -2.0, 1.0], samples=15)
    a = validate(barrett, rod, [g], task, trials=2, seed=7, threads=1, progress=False, **MJ)
    b = validate(barrett, rod, [g], task, trials=2, seed=7, threads=2, progress=False, **MJ)
    for ta, tb in zip(a.grasps[0].trials, b.grasps[0].trials):
        assert ta.seed == tb.seed
        assert ta.max_slip_distance == tb.max_slip_distance
        np.testing.assert_array_equal(ta.slip_trace, tb.slip_trace)
    assert a.grasps[0].trials[0].seed != a.grasps[0].trials[1].seed


def test_both_simulators_meet_the_same_perturbations_and_agreement_is_reported(barrett, rod):
    g = _grasp_at_ring(barrett, rod, 10)
    task = _push([1.0, 0.0, 0.0], samples=3)
    fast = {"settle_time": 0.05, "close_time": 0.1}
    runs = {
        sim: validate(
            barrett, rod, [g], task, trials=3, seed=11, progress=False, simulator=sim, **fast
        )
        for sim in ("bullet", "mujoco")
    }
    for tb, tm in zip(runs["bullet"].grasps[0].trials, runs["mujoco"].grasps[0].trials):
        assert tb.seed == tm.seed
        np.testing.assert_array_equal(tb.perturbation.translation, tm.perturbation.translation)
        np.testing.assert_array_equal(tb.perturbation.rotation, tm.perturbation.rotation)
        assert tb.perturbation.friction_scale == tm.perturbation.friction_scale
    req = _core.TrialRequest()
    req.seed = 11
    p, s = _core._trial_perturbations(req)[0]
    assert s == runs["mujoco"].grasps[0].trials[0].seed
    np.testing.assert_array_equal(
        p.translation, runs["mujoco"].grasps[0].trials[0].perturbation.translation
    )
    doc = compare(runs)
    agree = sum(
        tb.success == tm.success
        for tb, tm in zip(runs["bullet"].grasps[0].trials, runs["mujoco"].grasps[0].trials)
    )
    assert doc["agreement"] == agree / 3
    assert len(doc["disagreements"]) == 3 - agree
    assert doc["results"]["mujoco"]["simulator"] == "mujoco"
    assert doc["results"]["bullet"]["format"] == "taskwrench.validation/1"


def test_the_directions_protocol_applies_six_forces_of_the_weight_times_the_factor(barrett, rod):
    g = _grasp_at_ring(barrett, rod, 10)
    ok = validate(barrett, rod, [g], None, trials=1, progress=False, protocol="directions", **MJ)
    assert ok.protocol == "directions" and ok.n_disturbances == 6 * 50
    assert ok.task_gravity == "included"
    assert ok.grasps[0].success_rate == 1.0
    # 80 weights (about 200 N) in every direction: more than friction can give along the axis.
    bad = validate(
        barrett,
        rod,
        [g],
        None,
        trials=1,
        progress=False,
        protocol="directions",
        directions_factor=80.0,
        **MJ,
    )
    assert bad.grasps[0].trials[0].failure == "disturbance"
    # Every protocol parameter is recorded, defaults too, and the options repeat the run.
    assert ok.options["directions_factor"] == 1.0 and ok.options["direction_seconds"] == 0.5
    assert bad.options["directions_factor"] == 80.0
    again = validate(
        barrett,
        rod,
        [g],
        None,
        trials=1,
        progress=False,
        protocol="directions",
        simulator=bad.simulator,
        **bad.options,
    )
    assert again.to_dict() == bad.to_dict()


def test_halving_the_timestep_leaves_the_outcomes_unchanged(barrett, rod):
    grasps = [_grasp_at_ring(barrett, rod, 10), _grasp_at_ring(barrett, rod, 1)]
    task = _push([30.0, 0.0, 0.0], samples=20, lever=[0.0, 0.0, 0.1])
    out = [
        [
            t.success
            for g in validate(
                barrett, rod, grasps, task, trials=2, seed=1, progress=False, internal_step=h, **MJ
            ).grasps
            for t in g.trials
        ]
        for h in (1e-3, 5e-4)
    ]
    assert out[0] == out[1] == [True, True, False, False]


def test_bad_input_is_refused_with_a_clear_message(barrett, rod):
    g = _grasp_at_ring(barrett, rod, 10)
    task = _push([1.0, 0.0, 0.0], samples=2)
    with pytest.raises(ValueError, match="simulator: expected one of bullet, mujoco, got 'physx'"):
        validate(barrett, rod, [g], task, simulator="physx", progress=False)
    with pytest.raises(ValueError, match="protocol: expected one of task, directions"):
        validate(barrett, rod, [g], task, protocol="shake", progress=False)
    with pytest.raises(ValueError, match="simulator"):
        execute_grasp(barrett, rod, g, task, simulator="physx")
    with pytest.raises(ValueError, match="object_margin: a Bullet-only"):
        validate(barrett, rod, [g], task, object_margin=1e-3, progress=False, simulator="mujoco")
    with pytest.raises(ValueError, match="condim: expected 3"):
        validate(barrett, rod, [g], task, condim=6, progress=False, simulator="mujoco")
    with pytest.raises(ValueError, match="unknown field 'timestep'"):
        validate(barrett, rod, [g], task, timestep=1e-3, progress=False, simulator="mujoco")
    with pytest.raises(ValueError, match="directions_factor"):
        validate(barrett, rod, [g], task, directions_factor=2.0, progress=False)
    # The closing limit and the object's collision model, new options, are checked by name.
    for sim in ("bullet", "mujoco"):
        with pytest.raises(ValueError, match="max_close_time: expected"):
            validate(barrett, rod, [g], task, max_close_time=0.1, progress=False, simulator=sim)
    with pytest.raises(ValueError, match="object_collision: expected 'hull' or 'coacd'"):
        validate(
            barrett, rod, [g], task, object_collision="vhacd", progress=False, simulator="mujoco"
        )
    with pytest.raises(ValueError, match="task: protocol='task' needs"):
        validate(barrett, rod, [g], None, progress=False)
    wrist, q = as_grasp(barrett, g)
    shadow = _core.load_hand(str(asset_path("hands", "shadow_hand.urdf")), None, [])
    with pytest.raises(ValueError, match="joints"):
        validate(shadow, rod, [(wrist, q)], task, simulator="mujoco", progress=False)


def test_cli_runs_mujoco_and_both_and_refuses_bad_input(tmp_path, barrett, rod, capsys):
    mesh_path = tmp_path / "rod.ply"
    _core.save_mesh(rod.mesh, str(mesh_path))
    g = _grasp_at_ring(barrett, rod, 10)
    plan = _plan_file(tmp_path, [g], obj_path=str(mesh_path))
    task = tmp_path / "push.csv"
    TaskWrenchCluster(
        _push([1.0, 0.0, 0.0], samples=3),
        gravity="removed",
        sample_rate=100.0,
        reference_point=tuple(rod.center),
    ).save(task)
    base = ["validate", "--grasps", str(plan), "--trials", "1", "--no-progress"]
    out = tmp_path / "both.json"
    code = main([*base, "--task", str(task), "--simulator", "both", "--out", str(out)])
    assert code == 0
    doc = json.loads(out.read_text())
    assert doc["simulators"] == ["bullet", "mujoco"]
    assert doc["results"]["mujoco"]["simulator"] == "mujoco"
    assert "agreement" in capsys.readouterr().out
    out = tmp_path / "directions.json"
    assert (
        main([*base, "--protocol", "directions", "--simulator", "mujoco", "--out", str(out)]) == 0
    )
    doc = json.loads(out.read_text())
    assert doc["protocol"] == "directions" and doc["simulator"] == "mujoco"
    capsys.readouterr()
    assert main([*base, "--simulator", "physx", "--protocol", "directions"]) == 2
    assert (
        "taskwrench: error: simulator: expected one of bullet, mujoco, both"
        in capsys.readouterr().err
    )
    assert main([*base, "--protocol", "wobble"]) == 2
    assert "protocol: expected one of task, directions" in capsys.readouterr().err
    other = _plan_file(tmp_path, [g], hand="shadow_hand", obj_path=str(mesh_path))
    assert (
        main(
            [
                "validate",
                "--grasps",
                str(other),
                "--hand",
                "barrett",
                "--simulator",
                "mujoco",
                "--protocol",
                "directions",
                "--no-progress",
            ]
        )
        == 2
    )
    assert "planned for hand 'shadow_hand'" in capsys.readouterr().err
