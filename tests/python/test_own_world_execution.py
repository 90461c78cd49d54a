"""Execution on the user's world: a generated mesh hand (a Barrett URDF with mesh links and no
mimic tags, as a download comes) on a generated STL object, planned after ``hand init``, then
run in both simulators on a grasp that MuJoCo holds; Bullet's drop diagnosis names what presses.

What Bullet does with such a grasp is measured, not assumed (docs/howto/bullet_and_mujoco.md:
one contact point per link, so line contacts turn the object); the test holds both simulators
to the protocol's own rules and Bullet's diagnosis to the physics it reports."""

from __future__ import annotations

import math
import warnings

import pytest
from conftest import require

from taskwrench import _core
from taskwrench.cli import main
from taskwrench.example_hands import write_barrett_urdf
from taskwrench.example_objects import push_task, write_objects
from taskwrench.planning import load_hand, load_object, load_plan_json
from taskwrench.simulators.agreement import compare
from taskwrench.validation import validate

require("mujoco")

pytestmark = pytest.mark.slow


def _handle_stl(folder) -> tuple[str, str]:
    """A cylinder handle STL (r 16 mm, 110 mm) and a push task about its COM."""
    objects = write_objects(folder)
    with pytest.warns(UserWarning, match="no painted thumb region"):
        obj = load_object(str(objects["handle"]))
    task = folder / "push.csv"
    push_task(0, obj.center).save(task)
    return str(objects["handle"]), str(task)


def test_a_mesh_hand_on_an_stl_object_runs_in_both_simulators(tmp_path, capsys):
    urdf = write_barrett_urdf(tmp_path, points=300)
    sidecar = tmp_path / "bh.hand.json"
    assert main(["hand", "init", str(urdf), "--thumb", "bh_finger_3_tip_link",
                 "--out", str(sidecar)]) == 0  # fmt: skip
    mesh, task = _handle_stl(tmp_path)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)  # no painted thumb region: every vertex
        code = main(
            [
                "plan", "--hand", str(urdf), "--hand-sidecar", str(sidecar), "--object", mesh,
                "--task", task, "--spacing", "0.02", "--pitches", "0", "--max-candidates",
                "200", "--seed", "0", "--top", "10", "--threads", "2", "--no-html",
                "--out", str(tmp_path / "plan"),
            ]
        )  # fmt: skip
    capsys.readouterr()
    assert code == 0
    plan = load_plan_json(tmp_path / "plan" / "plan.json")
    hand = load_hand(urdf, sidecar)
    with pytest.warns(UserWarning, match="no painted thumb region"):
        obj = load_object(mesh)
    fc = [g for g in plan.grasps if g.force_closure][:3]
    assert fc, "no force-closure grasp of the mesh hand on the handle"
    runs = {
        sim: validate(hand, obj, fc, task_twc(task), trials=2, seed=0, simulator=sim,
                      progress=False)
        for sim in ("bullet", "mujoco")
    }  # fmt: skip
    held = [i for i, g in enumerate(runs["mujoco"].grasps) if g.successes == len(g.trials)]
    assert held, [
        [t.failure for t in g.trials] for g in runs["mujoco"].grasps
    ]  # MuJoCo holds a planned grasp of the newcomer's hand on the newcomer's object
    doc = compare(runs)
    assert 0.0 <= doc["agreement"] <= 1.0 and len(doc["grasps"]) == len(fc)
    req = _core.ExecutionRequest()
    links = set(hand.link_names)
    for i in held:
        g = fc[i]
        for t in runs["bullet"].grasps[i].trials:
            assert t.failure in ("", *_core.protocol.FAILURE_PHASES)
            state = _core._closing_state(hand, obj, g.wrist, g.joints, req, t.perturbation)
            # Bullet's diagnosis: the links that press are hand links, each with a positive
            # force, and the drift it reports is the trial's own closing drift.
            assert {c.link for c in state.links} <= links
            assert all(c.force > _core.protocol.MIN_LINK_CONTACT_FORCE for c in state.links)
            assert state.close_slip_distance == pytest.approx(t.close_slip_distance, abs=1e-9)
            if t.success:
                assert len(state.links) >= 2  # a held object is pressed by two links at least


def task_twc(path: str):
    from taskwrench.twc import load_twc

    return load_twc(path)


