"""``taskwrench plan`` and ``taskwrench demo`` end to end on small grids."""

from __future__ import annotations

import json

from taskwrench.assets import asset_path
from taskwrench.cli import main
from taskwrench.planning import load_plan_json

PENCIL = str(asset_path("objects", "pencil.ply"))
TASK = str(asset_path("tasks", "pencil_writing_model.csv"))


def test_plan_end_to_end(tmp_path, capsys):
    out = tmp_path / "plan"
    code = main(
        [
            "plan",
            "--object",
            PENCIL,
            "--hand",
            "barrett",
            "--task",
            TASK,
            "--shift-to-com",
            "--spacing",
            "0.02",
            "--pitches",
            "0",
            "--max-candidates",
            "60",
            "--seed",
            "4",
            "--threads",
            "2",
            "--top",
            "2",
            "--out",
            str(out),
        ]
    )
    text = capsys.readouterr().out
    assert code == 0
    assert "rank" in text and "thumb site" in text and "k = 2.6 N" in text
    result = load_plan_json(out / "plan.json")
    assert result.seed == 4 and result.candidates == 60 and len(result.grasps) == 2
    for name in ("grasp_1.png", "grasp_2.png", "q_k.png", "grasp_1.html"):
        assert (out / name).stat().st_size > 1000, name
    assert (out / "grasp_1.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert "plotly" in (out / "grasp_1.html").read_text()[:5_000_000].lower()
    doc = json.loads((out / "plan.json").read_text())
    assert doc["grasps"][0]["position"] == 1


def test_plan_reports_bad_input_without_a_traceback(tmp_path, capsys):
    code = main(
        ["plan", "--object", PENCIL, "--hand", "barrett", "--task", TASK, "--out", str(tmp_path)]
    )  # torques about z = 0, not the COM
    err = capsys.readouterr().err
    assert code == 2
    assert err.startswith("taskwrench: error: task") and "--shift-to-com" in err
    code = main(
        [
            "plan",
            "--object",
            str(tmp_path / "none.ply"),
            "--hand",
            "barrett",
            "--task",
            TASK,
            "--out",
            str(tmp_path),
        ]
    )
    assert code == 2 and "none.ply" in capsys.readouterr().err
    code = main(
        [
            "plan",
            "--object",
            PENCIL,
            "--hand",
            "barrett",
            "--task",
            TASK,
            "--shift-to-com",
            "--k",
            "-1",
            "--out",
            str(tmp_path),
        ]
    )
    assert code == 2 and "k: expected" in capsys.readouterr().err


def test_demo_small(tmp_path, capsys):
    code = main(["demo", "--out", str(tmp_path), "--max-candidates", "120", "--top", "1"])
    text = capsys.readouterr().out
    assert code == 0
    assert "best by coverage" in text and "best by epsilon" in text
    for name in (
        "coverage_plan.json",
        "epsilon_plan.json",
        "q_k_compare.png",
        "coverage_grasp_1.png",
        "epsilon_grasp_1.png",
    ):
        assert (tmp_path / name).is_file(), name
    q = load_plan_json(tmp_path / "coverage_plan.json").best
    e = load_plan_json(tmp_path / "epsilon_plan.json").best
    assert q.q >= e.q and e.epsilon >= q.epsilon


def test_plan_refuses_its_output_before_searching(tmp_path, capsys):
    # An existing file as --out, and a folder that already holds files, are refused at once
    # (exit 2, one error line); --force writes into the folder.
    existing = tmp_path / "plan.json"
    existing.write_text("{}")
    base = ["plan", "--object", PENCIL, "--hand", "barrett", "--task", TASK, "--shift-to-com"]
    base += ["--top", "1"]
    base += ["--max-candidates", "40", "--threads", "1", "--no-html"]
    assert main([*base, "--out", str(existing)]) == 2
    err = capsys.readouterr().err
    assert "taskwrench: error: --out: expected a folder" in err and "Traceback" not in err
    assert existing.read_text() == "{}"  # untouched
    full = tmp_path / "full"
    full.mkdir()
    (full / "keep.txt").write_text("mine")
    assert main([*base, "--out", str(full)]) == 2
    assert "pass --force" in capsys.readouterr().err
    assert main([*base, "--out", str(full), "--force"]) in (0, 1)
    assert (full / "keep.txt").read_text() == "mine"
    # Atomic writes leave no temporary files behind.
    assert not [p.name for p in full.iterdir() if p.name.endswith(".tmp")]
