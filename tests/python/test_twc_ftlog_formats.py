"""F/T logs as loggers write them: header spellings, units, interleaved pose rows, rates."""

from __future__ import annotations

import hashlib

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from taskwrench.cli import main
from taskwrench.twc import gravity_wrench, load_twc, read_ft_log
from taskwrench.twc.columns import detect_columns, parse_column_map

LBF = 4.4482216152605
INCH = 0.0254


def _sha(path):
    return hashlib.sha256(path.read_bytes()).hexdigest()


def _values(n, seed=0):
    return np.random.default_rng(seed).normal(size=(n, 6)).round(6)


SPELLINGS = [
    ["fx", "fy", "fz", "tx", "ty", "tz"],
    ["Fx", "Fy", "Fz", "Tx", "Ty", "Tz"],
    ["force_x", "force_y", "force_z", "torque_x", "torque_y", "torque_z"],
    ["Force X", "Force Y", "Force Z", "Torque X", "Torque Y", "Torque Z"],
    ["force.x", "force.y", "force.z", "torque.x", "torque.y", "torque.z"],
    ["wrench.force.x", "wrench.force.y", "wrench.force.z"]
    + ["wrench.torque.x", "wrench.torque.y", "wrench.torque.z"],
    [f"/ft/wrench/{k}/{a}" for k in ("force", "torque") for a in "xyz"],
    [f"field.wrench.{k}.{a}" for k in ("force", "torque") for a in "xyz"],
    ["FX", "FY", "FZ", "MX", "MY", "MZ"],
    ["F_x", "F_y", "F_z", "M_x", "M_y", "M_z"],
    ["Fx_N", "Fy_N", "Fz_N", "Tx_Nm", "Ty_Nm", "Tz_Nm"],
    ["Force X", "Force Y", "Force Z", "Moment X", "Moment Y", "Moment Z"],
]


@pytest.mark.parametrize("names", SPELLINGS, ids=lambda n: n[0])
def test_header_spellings_in_any_order(tmp_path, names):
    order = [3, 0, 5, 1, 4, 2]  # shuffled, with unrelated columns around
    header = ["sample"] + [names[j] for j in order] + ["note"]
    w = _values(20)
    lines = [",".join(header)]
    for i, row in enumerate(w):
        lines.append(",".join([str(i)] + [repr(float(row[j])) for j in order] + ["x"]))
    path = tmp_path / "log.csv"
    path.write_text("\n".join(lines) + "\n")
    log = read_ft_log(path)
    np.testing.assert_array_equal(log["wrenches"], w)
    assert log["timestamps"] is None
    assert log["columns"].ignored == ["sample", "note"]
    assert log["columns"].describe()[0] == f"fx    <- {names[0]!r}"


@pytest.mark.parametrize(
    "force, torque, f_factor, t_factor",
    [
        ("N", "Nm", 1.0, 1.0),
        ("N", "N*m", 1.0, 1.0),
        ("N", "N·m", 1.0, 1.0),
        ("mN", "N*mm", 1e-3, 1e-3),
        ("lbf", "lbf-in", LBF, LBF * INCH),
    ],
)
def test_units_in_headers_set_the_units(tmp_path, capsys, force, torque, f_factor, t_factor):
    w = _values(10, seed=1)
    header = [f"Force {a} ({force})" for a in "XYZ"] + [f"Torque {a} [{torque}]" for a in "XYZ"]
    path = tmp_path / "log.csv"
    path.write_text(
        ",".join(header) + "\n" + "\n".join(",".join(repr(float(v)) for v in r) for r in w) + "\n"
    )
    out = tmp_path / "o.npz"
    assert main(["twc", "convert", str(path), "--out", str(out)]) == 0
    text = capsys.readouterr().out
    assert "force: header" in text and "torque: header" in text
    np.testing.assert_allclose(load_twc(out).wrenches[:, :3], w[:, :3] * f_factor, rtol=1e-15)
    np.testing.assert_allclose(load_twc(out).wrenches[:, 3:], w[:, 3:] * t_factor, rtol=1e-15)
    # An option overrides the header.
    assert (
        main(["twc", "convert", str(path), "--out", str(out), "--force", "--force-unit", "N"]) == 0
    )
    np.testing.assert_allclose(load_twc(out).wrenches[:, :3], w[:, :3], rtol=1e-15)
    capsys.readouterr()


