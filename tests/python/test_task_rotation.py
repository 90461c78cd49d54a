"""A task recorded on another instance of the object: ``--task-rotation`` re-expresses it in this
object's frame (checked against rotating the file's wrenches with numpy), the frame report, and
the pictures of such a plan (three views, a small HTML view, one-line warnings)."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from scipy.spatial.transform import Rotation
from test_own_hand import handle_object

from taskwrench.cli import main
from taskwrench.planning.plotting import decimate_mesh
from taskwrench.planning.result import PlanResult
from taskwrench.planning.task_frame import parse_rotation, rotate_task
from taskwrench.twc import TaskWrenchCluster, load_twc

# The other instance's long axis is x; this handle's is z: x -> z, z -> -x (90 deg about y).
QUAT = "0.7071067811865476,0,0.7071067811865476,0"
ROTVEC = f"0,{np.pi / 2!r},0"


def test_a_quaternion_and_a_rotation_vector_give_one_rotation():
    R = parse_rotation(QUAT)
    np.testing.assert_allclose(R, parse_rotation(ROTVEC), atol=1e-12)
    np.testing.assert_allclose(R @ [1, 0, 0], [0, 0, -1], atol=1e-12)
    np.testing.assert_allclose(parse_rotation([2, 0, 0, 0]), np.eye(3))  # normalised
    for bad, match in (("1,2", "4 numbers"), ("0,0,0,0", "non-zero"), ("a,b,c", "4 numbers")):
        with pytest.raises(ValueError, match=f"task_rotation: expected.*{match}|{match}"):
            parse_rotation(bad)


def test_rotate_task_turns_forces_and_torques_about_the_reference_point():
    rng = np.random.default_rng(0)
    w = rng.normal(size=(50, 6))
    c = np.array([0.01, -0.02, 0.03])
    task = TaskWrenchCluster(w, reference_point=tuple(c), task="t")
    R = Rotation.from_rotvec([0.3, -0.5, 0.9]).as_matrix()
    out = rotate_task(task, R)
    # About a point that does not move, force and torque both turn by R.
    np.testing.assert_allclose(out.wrenches[:, :3], w[:, :3] @ R.T, atol=1e-12)
    np.testing.assert_allclose(out.wrenches[:, 3:], w[:, 3:] @ R.T, atol=1e-12)
    np.testing.assert_allclose(out.reference_point, c, atol=1e-15)
    assert out.metadata.frame == task.metadata.frame
    assert out.metadata.history[-1]["step"] == "transform"


def _plan(args, out: Path) -> dict:
    with pytest.warns(UserWarning, match="no painted thumb region|every vertex"):
        code = main(
            [*args, "--hand", "barrett", "--spacing", "0.02", "--pitches", "0",
             "--max-candidates", "80", "--seed", "1", "--top", "2", "--threads", "2",
             "--out", str(out)]
        )  # fmt: skip
    assert code == 0
    return json.loads((out / "plan.json").read_text())


def test_plan_with_task_rotation_equals_planning_the_rotated_file(tmp_path, capsys):
    mesh, task_file = handle_object(tmp_path)
    # The task as recorded on the other instance: its main push along that instance's x.
    here = load_twc(task_file)
    R = parse_rotation(QUAT)
    recorded = TaskWrenchCluster(
        np.hstack([here.wrenches[:, :3] @ R, here.wrenches[:, 3:] @ R]),
        reference_point=(0, 0, 0),
        task="push",
    )
    other = tmp_path / "other.csv"
    recorded.save(other)
    turned = _plan(
        ["plan", "--object", str(mesh), "--task", str(other), "--task-rotation", QUAT],
        tmp_path / "turned",
    )
    out = capsys.readouterr().out
    assert "task re-expressed in the object's frame" in out
    assert "object principal axes (long to short): [+0.00, +0.00, +1.00]" in out.replace(
        "-0.00", "+0.00"
    )
    # The plan records the rotation (and reads it back), and a plan without one records None.
    np.testing.assert_allclose(turned["task_rotation"], R, atol=1e-15)
    back = PlanResult.from_dict(turned)
    np.testing.assert_allclose(back.task_rotation, R, atol=1e-15)
    direct = _plan(["plan", "--object", str(mesh), "--task", str(task_file)], tmp_path / "direct")
    assert direct["task_rotation"] is None
    assert [g["q"] for g in turned["grasps"]] == pytest.approx([g["q"] for g in direct["grasps"]])
    assert [g["thumb_vertex"] for g in turned["grasps"]] == [
        g["thumb_vertex"] for g in direct["grasps"]
    ]
    # Unturned, the same file says where the task's main direction lies against the object.
    capsys.readouterr()
    _plan(["plan", "--object", str(mesh), "--task", str(other)], tmp_path / "unturned")
    report = capsys.readouterr().out
    assert "task force directions (main first):   [+1.00" in report.replace("-1.00", "+1.00")
    # The pictures: a small HTML view beside its plotly.js, three-view PNGs.
    html = tmp_path / "turned" / "grasp_1.html"
    assert html.stat().st_size < 1_000_000
    assert (tmp_path / "turned" / "plotly.min.js").stat().st_size > 1_000_000
    assert 'src="plotly.min.js"' in html.read_text()


def test_decimated_display_mesh_keeps_the_shape():
    # A fine sphere: 40,000 triangles of a unit radius.
    n = 141
    th, ph = np.meshgrid(np.linspace(0, np.pi, n), np.linspace(0, 2 * np.pi, n), indexing="ij")
    v = np.column_stack([(np.sin(th) * np.cos(ph)).ravel(), (np.sin(th) * np.sin(ph)).ravel(),
                         np.cos(th).ravel()])  # fmt: skip
    idx = np.arange(n * n).reshape(n, n)
    a, b, c, d = idx[:-1, :-1], idx[1:, :-1], idx[1:, 1:], idx[:-1, 1:]
    t = np.vstack([np.column_stack([a.ravel(), b.ravel(), c.ravel()]),
                   np.column_stack([a.ravel(), c.ravel(), d.ravel()])])  # fmt: skip
    vv, tt = decimate_mesh(v, t, 3000)
    assert 500 < len(tt) <= 3000
    r = np.linalg.norm(vv[np.unique(tt)], axis=1)
    assert r.min() > 0.9 and r.max() <= 1.0 + 1e-12  # still the sphere, within a cell
    small_v, small_t = decimate_mesh(v[:10], t[:3], 3000)
    assert small_t is not None and len(small_t) == 3  # few enough: unchanged


def test_cli_warnings_are_one_line(tmp_path):
    mesh, task = handle_object(tmp_path)
    run = subprocess.run(
        [sys.executable, "-m", "taskwrench", "plan", "--object", str(mesh), "--task", str(task),
         "--hand", "barrett", "--spacing", "0.03", "--pitches", "0", "--max-candidates", "10",
         "--no-html", "--threads", "1", "--out",
         str(tmp_path / "p")],
        capture_output=True, text=True, check=False,
    )  # fmt: skip
    assert run.returncode in (0, 1), run.stderr
    warning = [line for line in run.stderr.splitlines() if "warning" in line.lower()]
    assert warning and all(line.startswith("taskwrench: warning: ") for line in warning)
    assert "warnings.warn" not in run.stderr and ".py:" not in run.stderr
