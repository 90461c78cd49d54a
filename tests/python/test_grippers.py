"""Parallel grippers: a generated four-bar gripper as a URDF (the loop cut, the jaws' mimic tags
forming a cycle, as in a public Robotiq 2F-85 URDF) and as an MJCF (the loops closed by connect
equalities, passive joints), drafted by ``hand init`` and planned with ``--grasp-type pinch``."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from test_own_hand import handle_object

from taskwrench import _core
from taskwrench.cli import main
from taskwrench.example_hands import (
    GRIPPER_BAR,
    GRIPPER_DRIVER_X,
    GRIPPER_RANGE,
    write_parallel_gripper,
)
from taskwrench.planning.mjcf import read_mjcf
from taskwrench.planning.models import load_hand, load_hand_kinematics, preshape_grid_size

pytest.importorskip("mujoco")


@pytest.fixture(scope="module", params=["urdf", "mjcf"])
def gripper(request, tmp_path_factory):
    folder = tmp_path_factory.mktemp(f"gripper_{request.param}")
    return request.param, write_parallel_gripper(folder, kind=request.param)


def test_the_linkage_is_one_actuated_dof(gripper):
    kind, path = gripper
    hand, _, _ = load_hand_kinematics(path)
    assert hand.n_dofs == 1  # two jaws, two four-bars: one motor
    (dof,) = hand.dof_names
    assert dof.endswith("_driver_joint")
    # Independent reference: the parallelogram keeps each pad upright and moves it on a circle
    # of the bar's length about the driver's pivot; the jaws mirror each other.
    names = list(hand.link_names)
    for q in np.linspace(*GRIPPER_RANGE, 5):
        poses = np.asarray(hand.link_poses([q]))
        for side, sign in (("right", 1.0), ("left", -1.0)):
            pad = poses[names.index(f"{side}_pad")]
            np.testing.assert_allclose(pad[:3, :3], np.eye(3), atol=2e-5)
            follower = poses[names.index(f"{side}_follower")][:3, 3]
            pivot = np.array([sign * GRIPPER_DRIVER_X, 0.0, 0.04])
            expected = pivot + GRIPPER_BAR * np.array([-sign * np.sin(q), 0.0, np.cos(q)])
            np.testing.assert_allclose(follower, expected, atol=1e-6)
    # Passive joints are no preshape DOFs: nothing is left for the grid to vary.
    side = path.with_suffix(".hand.json")
    assert main(["hand", "init", str(path), "--thumb", "left_pad", "--out", str(side),
                 "--no-picture", "--force"]) == 0  # fmt: skip
    assert preshape_grid_size(load_hand(path, sidecar=side)) == 1


def test_mjcf_passive_joints_follow_the_driver_by_the_closed_loop(tmp_path):
    read = read_mjcf(write_parallel_gripper(tmp_path, kind="mjcf"))
    joints = {j["name"]: j for j in read.description["joints"]}
    # The equality makes the right driver follow the left (as in Menagerie's 2F-85); the split
    # tendon over both proposes no second, contradicting coupling.
    assert joints["right_driver_joint"]["mimic"]["joint"] == "left_driver_joint"
    assert joints["left_driver_joint"]["mimic"] is None and not read.couplings
    for side in ("left", "right"):
        follower = joints[f"{side}_follower_joint"]["mimic"]
        spring = joints[f"{side}_spring_link_joint"]["mimic"]
        assert follower["joint"] == spring["joint"] == "left_driver_joint"
        # A parallelogram: the spring link turns with the driver, the follower back by as much.
        assert follower["multiplier"] == pytest.approx(-1.0, abs=1e-4)
        assert spring["multiplier"] == pytest.approx(1.0, abs=1e-4)
    assert any("connect equality" in n for n in read.notes)


def test_a_mimic_cycle_that_is_not_the_identity_is_refused(tmp_path):
    path = write_parallel_gripper(tmp_path)
    text = path.read_text()
    old = '<mimic joint="right_driver_joint" multiplier="1.0"'
    start = text.index('<joint name="left_driver_joint"')
    at = text.index(old, start)
    bad = tmp_path / "bad.urdf"
    bad.write_text(text[:at] + old.replace("1.0", "0.5") + text[at + len(old) :])
    with pytest.raises(ValueError, match="cycle"):  # the jaws' coupling would not be one DOF
        _core.load_hand(str(bad), kinematics_only=True)


def test_hand_init_then_plan_pinch(gripper, tmp_path, capsys):
    kind, path = gripper
    sidecar = tmp_path / "gripper.hand.json"
    code = main(["hand", "init", str(path), "--thumb", "left_pad", "--out", str(sidecar)])
    out = capsys.readouterr().out
    assert code == 0, out
    doc = json.loads(sidecar.read_text())
    # The thumb and the opposing jaw; the dangling spring links are no fingers.
    assert sorted(f["tip_link"] for f in doc["fingers"]) == ["left_pad", "right_pad"]
    assert list(doc["grasp_types"]) == ["pinch"]
    assert "clutch" not in doc
    # The thumb pad faces the other jaw (+x from the left pad, the pads stay upright).
    np.testing.assert_allclose(doc["thumb"]["contact_normal"], [1.0, 0.0, 0.0], atol=1e-3)
    assert main(["hand", "check", str(path), "--hand-sidecar", str(sidecar)]) == 0
    capsys.readouterr()
    mesh, task = handle_object(tmp_path)
    with pytest.warns(UserWarning, match="no painted thumb region|every vertex"):
        code = main(
            [
            "plan", "--hand", str(path), "--hand-sidecar", str(sidecar), "--object", str(mesh),
            "--task", str(task), "--grasp-type", "pinch", "--spacing", "0.02", "--pitches", "0",
            "--max-candidates", "150", "--seed", "0", "--top", "3", "--threads", "2",
            "--no-html", "--out", str(tmp_path / "plan"),
            ]
        )  # fmt: skip
    captured = capsys.readouterr()
    assert code == 0, captured.out + captured.err
    result = json.loads((tmp_path / "plan" / "plan.json").read_text())
    assert result["grasps"]
    for g in result["grasps"]:
        assert g["force_closure"] and g["epsilon"] > 0
        # A pinch: both pads and nothing else touch.
        assert set(g["contact_link_names"]) == {"left_pad", "right_pad"}
        # The thumb's pad stayed on its site while the jaws closed (the wrist followed).
        hand = load_hand(path, sidecar=sidecar)
        frame = np.asarray(hand.link_poses(g["dofs"], np.asarray(g["wrist"])))[
            list(hand.link_names).index("left_pad")
        ] @ np.asarray(hand.thumb_contact_frame)
        np.testing.assert_allclose(frame[:3, 3], g["thumb_site"], atol=1e-6)


def test_a_pinch_is_refused_for_a_hand_without_one(tmp_path):
    hand = load_hand("barrett")
    with pytest.raises(ValueError, match="grasp_type: expected one of the hand's grasp types"):
        from taskwrench.planning import PlanRequest, load_object, plan

        mesh, task = handle_object(Path(tmp_path))
        with pytest.warns(UserWarning, match="no painted thumb region|every vertex"):
            obj = load_object(mesh)
        plan(hand, obj, str(task), PlanRequest(grasp_type="pinch", max_candidates=5,
                                               progress=False))  # fmt: skip
