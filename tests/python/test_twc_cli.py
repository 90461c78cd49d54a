"""``taskwrench twc ...`` end to end on small files."""

from __future__ import annotations

import hashlib
import json

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from taskwrench.cli import main
from taskwrench.examples import pencil_writing_disturbances
from taskwrench.twc import TaskWrenchCluster, gravity_wrench, load_twc


@pytest.fixture
def cluster_file(tmp_path):
    path = tmp_path / "writing.csv"
    TaskWrenchCluster(pencil_writing_disturbances(300, seed=1), task="writing").save(path)
    return path


def _digest(path):
    return hashlib.sha256(path.read_bytes()).hexdigest()


def test_summary(cluster_file, capsys):
    assert main(["twc", "summary", str(cluster_file), "--f-max", "1.5"]) == 0
    out = capsys.readouterr().out
    assert "samples         300" in out and "k0 (eq. 10)     1.5 N" in out
    assert main(["twc", "summary", str(cluster_file), "--json", "--f-max", "100"]) == 0
    doc = json.loads(capsys.readouterr().out)
    w = load_twc(cluster_file).wrenches
    assert doc["k0"] == pytest.approx(np.linalg.norm(w[:, :3], axis=1).max())


def test_qq_writes_figures_and_tables(cluster_file, tmp_path, capsys):
    out = tmp_path / "figs"
    before = _digest(cluster_file)
    assert main(["twc", "qq", str(cluster_file), "--against", "uniform", "--out", str(out)]) == 0
    files = sorted(p.name for p in out.iterdir())
    assert files == [
        "writing_projections.png",
        "writing_qq_uniform.png",
        "writing_stats_uniform.csv",
        "writing_stats_uniform.json",
    ]
    assert (out / "writing_qq_uniform.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    rows = json.loads((out / "writing_stats_uniform.json").read_text())
    assert [r["component"] for r in rows] == ["fx", "fy", "fz", "tx", "ty", "tz"]
    other = tmp_path / "other.npz"
    TaskWrenchCluster(pencil_writing_disturbances(200, seed=2)).save(other)
    argv = ["twc", "qq", str(cluster_file), "--against", str(other), "--out", str(out)]
    assert main(argv) == 2  # the projections figure is there already
    assert main([*argv, "--force"]) == 0
    rows = json.loads((out / "writing_stats_vs_other.json").read_text())
    assert rows[-1]["component"] == "6-D" and rows[-1]["energy"] > 0
    assert _digest(cluster_file) == before
    capsys.readouterr()
    again = ["twc", "qq", str(cluster_file), "--against", "uniform", "--out", str(out)]
    assert main(again) == 2
    assert "writing_qq_uniform.png exists; pass --force" in capsys.readouterr().err
    assert main([*again, "--force"]) == 0
    capsys.readouterr()


def test_resample_is_seeded_and_recorded(cluster_file, tmp_path, capsys):
    a, b = tmp_path / "a.csv", tmp_path / "b.csv"
    for path in (a, b):
        assert (
            main(
                [
                    "twc",
                    "resample",
                    str(cluster_file),
                    "-n",
                    "120",
                    "--seed",
                    "5",
                    "--out",
                    str(path),
                ]
            )
            == 0
        )
    assert a.read_bytes() == b.read_bytes()
    twc = load_twc(a)
    assert len(twc) == 120 and twc.metadata.seed == 5 and twc.metadata.task == "writing"
    contacts = tmp_path / "pinch.json"
    from taskwrench.examples import pencil_pinch
    from taskwrench.io import save_contacts

    save_contacts(pencil_pinch(-0.06), contacts)
    assert (
        main(
            [
                "twc",
                "resample",
                str(cluster_file),
                "-n",
                "100",
                "--method",
                "subsample",
                "--out",
                str(tmp_path / "s.npz"),
                "--check-contacts",
                str(contacts),
            ]
        )
        == 0
    )
    out = capsys.readouterr().out
    assert f"  {contacts}: " in out and "plain random subsamples of 100" in out


def test_resample_prints_the_faithfulness_report_and_warns(cluster_file, tmp_path, capsys):
    out = tmp_path / "r.csv"
    argv = ["twc", "resample", str(cluster_file), "-n", "150", "--out", str(out)]
    assert main(argv) == 0
    captured = capsys.readouterr()
    assert "by stratified from 300" in captured.out
    assert captured.out.count("reference grasp ") == 6
    assert "(the noise level)" in captured.out and "warning" not in captured.err
    assert load_twc(out).metadata.history[-1]["step"] == "stratified_subsample"
    # Scott's kernel smears the cone: the report says so and what to do.
    argv = [*argv, "--force", "--bandwidth", "scott"]
    assert main(argv) == 0
    captured = capsys.readouterr()
    assert "by kde from 300" in captured.out
    assert captured.err.startswith("taskwrench: warning: the resample's Q-k gap")
    assert "--method stratified" in captured.err
    assert main([*argv[:-2], "--method", "subsample", "--bandwidth", "scott"]) == 2
    assert "--bandwidth: applies to --method kde" in capsys.readouterr().err
    # Above N there is no plain subsample to compare with: the two-sample KS level is used.
    assert main([*argv[:-2], "-n", "400"]) == 0
    assert "95% of the time" in capsys.readouterr().out


def test_convert_removes_gravity_of_a_rotating_tool(tmp_path, capsys):
    n = 60
    t = np.arange(n) * 0.01
    rot = Rotation.from_rotvec(np.linspace(0, 1, n)[:, None] * [1.0, 0.5, 0.0])
    weight = gravity_wrench(rot.as_matrix(), 0.2, (0, 0, 0), reference_point=(0, 0, 0))
    log = tmp_path / "log.csv"
    lines = ["t,fx,fy,fz,tx,ty,tz,qx,qy,qz,qw"]
    for i in range(n):
        vals = [t[i], *(weight[i, :3] * 1e3), *(weight[i, 3:] * 1e3), *rot[i].as_quat()]
        lines.append(",".join(repr(float(v)) for v in vals))
    log.write_text("\n".join(lines) + "\n")
    out = tmp_path / "twc.csv"
    assert (
        main(
            [
                "twc",
                "convert",
                str(log),
                "--out",
                str(out),
                "--force-unit",
                "mN",
                "--torque-unit",
                "N*mm",
                "--mass",
                "0.2",
                "--com",
                "0",
                "0",
                "0",
                "--gravity",
                "removed",
                "--task",
                "spin",
            ]
        )
        == 0
    )
    twc = load_twc(out)
    np.testing.assert_allclose(twc.wrenches, 0.0, atol=1e-12)
    assert twc.metadata.gravity == "removed" and twc.metadata.task == "spin"
    capsys.readouterr()


def test_cli_errors_are_one_line_and_leave_inputs_alone(tmp_path, cluster_file, capsys):
    bad = tmp_path / "bad.csv"
    bad.write_text("fx,fy,fz,tx,ty,tz\n1,2,3,4,5,6\n1,2,3,4,five,6\n")
    before = _digest(bad)
    assert main(["twc", "summary", str(bad)]) == 2
    err = capsys.readouterr().err
    assert err.startswith("taskwrench: error:") and "line 3: column ty" in err
    assert _digest(bad) == before
    assert main(["twc", "resample", str(cluster_file), "-n", "10", "--out", str(cluster_file)]) == 2
    assert "is the input" in capsys.readouterr().err
    assert (
        main(
            [
                "twc",
                "resample",
                str(cluster_file),
                "-n",
                "10",
                "--bandwidth",
                "wide",
                "--out",
                str(tmp_path / "x.csv"),
            ]
        )
        == 2
    )
    assert "--bandwidth" in capsys.readouterr().err
    log = tmp_path / "log.csv"
    log.write_text("t,fx,fy,fz,tx,ty,tz\n0,1,2,3,4,5,6\n")
    assert (
        main(
            [
                "twc",
                "convert",
                str(log),
                "--out",
                str(tmp_path / "o.csv"),
                "--sensor-rotation",
                "1",
                "0",
                "0",
                "0",
                "1",
                "0",
                "0",
                "0",
                "-1",
            ]
        )
        == 2
    )
    assert "sensor_rotation: expected a rotation" in capsys.readouterr().err
    assert (
        main(["twc", "convert", str(log), "--out", str(tmp_path / "o.csv"), "--force-unit", "MN"])
        == 2
    )
    assert "force_unit: expected one of N, mN, kN, lbf, kgf" in capsys.readouterr().err
