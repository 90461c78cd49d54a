"""One quaternion order, (w, x, y, z), through one helper (taskwrench._quaternion): round trips
with scipy's Rotation, the native shape parts, the F/T log reader (columns by name), and the
removed scalar-last CLI option."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from taskwrench import _core
from taskwrench._quaternion import as_wxyz, from_rotation, from_xyzw, to_rotation
from taskwrench.cli import main
from taskwrench.twc import load_twc
from taskwrench.twc.frames import as_rotation_matrices, transform_wrenches
from taskwrench.twc.ftlog import read_ft_log


def test_round_trip_with_scipy_rotation():
    rot = Rotation.random(50, random_state=3)
    wxyz = from_rotation(rot)
    assert wxyz.shape == (50, 4)
    # Scalar first: scipy's (x, y, z, w) with w moved to the front, value for value.
    np.testing.assert_array_equal(wxyz, rot.as_quat()[:, [3, 0, 1, 2]])
    back = to_rotation(wxyz)
    np.testing.assert_allclose(back.as_matrix(), rot.as_matrix(), rtol=0, atol=1e-15)
    single = from_rotation(rot[0])
    assert single.shape == (4,)
    np.testing.assert_allclose(to_rotation(single).as_matrix(), rot[0].as_matrix(), atol=1e-15)
    assert to_rotation(rot) is rot


def test_scalar_first_means_what_it_says():
    half = np.sqrt(0.5)
    quarter_turn_z = to_rotation([half, 0.0, 0.0, half]).as_matrix()
    np.testing.assert_allclose(quarter_turn_z @ [1.0, 0, 0], [0, 1.0, 0], atol=1e-15)
    np.testing.assert_array_equal(to_rotation([1.0, 0, 0, 0]).as_matrix(), np.eye(3))
    np.testing.assert_array_equal(from_xyzw([0.1, 0.2, 0.3, 0.9]), [0.9, 0.1, 0.2, 0.3])


def test_bad_quaternions_are_refused_by_name():
    with pytest.raises(ValueError, match=r"^q: expected a unit quaternion, \|q\| within 0.001"):
        as_wxyz([2.0, 0, 0, 0], "q")
    with pytest.raises(ValueError, match=r"^q: expected unit quaternions.*at row 1"):
        as_wxyz([[1.0, 0, 0, 0], [0, 0, 0, 0.5]], "q")
    with pytest.raises(ValueError, match=r"^q: expected shape \(4,\) or \(N, 4\) \(w, x, y, z\)"):
        as_wxyz([1.0, 0, 0], "q")
    with pytest.raises(ValueError, match=r"^q: expected finite quaternions"):
        as_wxyz([np.nan, 0, 0, 1], "q")
    with pytest.raises(ValueError, match=r"^q: expected one orientation"):
        as_wxyz(Rotation.random(2, random_state=0), "q", series=False)
    # Within the tolerance, a rounded quaternion is normalised.
    np.testing.assert_allclose(np.linalg.norm(as_wxyz([1.0005, 0, 0, 0])), 1.0, atol=1e-15)


def test_shape_part_takes_an_array_or_a_rotation():
    rot = Rotation.from_euler("xyz", [0.3, -0.2, 1.1])
    a = _core.ShapePart.box([0.01, 0.02, 0.03], [0, 0, 0], rot)
    b = _core.ShapePart.box([0.01, 0.02, 0.03], [0, 0, 0], from_rotation(rot))
    np.testing.assert_array_equal(a.orientation, b.orientation)
    np.testing.assert_array_equal(a.orientation, rot.as_quat()[[3, 0, 1, 2]])
    a.orientation = Rotation.identity()
    np.testing.assert_array_equal(a.orientation, [1.0, 0, 0, 0])
    with pytest.raises(ValueError, match=r"^orientation: expected a unit quaternion"):
        _core.ShapePart.cylinder(0.01, 0.02, [0, 0, 0], [0.0, 0.0, 0.0, 3.0])
    with pytest.raises(ValueError, match=r"^orientation: expected one orientation"):
        a.orientation = Rotation.random(3, random_state=1)


def _pose_log(path, rot):
    """A log with quaternion columns in a shuffled order (qw first), found by name."""
    q = rot.as_quat()  # scalar last, as loggers name the columns qx, qy, qz, qw
    lines = ["qw,t,fx,fy,fz,tx,ty,tz,qz,qx,qy"]
    for i in range(len(q)):
        x, y, z, w = q[i]
        lines.append(",".join(repr(float(v)) for v in [w, 0.01 * i, 1, 2, 3, 0, 0, 0, z, x, y]))
    path.write_text("\n".join(lines) + "\n")


def test_ft_log_gives_the_same_rotation_as_its_columns(tmp_path):
    rot = Rotation.random(20, random_state=9)
    path = tmp_path / "log.csv"
    _pose_log(path, rot)
    log = read_ft_log(path)
    assert log["orientation_convention"] == "quaternion"
    np.testing.assert_allclose(log["orientations"], rot.as_quat()[:, [3, 0, 1, 2]], atol=1e-15)
    # The rotation the file means: scipy's reading of its (qx, qy, qz, qw) columns.
    R = as_rotation_matrices(log["orientations"])
    np.testing.assert_allclose(R, rot.as_matrix(), rtol=0, atol=1e-15)


def _log(tmp_path):
    log = tmp_path / "log.csv"
    log.write_text("t,fx,fy,fz,tx,ty,tz\n0,1,2,3,4,5,6\n0.01,1,0,0,0,0,1\n")
    return log


def test_old_scalar_last_flag_is_an_error(tmp_path, capsys):
    log = _log(tmp_path)
    for args in (["--sensor-quat", "0", "0", "0", "1"], ["--sensor-quat"]):
        code = main(["twc", "convert", str(log), "--out", str(tmp_path / "o.csv"), *args])
        err = capsys.readouterr().err
        assert code == 2
        assert err.count("\n") == 1 and err.startswith("taskwrench: error: --sensor-quat: ")
        assert "--sensor-quat-wxyz W X Y Z" in err
        assert not (tmp_path / "o.csv").exists()


def test_sensor_quat_wxyz_is_the_rotation(tmp_path, capsys):
    log = _log(tmp_path)
    rot = Rotation.from_euler("zyx", [30, -20, 10], degrees=True)
    w, x, y, z = from_rotation(rot).tolist()
    a, b = tmp_path / "a.csv", tmp_path / "b.csv"
    assert main(["twc", "convert", str(log), "--out", str(a), "--sensor-quat-wxyz",
                 *map(repr, [w, x, y, z])]) == 0  # fmt: skip
    R = rot.as_matrix()
    assert main(["twc", "convert", str(log), "--out", str(b), "--sensor-rotation",
                 *map(repr, R.ravel().tolist())]) == 0  # fmt: skip
    capsys.readouterr()
    wa, wb = load_twc(a).wrenches, load_twc(b).wrenches
    np.testing.assert_allclose(wa, wb, atol=1e-12)
    raw = np.array([[1, 2, 3, 4, 5, 6], [1, 0, 0, 0, 0, 1]], dtype=float)
    np.testing.assert_allclose(wa, transform_wrenches(raw, R), atol=1e-12)