def _fork_log(path, quaternion=False):
    """An instrumented-fork log: epoch time, wrench rows and pose rows interleaved.

    A 0.1 kg tip (COM 5 cm out along the sensor z) turns in the air, no contact, plus a bias.
    Pose rows come at 50 Hz, wrench rows at 100 Hz; every other wrench row shares a pose row's
    time, the others fall 7 ms after one (the nearest).
    """
    n = 200
    t0 = 1_700_000_000.0
    tw = t0 + np.arange(n) * 0.01
    rpy = np.column_stack([np.linspace(0, 0.6, n), np.linspace(0, -0.4, n), np.linspace(0, 1, n)])
    rpy[:50] = 0.0  # at rest for the first 0.5 s
    pose_at = [i - (i % 2) for i in range(n)]  # wrench row i takes the pose of row i - i % 2
    rot = Rotation.from_euler("xyz", rpy[pose_at])
    weight = gravity_wrench(rot.as_matrix(), 0.1, (0, 0, 0.05), reference_point=(0, 0, 0))
    bias = np.array([0.2, -0.1, 0.3, 0.01, -0.02, 0.005])
    header = (
        ["Time (sec)"]
        + [f"Force {a} (N)" for a in "XYZ"]
        + [f"Torque {a} (Nm)" for a in "XYZ"]
        + [f"Forktip Pose {a} (m)" for a in "XYZ"]
        + (
            [f"Forktip Pose Q{a}" for a in "XYZW"]
            if quaternion
            else [f"Forktip Pose {a} (rad)" for a in ("Roll", "Pitch", "Yaw")]
        )
    )
    lines = [",".join(header)]
    empty_pose = [""] * (7 if quaternion else 6)
    for i in range(n):
        if i % 2 == 0:
            o = Rotation.from_euler("xyz", rpy[i])
            ang = o.as_quat() if quaternion else rpy[i]
            cells = (
                [repr(float(tw[i]))]
                + [""] * 6
                + ["0.1", "0.2", "0.3"]
                + [repr(float(v)) for v in ang]
            )
            lines.append(",".join(cells))
        t = tw[i] - (0.003 if i % 2 else 0.0)
        lines.append(
            ",".join([repr(float(t))] + [repr(float(v)) for v in weight[i] + bias] + empty_pose)
        )
    path.write_text("\n".join(lines) + "\n")
    return weight, bias, n


@pytest.mark.parametrize("quaternion", [False, True], ids=["rpy", "quaternion"])
def test_fork_log_with_interleaved_pose_rows_converts_in_one_command(tmp_path, capsys, quaternion):
    path = tmp_path / "fork.csv"
    weight, bias, n = _fork_log(path, quaternion)
    before = _sha(path)
    out = tmp_path / "fork_twc.csv"
    argv = [
        "twc",
        "convert",
        str(path),
        "--out",
        str(out),
        "--mass",
        "0.1",
        "--com",
        "0",
        "0",
        "0.05",
    ]
    assert main([*argv, "--gravity", "removed", "--bias-first", "0.5"]) == 0
    text = capsys.readouterr().out
    assert "fx    <- 'Force X (N)'" in text and "t     <- 'Time (sec)'" in text
    assert f"skipped {n // 2} rows without wrench cells ({n // 2} of them pose rows)" in text
    assert ("quaternion" if quaternion else "rpy") + f", {n} of {n} wrench rows" in text
    twc = load_twc(out)
    assert len(twc) == n and twc.metadata.gravity == "removed"
    record = twc.metadata.extra["log"]
    assert record["columns"]["fx"] == "Force X (N)" and record["pose_rows"] == n // 2
    assert record["time"] == "column 'Time (sec)' (s)"
    # The weight model at the joined poses removes the weight exactly; the tare removes the bias.
    np.testing.assert_allclose(twc.wrenches, 0.0, atol=1e-9)
    assert twc.timestamps[0] == 1_700_000_000.0
    assert twc.metadata.sample_rate == pytest.approx(100.0, rel=0.5)
    assert _sha(path) == before
    # Kept gravity, tared on the first 0.5 s (the tool at rest): the weight change remains.
    out2 = tmp_path / "kept.csv"
    assert main(["twc", "convert", str(path), "--out", str(out2), "--bias-first", "0.5"]) == 0
    kept = load_twc(out2)
    np.testing.assert_allclose(kept.wrenches, weight - weight[:50].mean(axis=0), atol=1e-9)
    assert kept.metadata.gravity == "tared"
    step = kept.metadata.history[-1]
    assert step["bias_window"] == {"first_seconds": 0.5, "samples": 50}
    capsys.readouterr()