def test_equalizing_makes_the_ratchet_hands_squeeze_its_motors(tmp_path):
    """The ratchet keeps what the closing impact pressed into the contact (in MuJoCo ~5x the
    fingertip force on the handle); ``equalize_time`` releases it after the stall, and each
    finger then presses with its motor's force: the two distal fingers about ``fingertip_force``
    each and the thumb, opposite them, their sum (benchmarks/bench_squeeze.py)."""
    from taskwrench.planning import PlanRequest, plan
    from taskwrench.simulators.mujoco_exec import closing_diagnosis
    from taskwrench.twc import load_twc

    mesh, task = _handle_stl(tmp_path)
    hand = load_hand("barrett")
    with pytest.warns(UserWarning, match="no painted thumb region"):
        obj = load_object(mesh)
    result = plan(hand, obj, load_twc(task), PlanRequest(seed=0, max_candidates=400, top=50,
                                                         progress=False))  # fmt: skip
    tips = {"f1_dist_link", "f2_dist_link", "f3_dist_link"}
    g = next(g for g in result.grasps if g.force_closure and set(g.contact_link_names) == tips)
    fingertip = _core.ExecutionRequest().fingertip_force
    kept = closing_diagnosis(hand, obj, g.wrist, g.joints)["links"]
    equal = closing_diagnosis(hand, obj, g.wrist, g.joints, {"equalize_time": 0.1})["links"]
    assert set(kept) == tips and set(equal) == tips
    assert kept["f1_dist_link"]["force"] > 3 * fingertip  # the impact's, locked in
    for finger in ("f1_dist_link", "f2_dist_link"):
        assert equal[finger]["force"] == pytest.approx(fingertip, rel=0.25)
    thumb = equal["f3_dist_link"]["force"]
    assert thumb == pytest.approx(equal["f1_dist_link"]["force"] + equal["f2_dist_link"]["force"],
                                  rel=0.1)  # fmt: skip


@pytest.fixture(scope="module")
def shadow_bottle_grasp(tmp_path_factory):
    """The Shadow hand, the generated bottle and bench_agreement's best force-closure grasp on it
    (seed 0), which MuJoCo holds in 4 of 5 trials."""
    from taskwrench.planning import PlanRequest, plan

    objects = write_objects(tmp_path_factory.mktemp("objects"))
    with pytest.warns(UserWarning, match="no painted thumb region"):
        obj = load_object(str(objects["bottle"]))
    hand = load_hand("shadow")
    result = plan(hand, obj, push_task(0, obj.center),
                  PlanRequest(seed=0, max_candidates=400, top=50, progress=False))  # fmt: skip
    return hand, obj, next(g for g in result.grasps if g.force_closure)


def test_mujoco_holds_the_shadows_ratchet_on_the_bottle(shadow_bottle_grasp):
    """With the object held at its pose while the fingers close, no ratcheted closing joint of
    the Shadow reopens in MuJoCo by more than its stiff soft limit lets through (0.19 degrees
    measured): the worm gear allows none (ClosingState.ratchet_reopening)."""
    from taskwrench.simulators.mujoco_exec import closing_diagnosis

    hand, obj, g = shadow_bottle_grasp
    held = {"hold_object_while_closing": True}
    assert (
        0.0
        <= closing_diagnosis(hand, obj, g.wrist, g.joints, held)["ratchet_reopening"]
        < (math.radians(0.5))
    )


@pytest.mark.xfail(
    strict=True,
    reason="Bullet's sequential-impulse solve lets the Shadow's closing joints reopen past the "
    "ratchet under the contact load: 22 degrees with the object held static, 58 at the defaults "
    "(docs/howto/bullet_and_mujoco.md); a fix turns this into a pass",
)
def test_bullet_holds_the_shadows_ratchet_on_the_bottle(shadow_bottle_grasp):
    """The same grasp, the same held object, in Bullet: the ratchet should hold to 1 degree."""
    hand, obj, g = shadow_bottle_grasp
    request = _core.ExecutionRequest()
    request.hold_object_while_closing = True
    state = _core._closing_state(hand, obj, g.wrist, g.joints, request)
    assert state.ratchet_reopening < math.radians(1.0)


def test_bullet_jams_when_its_limits_are_all_pulled_back(shadow_bottle_grasp):
    """split_impulse=False reaches Bullet's solver and pulls back every violated joint limit, the
    ratchet's too (ExecutionRequest.split_impulse): on the Shadow's bottle grasp the fingers then
    jam against the rigid contacts, and the largest link force rises many times over (3.2 kN
    against 240 N measured) instead of the ratchet holding."""
    hand, obj, g = shadow_bottle_grasp
    peak = {}
    for split in (True, False):
        request = _core.ExecutionRequest()
        request.split_impulse = split
        state = _core._closing_state(hand, obj, g.wrist, g.joints, request)
        peak[split] = max(c.force for c in state.links)
    assert peak[False] > 5 * peak[True]
