"""Task generators, the pose-file loader, the bundled TWCs and the record CLI."""

from __future__ import annotations

import numpy as np
import pytest

from taskwrench import demos
from taskwrench.assets import asset_path
from taskwrench.cli import main
from taskwrench.twc import compare_to_model, load_twc


# ------------------------------------------------------------------ pose CSV
def write(path, text):
    path.write_text(text)
    return path


def test_pose_csv_round_trip(tmp_path):
    traj = demos.generate("mouse_sliding", demos=1, seed=1)[0]
    back = demos.load_pose_csv(traj.save_csv(tmp_path / "p.csv"))
    assert np.array_equal(back.times, traj.times)
    np.testing.assert_allclose(back.orientations, traj.orientations, atol=1e-15)


def test_pose_csv_missing_column(tmp_path):
    p = write(tmp_path / "p.csv", "t,x,y,z,qw,qx,qy\n0,0,0,0,1,0,0\n1,0,0,0,1,0,0\n")
    with pytest.raises(ValueError, match="qz"):
        demos.load_pose_csv(p)


def test_pose_csv_non_unit_quaternion(tmp_path):
    p = write(tmp_path / "p.csv", "t,x,y,z,qw,qx,qy,qz\n0,0,0,0,1,0,0,0\n1,0,0,0,1,0.2,0,0\n")
    with pytest.raises(ValueError, match=r"orientations: expected unit quaternions.*row 1"):
        demos.load_pose_csv(p)


def test_pose_csv_time_backwards(tmp_path):
    p = write(
        tmp_path / "p.csv",
        "t,x,y,z,qw,qx,qy,qz\n0,0,0,0,1,0,0,0\n0.2,0,0,0,1,0,0,0\n0.1,0,0,0,1,0,0,0\n",
    )
    with pytest.raises(ValueError, match=r"times: expected strictly increasing.*t\[2\]"):
        demos.load_pose_csv(p)


def test_recorded_pose_file_drives_the_recorder(tmp_path):
    # A user's pose log: the pencil pressed 2 mm into the paper, held upright, for 0.5 s.
    task = demos.TASKS["pencil_writing"]
    tool = demos.load_tool("pencil")
    tip = -0.0875
    lines = ["t,x,y,z,qw,qx,qy,qz"] + [
        f"{t:.2f},0,0,{-tip - 0.002},1,0,0,0" for t in np.linspace(0, 0.5, 6)
    ]
    traj = demos.load_pose_csv(write(tmp_path / "log.csv", "\n".join(lines) + "\n"))
    rec = demos.record_trajectory(tool, task.environment(tool), traj, task.coupling(tool))
    # Hooke: the tip stops on the paper 0.2 mm early (the hull's collision margin), so the spring
    # is stretched by 2.2 mm; the weight adds m g.
    fz = rec.contact[-10:, 2]
    weight = tool.mass_properties.mass * 9.80665
    expected = task.stiffness * (0.002 + 2e-4) + weight
    np.testing.assert_allclose(fz, expected, rtol=1e-2)


# ------------------------------------------------------------------ tasks
def test_unknown_task_lists_the_known_ones():
    with pytest.raises(ValueError, match="pencil_writing.*bulb_screwing"):
        demos.record("juggling", demos=1, progress=False)


def test_every_task_generates_valid_trajectories():
    for name in demos.TASKS:
        trajs = demos.generate(name, demos=2, seed=0)
        assert len(trajs) == 2
        assert trajs[0].duration > 1.0
        # Demonstrations differ (human variability) but repeat for the same seed.
        assert not np.array_equal(trajs[0].positions[:50], trajs[1].positions[:50])
        again = demos.generate(name, demos=1, seed=0)[0]
        assert np.array_equal(again.positions, trajs[0].positions)


# ------------------------------------------------------------------ bundled clusters
# max |f| the paper reports (FACTS.md); ours must be of that order (within a factor 2).
PAPER = {
    "pencil_writing": 2.6,
    "knife_cutting": 8.04,
    "butter_spreading": 3.25,
    "hammer_striking": 20.0,
    "mouse_sliding": 3.4,
    "plug_insertion": 6.2,
    "bulb_screwing": 4.6,
    "screwdriver_driving": None,
}


@pytest.mark.parametrize("name", list(PAPER))
def test_bundled_twc_loads_with_expected_scale(name):
    twc = load_twc(asset_path("tasks", f"{name}.csv"))
    m = twc.metadata
    assert (m.task, m.frame, m.source, m.sample_rate) == (name, "object", demos.SOURCE, 100.0)
    assert len(m.demonstrations) == 5 and m.seed == 0
    f = np.linalg.norm(twc.forces, axis=1).max()
    if PAPER[name] is not None:
        assert PAPER[name] / 2 < f < PAPER[name] * 2
    assert asset_path("tasks", f"{name}.csv").stat().st_size < 1_000_000


@pytest.mark.parametrize(
    "name", ["pencil_writing", "knife_cutting", "hammer_striking", "mouse_sliding"]
)
def test_bundled_twc_is_neither_uniform_nor_normal(name):
    twc = load_twc(asset_path("tasks", f"{name}.csv"))
    for model in ("uniform", "normal"):
        rows = compare_to_model(twc, model, as_frame=False)
        assert min(r["ks_pvalue"] for r in rows) < 1e-4, model  # rejected at the 0.01 % level


def test_cutting_presses_along_z_and_drags_along_x():
    # The environment pushes the edge up (+z) and drags the blade back against the stroke.
    twc = load_twc(asset_path("tasks", "knife_cutting.csv"))
    f = twc.forces
    strong = np.linalg.norm(f, axis=1) > 3.0
    assert np.all(f[strong, 2] > 0)
    assert np.mean(f[strong, 0] < 0) > 0.6


# ------------------------------------------------------------------ CLI
def test_cli_record_writes_a_cluster(tmp_path, capsys):
    out = tmp_path / "mouse.csv"
    assert (
        main(
            [
                "record",
                "mouse_sliding",
                "--demos",
                "1",
                "--seed",
                "2",
                "--out",
                str(out),
                "--no-progress",
            ]
        )
        == 0
    )
    twc = load_twc(out)
    assert twc.metadata.seed == 2 and twc.metadata.task == "mouse_sliding"
    assert "max |f|" in capsys.readouterr().out


def test_cli_record_unknown_task(tmp_path, capsys):
    assert main(["record", "juggling", "--out", str(tmp_path / "x.csv")]) == 2
    err = capsys.readouterr().err
    assert "juggling" in err and "pencil_writing" in err