def test_pose_join_tolerance_names_the_row(tmp_path, capsys):
    path = tmp_path / "fork.csv"
    _fork_log(path)
    argv = ["twc", "convert", str(path), "--out", str(tmp_path / "o.csv"), "--mass", "0.1"]
    argv += ["--com", "0", "0", "0.05", "--pose-tolerance", "0.001"]
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.startswith("taskwrench: error: --pose-tolerance: ") and "line 4:" in err
    assert "no pose row within 0.001 s (--pose-tolerance)" in err
    log = read_ft_log(path, pose_tolerance=0.001)
    assert np.isnan(log["orientations"][1]).all() and np.isfinite(log["orientations"][0]).all()


def test_sample_log_without_time_takes_a_rate(tmp_path, capsys):
    n = 300
    w = _values(n, seed=2)
    w[:100] = [1.0, 2.0, 3.0, 0.1, 0.2, 0.3]  # not tared: a constant offset at rest
    path = tmp_path / "tool.csv"
    path.write_text(
        "sample,Fx,Fy,Fz,Tx,Ty,Tz\n"
        + "\n".join(f"{i}," + ",".join(repr(float(v)) for v in r) for i, r in enumerate(w))
        + "\n"
    )
    out = tmp_path / "tool_twc.npz"
    assert main(["twc", "convert", str(path), "--out", str(out), "--bias-first", "1"]) == 2
    err = capsys.readouterr().err
    assert "--bias-first" in err and "no time column" in err and "--rate" in err
    assert (
        main(["twc", "convert", str(path), "--out", str(out), "--rate", "100", "--bias-first", "1"])
        == 0
    )
    text = capsys.readouterr().out
    assert "time: --rate 100 Hz" in text and "ignored: 'sample'" in text
    twc = load_twc(out)
    np.testing.assert_array_equal(twc.timestamps, np.arange(n) / 100.0)
    assert twc.metadata.sample_rate == pytest.approx(100.0)
    np.testing.assert_allclose(twc.wrenches[:100], 0.0, atol=1e-15)
    np.testing.assert_allclose(twc.wrenches, w - w[0], atol=1e-12)


def test_rostopic_csv_uses_header_stamps_in_nanoseconds(tmp_path):
    header = "%time,field.header.seq,field.header.stamp,field.header.frame_id," + ",".join(
        f"field.wrench.{k}.{a}" for k in ("force", "torque") for a in "xyz"
    )
    stamps = [1_700_000_000_123_456_789 + i * 10_000_000 for i in range(5)]
    w = _values(5, seed=3)
    rows = [
        f"{s + 999},{i},{s},ft_sensor," + ",".join(repr(float(v)) for v in w[i])
        for i, s in enumerate(stamps)
    ]
    path = tmp_path / "echo.csv"
    path.write_text(header + "\n" + "\n".join(rows) + "\n")
    log = read_ft_log(path)
    assert log["columns"].header[log["columns"].index["t"]] == "field.header.stamp"
    np.testing.assert_array_equal(log["wrenches"], w)
    expected = [s // 10**9 + (s % 10**9) * 1e-9 for s in stamps]
    np.testing.assert_array_equal(log["timestamps"], expected)
    # The same stamps under a plain name with the unit as its last word.
    path.write_text(
        header.replace("field.header.stamp", "time_ns").replace("%time", "rx")
        + "\n"
        + "\n".join(rows)
        + "\n"
    )
    log = read_ft_log(path)
    np.testing.assert_array_equal(log["timestamps"], expected)


def test_columns_map_anything_else(tmp_path):
    w = _values(6, seed=4)
    path = tmp_path / "odd.csv"
    path.write_text(
        "when,a,b,c,d,e,f\n"
        + "\n".join(f"{i * 0.5}," + ",".join(repr(float(v)) for v in r) for i, r in enumerate(w))
        + "\n"
    )
    with pytest.raises(ValueError, match=r"odd.csv line 1: no column for fx, fy, fz, tx, ty, tz"):
        read_ft_log(path)
    log = read_ft_log(path, "fx=a,fy=b,fz=c,tx=d,ty=e,tz=7,t=when")
    np.testing.assert_array_equal(log["wrenches"], w)
    np.testing.assert_array_equal(log["timestamps"], np.arange(6) * 0.5)
    assert log["columns"].describe()[-1] == "tz    <- 'f' [mapped]"
    for spec, match in [
        ("fx=a,fy=a", "column 'a' mapped twice"),
        ("fx=zz", r"--columns fx=zz: no such column; the header has 'when'"),
        ("fq=a", "unknown role 'fq'"),
        ("fx=a,fx=b", "role fx given twice"),
        ("fx", "expected ROLE=COLUMN"),
    ]:
        with pytest.raises(ValueError, match=match):
            read_ft_log(path, spec)


def test_bad_logs_name_the_line_or_field(tmp_path, capsys):
    good = "t,fx,fy,fz,tx,ty,tz\n0,1,2,3,4,5,6\n"
    cases = [
        (
            "t,Fx (kip),fy,fz,tx,ty,tz\n0,1,2,3,4,5,6\n",
            {},
            r"line 1: column 'Fx \(kip\)': unknown force unit 'kip'.* --force-unit",
        ),
        ("t,fx (N),fy (mN),fz,tx,ty,tz\n0,1,2,3,4,5,6\n", {}, "force columns disagree"),
        (
            "t,fx,fy,fz,tx,ty,tz\n0,1,2,3,4,5,6\n0.1,1,,3,4,5,6\n",
            {},
            "line 3: wrench cells fy are empty",
        ),
        (
            "t,fx,fy,fz,tx,ty,tz\n0,1,2,3,4,5,6\n0.2,1,2,3,4,5,6\n0.1,1,2,3,4,5,6\n",
            {},
            r"line 4: time 0.1 s is before .* --allow-unsorted",
        ),
        (good, {"rate": 100.0}, "has a time column"),
        ("t (fortnights),fx,fy,fz,tx,ty,tz\n0,1,2,3,4,5,6\n", {}, "unknown time unit 'fortnights'"),
        (
            "fx,fy,fz,tx,ty,tz,qw,qx,qy,qz\n,,,,,,1,0,0,0\n1,2,3,4,5,6,,,,\n",
            {},
            "line 2: a pose row, but the log has no time column",
        ),
        ("fx,force_x,fy,fz,tx,ty,tz\n1,1,2,3,4,5,6\n", {}, "'fx', 'force_x' all look like fx"),
        ("t,fx,fy,fz,tx,ty,tz\n,,,,,,\n", {}, "no wrench rows"),
        (
            "t,fx,fy,fz,tx,ty,tz,qx,qy,qz,qw\n0,1,2,3,4,5,6,0,0,0,2\n",
            {},
            "line 2: expected a unit quaternion",
        ),
        (
            "t,fx,fy,fz,tx,ty,tz,roll,pitch,yaw,qx,qy,qz,qw\n0,1,2,3,4,5,6,0,0,0,0,0,0,1\n",
            {},
            "both quaternion and roll-pitch-yaw",
        ),
        (
            "t,Fx (counts),fy,fz,tx,ty,tz\n0,1,2,3,4,5,6\n",
            {},
            r"'counts' is raw sensor output, not a unit: convert it with --calibration",
        ),
    ]
    for i, (text, kwargs, match) in enumerate(cases):
        path = tmp_path / f"bad{i}.csv"
        path.write_text(text)
        before = _sha(path)
        with pytest.raises(ValueError, match=match) as info:
            read_ft_log(path, **kwargs)
        assert path.name in str(info.value)
        assert _sha(path) == before
    # Sorting on request.
    path = tmp_path / "bad3.csv"
    log = read_ft_log(path, allow_unsorted=True)
    np.testing.assert_array_equal(log["timestamps"], [0.0, 0.1, 0.2])
    # The CLI: one line, exit 2.
    assert (
        main(["twc", "convert", str(tmp_path / "bad0.csv"), "--out", str(tmp_path / "o.csv")]) == 2
    )
    err = capsys.readouterr().err
    assert err.startswith("taskwrench: error:") and err.count("\n") == 1
    # A bag-only option on a CSV log.
    assert (
        main(
            [
                "twc",
                "convert",
                str(tmp_path / "bad4.csv"),
                "--out",
                str(tmp_path / "o.csv"),
                "--topic",
                "/ft",
            ]
        )
        == 2
    )
    assert "--topic: applies to ROS bags" in capsys.readouterr().err


def test_detect_columns_prefers_explicit_and_reports_positions():
    cmap = detect_columns(
        ["Time (s)", "fx", "fy", "fz", "tx", "ty", "tz", "pose x", "pose y", "pose z"],
        parse_column_map({"t": "1"}),
    )
    assert cmap.index["t"] == 0 and cmap.explicit == {"t"}
    assert [cmap.index[r] for r in ("px", "py", "pz")] == [7, 8, 9]
