"""Sweeps on Dask (taskwrench.sweep, `taskwrench sweep`): equal results on 1 and 2 worker
processes, resume, a worker SIGKILLed mid-unit, a failing unit, Ctrl-C, and bad input.

Small units (a few dozen candidates, a few hundred disturbances) keep the module short; one
two-worker LocalCluster is shared by the tests that can use it (a cluster takes seconds to start
on a loaded machine).
"""

from __future__ import annotations

import json
import logging
import math
import os
import re
import shutil
import signal
import socket
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import pytest
from conftest import require

require("distributed")
require("pyarrow")

import pyarrow.parquet as pq  # noqa: E402
from distributed import Client, LocalCluster  # noqa: E402

from taskwrench import load_twc  # noqa: E402
from taskwrench.assets import asset_path  # noqa: E402
from taskwrench.cli import main  # noqa: E402
from taskwrench.planning import PlanRequest, load_hand, load_object, load_plan_json, plan  # noqa: E402
from taskwrench.sweep import TIMING_COLUMNS, load_spec, run  # noqa: E402

PLAN = {"site_spacing": 0.02, "max_candidates": 30, "top": 3}
ROOT = Path(__file__).resolve().parents[2]


def _spawned_children() -> set[int]:
    """This process's children that multiprocessing spawned (Dask's worker processes are)."""
    import psutil

    found = set()
    for child in psutil.Process().children(recursive=True):
        try:
            if any("spawn_main" in part for part in child.cmdline()):
                found.add(child.pid)
        except psutil.Error:
            continue
    return found


def _small_task(src: str, dst: Path, step: int) -> Path:
    """Every ``step``-th sample of a bundled recording (all its demonstrations, in order)."""
    load_twc(asset_path("tasks", f"{src}.csv")).subset(slice(None, None, step)).save(dst)
    return dst


@pytest.fixture(scope="module")
def inputs(tmp_path_factory):
    """Two small pairs: the pencil writing and the mouse sliding, a few hundred samples each."""
    d = tmp_path_factory.mktemp("inputs")
    pencil = _small_task("pencil_writing", d / "writing.csv", 8)
    mouse = _small_task("mouse_sliding", d / "sliding.csv", 12)
    broken = d / "broken.ply"
    broken.write_text("ply\nformat ascii 1.0\nelement vertex 3\nend_header\n0 0\n")
    return {
        "pencil": str(asset_path("objects", "pencil.ply")),
        "mouse": str(asset_path("objects", "mouse.ply")),
        "writing": str(pencil),
        "sliding": str(mouse),
        "broken": str(broken),
        "dir": d,
    }


def _spec(inputs, pairs=(("pencil", "writing"), ("mouse", "sliding")), **extra):
    doc = {
        "name": "test",
        "hands": ["barrett", "shadow"],
        "objectives": ["coverage", "epsilon"],
        "seeds": [0],
        "plan": dict(PLAN),
        "pairs": [{"object": inputs[o], "task": inputs[t], "shift_to_com": True} for o, t in pairs],
    }
    doc.update(extra)
    return doc


@pytest.fixture(scope="module")
def client():
    cluster = LocalCluster(
        n_workers=2,
        threads_per_worker=1,
        processes=True,
        dashboard_address=":0",  # any free port: a fixed one may be taken (and warns)
        silence_logs=logging.CRITICAL,
    )
    c = Client(cluster, set_as_default=False)
    yield c
    c.close()
    cluster.close()


@pytest.fixture(scope="module")
def reference(inputs, client, tmp_path_factory):
    """The 8-unit sweep on the shared 2-worker cluster."""
    out = tmp_path_factory.mktemp("two_workers")
    frame = run(_spec(inputs), out, client=client, echo=None)
    return out, frame


def _results(frame):
    """The columns two runs must agree on, ordered by unit."""
    return frame.drop(columns=list(TIMING_COLUMNS)).sort_values("index").reset_index(drop=True)


def test_spec_expands_to_units_with_stable_content_ids(inputs, tmp_path):
    spec = load_spec(_spec(inputs))
    assert len(spec.units) == 8
    assert [u.index for u in spec.units] == list(range(8))
    assert len({u.uid for u in spec.units}) == 8
    # The last axis varies fastest: pair, hand, objective.
    assert [(u.pair, u.hand, u.objective) for u in spec.units[:3]] == [
        (0, "barrett", "coverage"),
        (0, "barrett", "epsilon"),
        (0, "shadow", "coverage"),
    ]
    assert [u.uid for u in load_spec(_spec(inputs)).units] == [u.uid for u in spec.units]

    # The same file contents elsewhere: the same ids (a moved project resumes).
    moved = tmp_path / "moved"
    moved.mkdir()
    for name in ("writing.csv", "writing.csv.json", "sliding.csv", "sliding.csv.json"):
        shutil.copy(inputs["dir"] / name, moved / name)
    again = dict(inputs, writing=str(moved / "writing.csv"), sliding=str(moved / "sliding.csv"))
    assert [u.uid for u in load_spec(_spec(again)).units] == [u.uid for u in spec.units]

    # One changed disturbance in the writing task: new ids for its 4 units only.
    lines = (moved / "writing.csv").read_text().splitlines()
    lines[1] = lines[1].replace(lines[1].split(",")[1], "0.125", 1)
    (moved / "writing.csv").write_text("\n".join(lines) + "\n")
    changed = load_spec(_spec(again)).units
    assert [a.uid != b.uid for a, b in zip(changed, spec.units)] == [True] * 4 + [False] * 4

    # A changed [plan] value changes every id; the thread count (how, not what) changes none.
    bigger = load_spec(_spec(inputs, plan=dict(PLAN, top=4))).units
    assert all(a.uid != b.uid for a, b in zip(bigger, spec.units))
    threads = load_spec(_spec(inputs, plan=dict(PLAN, threads=2))).units
    assert [u.uid for u in threads] == [u.uid for u in spec.units]
    assert spec.sweep_id != load_spec(_spec(inputs, seeds=[0, 1])).sweep_id


def test_spec_file_paths_are_relative_to_it(inputs, tmp_path):
    spec = tmp_path / "s.toml"
    shutil.copy(inputs["writing"], tmp_path / "w.csv")
    shutil.copy(inputs["writing"] + ".json", tmp_path / "w.csv.json")
    spec.write_text(
        'hands = ["barrett"]\nobjectives = ["coverage"]\nseeds = [3, 4]\nfrictions = [0.5]\n'
        "fingertip_forces = [10.0, 20.0]\n"
        f"[plan]\nmax_candidates = 10\n[[pairs]]\nobject = {json.dumps(inputs['pencil'])}\n"
        'task = "w.csv"\n'
    )
    units = load_spec(spec).units
    assert [(u.seed, u.friction, u.f_max) for u in units] == [
        (3, 0.5, 10.0),
        (3, 0.5, 20.0),
        (4, 0.5, 10.0),
        (4, 0.5, 20.0),
    ]
    assert units[0].task == str(tmp_path / "w.csv")
    assert units[0].regions == str(asset_path("objects", "pencil.regions.json"))


def test_bundled_spec_covers_the_eight_tasks():
    spec = load_spec(ROOT / "assets" / "sweeps" / "bundled.toml")
    assert len(spec.units) == 8 * 2 * 2
    tasks = sorted({Path(u.task).stem for u in spec.units})
    assert tasks == sorted(
        [
            "pencil_writing",
            "knife_cutting",
            "butter_spreading",
            "hammer_striking",
            "screwdriver_driving",
            "mouse_sliding",
            "plug_insertion",
            "bulb_screwing",
        ]
    )
    for u in spec.units:
        # Each task's recording names the tool its object must be.
        meta = json.loads(Path(u.task + ".json").read_text())
        assert Path(u.object).stem == meta["object"]


@pytest.mark.parametrize(
    ("change", "needle"),
    [
        ({"colour": "red"}, "colour: unknown key"),
        ({"plan": {"max_candidate": 3}}, "plan.max_candidate: unknown PlanRequest field"),
        ({"plan": {"objective": "epsilon"}}, "plan.objective: set by the sweep's 'objectives'"),
        ({"plan": {"top": -1}}, "plan: top"),
        ({"hands": []}, "hands: expected at least one"),
        ({"seeds": []}, "seeds: expected at least one"),
        ({"hands": ["nohand"]}, "hands[0]: expected a bundled hand"),
        ({"objectives": ["speed"]}, "objectives[0]: expected one of"),
        ({"seeds": [-1]}, "seeds[0]: expected an integer >= 0"),
        ({"frictions": [0.0]}, "frictions[0]: expected a number > 0"),
        ({"pairs": [{"object": "nowhere.ply", "task": "x.csv"}]}, "pairs[0].object: no such file"),
        # A name longer than the system takes is no file, not an OSError.
        ({"pairs": [{"object": "x" * 5000, "task": "x.csv"}]}, "pairs[0].object: no such file"),
        ({"pairs": [{"object": "PENCIL"}]}, "pairs[0].task: missing"),
        ({"pairs": [{"object": "PENCIL", "task": "WRITING", "grip": 1}]}, "pairs[0].grip: unknown"),
        ({"validate": {"simulator": "mujoco"}}, "validate.simulator: expected one of bullet"),
        ({"validate": {"trials": 0}}, "validate.trials: expected an integer >= 1"),
    ],
)
def test_bad_spec_is_refused_naming_the_key(inputs, change, needle):
    doc = _spec(inputs)
    for key, value in change.items():
        if key == "pairs":
            value = [
                {
                    k: {"PENCIL": inputs["pencil"], "WRITING": inputs["writing"]}.get(v, v)
                    for k, v in p.items()
                }
                for p in value
            ]
        doc[key] = value
    with pytest.raises(ValueError, match="<dict>: ") as info:
        load_spec(doc)
    assert needle in str(info.value)


def test_bad_toml_names_the_file_and_line(tmp_path):
    spec = tmp_path / "bad.toml"
    spec.write_text('hands = ["barrett"]\nobjectives = [coverage]\n')
    with pytest.raises(ValueError, match=r"bad\.toml: invalid TOML: .*line 2"):
        load_spec(spec)
    with pytest.raises(ValueError, match="spec: no such file"):
        load_spec(tmp_path / "missing.toml")
    # Nesting deeper than the parser's recursion is invalid TOML too, not a RecursionError.
    spec.write_text("a = " + "[" * 100_000 + "\n")
    with pytest.raises(ValueError, match=r"bad\.toml: invalid TOML: .*nested"):
        load_spec(spec)


def test_two_workers_equal_one_worker(inputs, reference, tmp_path):
    out2, frame2 = reference
    before = _spawned_children()
    lines = []
    frame1 = run(_spec(inputs), tmp_path, workers=1, echo=lines.append, report=False)
    assert lines[0] == "0 of 8 units done, 8 to run"
    assert lines[1].startswith("dashboard: ") and lines[-1].startswith("sweep: 8/8 units done")
    assert _spawned_children() == before  # the embedded cluster's workers are gone
    assert (frame2["status"] == "done").all() and len(frame2) == 8
    assert _results(frame1).equals(_results(frame2))
    assert (frame2["valid"] > 0).all() and (frame2["q"] > 0).all()
    # results.parquet is the returned table, and says what it is.
    meta = pq.read_schema(out2 / "results.parquet").metadata
    assert meta[b"format"] == b"taskwrench.sweep.results/1" and meta[b"status"] == b"done"
    assert _results(pq.read_table(out2 / "results.parquet").to_pandas()).equals(_results(frame2))
    # Each unit's plan file holds what its row says.
    for row in frame2.itertuples():
        best = load_plan_json(out2 / "units" / row.unit_id / "plan.json").best
        assert (best.q, best.epsilon, best.candidate_index) == (
            row.q,
            row.epsilon,
            row.best_candidate,
        )
    # Against the planner called directly, outside Dask.
    unit = load_spec(_spec(inputs)).units[5]  # mouse, barrett, epsilon
    obj = load_object(unit.object)
    task = load_twc(unit.task).shifted(obj.center)
    direct = plan(
        load_hand("barrett"),
        obj,
        task,
        PlanRequest(**PLAN, objective="epsilon", seed=0, threads=1, progress=False),
    )
    row = frame2[frame2["unit_id"] == unit.uid].iloc[0]
    assert (row["q"], row["epsilon"], row["valid"]) == (
        direct.best.q,
        direct.best.epsilon,
        direct.valid,
    )
    html = (out2 / "report.html").read_text()
    assert html.count("<img ") == 2 and html.count("<tr>") + html.count("<tr ") == 9


def test_resume_skips_finished_units(inputs, reference, client):
    out, frame = reference
    stamps = {p: p.stat().st_mtime_ns for p in (out / "units").glob("*/unit.json")}
    lines = []
    again = run(_spec(inputs), out, client=client, echo=lines.append, report=False)
    assert lines == ["8 of 8 units done, 0 to run"]
    assert {p: p.stat().st_mtime_ns for p in stamps} == stamps
    assert again.equals(frame)

    gone = frame.iloc[3]["unit_id"]
    shutil.rmtree(out / "units" / gone)
    lines.clear()
    rerun = run(_spec(inputs), out, client=client, echo=lines.append, report=False)
    assert lines[0] == "7 of 8 units done, 1 to run"
    assert lines[-1].startswith("sweep: 8/8 units done, 0 failed, ")
    assert _results(rerun).equals(_results(frame))


def test_worker_killed_mid_unit(inputs, reference, client, tmp_path):
    _, undisturbed = reference
    spec = _spec(inputs, pairs=(("pencil", "writing"),))  # its 4 units, the longest ones
    box = {}
    sweep = threading.Thread(
        target=lambda: box.update(frame=run(spec, tmp_path, client=client, echo=None, report=False))
    )
    pids = client.run(os.getpid)
    sweep.start()
    victim = None
    deadline = time.monotonic() + 60
    while victim is None and sweep.is_alive() and time.monotonic() < deadline:
        # A lambda, pickled by value: the workers cannot import this test module.
        busy = client.run(lambda dask_worker: [str(t.key) for t in dask_worker.state.executing])
        for address, keys in busy.items():
            if any(k.startswith("taskwrench-unit-") for k in keys):
                victim = pids[address]
                os.kill(victim, signal.SIGKILL)
                break
        time.sleep(0.02)
    sweep.join(120)
    assert victim is not None, "no unit was seen running"
    assert not sweep.is_alive()
    frame = box["frame"]
    assert len(frame) == 4 and (frame["status"] == "done").all()
    # The same units as the undisturbed run's first four (same ids), with the same results.
    expected = undisturbed[undisturbed["unit_id"].isin(frame["unit_id"])]
    assert len(expected) == 4
    assert _results(frame).equals(_results(expected))
    # The killed process is gone from the cluster (its nanny starts a fresh one).
    assert victim not in client.run(os.getpid).values()


def test_failing_unit_is_recorded_and_the_others_finish(inputs, client, tmp_path, capsys):
    spec = _spec(inputs, pairs=(("pencil", "writing"), ("broken", "writing")))
    spec["hands"] = ["barrett"]
    spec["objectives"] = ["coverage"]
    path = tmp_path / "spec.toml"
    path.write_text(_toml(spec))
    code = main(
        [
            "sweep",
            str(path),
            "--out",
            str(tmp_path / "out"),
            "--scheduler",
            client.scheduler_info()["address"],
            "--no-progress",
        ]
    )
    printed = capsys.readouterr().out.strip().splitlines()
    assert code == 1
    assert printed[0] == "0 of 2 units done, 2 to run"
    assert printed[-1].startswith("sweep: 1 of 2 units done, 1 failed (first: ")
    assert "broken.ply" in printed[-1]
    frame = pq.read_table(tmp_path / "out" / "results.parquet").to_pandas()
    assert list(frame["status"]) == ["done", "failed"]
    assert frame["q"].iloc[0] > 0 and math.isnan(frame["q"].iloc[1])
    assert "broken.ply" in frame["error"].iloc[1]
    assert "Failed units (1)" in (tmp_path / "out" / "report.html").read_text()
    # A failed unit is run again on resume (its error may have been fixed outside the spec).
    capsys.readouterr()
    main(
        [
            "sweep",
            str(path),
            "--out",
            str(tmp_path / "out"),
            "--scheduler",
            client.scheduler_info()["address"],
            "--no-progress",
        ]
    )
    assert capsys.readouterr().out.splitlines()[0] == "1 of 2 units done, 1 to run"


def _toml(doc) -> str:
    """A small TOML writer for the test specs (strings, numbers, lists, tables, [[pairs]])."""

    def value(v):
        return json.dumps(v) if not isinstance(v, bool) else ("true" if v else "false")

    lines = [
        f"{k} = {value(v)}"
        for k, v in doc.items()
        if not isinstance(v, (dict, list))
        or (isinstance(v, list) and not (v and isinstance(v[0], dict)))
    ]
    for k, v in doc.items():
        if isinstance(v, dict):
            lines.append(f"[{k}]")
            lines += [f"{a} = {value(b)}" for a, b in v.items()]
    for p in doc["pairs"]:
        lines.append("[[pairs]]")
        lines += [f"{a} = {value(b)}" for a, b in p.items()]
    return "\n".join(lines) + "\n"


def test_out_holding_another_spec_is_refused(inputs, reference, client, capsys, tmp_path):
    out = tmp_path / "copy"
    shutil.copytree(reference[0], out)
    other = _spec(inputs, seeds=[1])
    with pytest.raises(
        ValueError, match=re.escape(f"out: {out} holds the results of another spec")
    ):
        run(other, out, client=client, echo=None)
    path = tmp_path / "other.toml"
    path.write_text(_toml(other))
    assert (
        main(
            [
                "sweep",
                str(path),
                "--out",
                str(out),
                "--scheduler",
                client.scheduler_info()["address"],
            ]
        )
        == 2
    )
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("taskwrench: error: out: ")
    # With --force the other spec runs there, and the table holds its units only.
    small = _spec(inputs, pairs=(("pencil", "writing"),), seeds=[1])
    small["hands"], small["objectives"] = ["barrett"], ["coverage"]
    forced = run(small, out, client=client, echo=None, force=True, report=False)
    assert list(forced["unit_id"]) == [load_spec(small).units[0].uid]
    assert list(pq.read_table(out / "results.parquet").to_pandas()["unit_id"]) == list(
        forced["unit_id"]
    )
    (tmp_path / "mine").mkdir()
    (tmp_path / "mine" / "notes.txt").write_text("keep")
    with pytest.raises(ValueError, match="is not empty and holds no sweep"):
        run(other, tmp_path / "mine", client=client, echo=None)


def test_scheduler_that_does_not_answer(inputs, tmp_path, capsys):
    with socket.socket() as s:  # a port nobody listens on
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    path = tmp_path / "spec.toml"
    path.write_text(_toml(_spec(inputs)))
    address = f"tcp://127.0.0.1:{port}"
    argv = ["sweep", str(path), "--out", str(tmp_path / "out"), "--scheduler", address]
    # Twice: the folder the first attempt left is this spec's (the second is not refused as
    # "holding no sweep"), and the scheduler is named again.
    for _ in range(2):
        code = main([*argv, "--connect-timeout", "1"])
        err = capsys.readouterr().err.strip().splitlines()
        assert code == 2
        assert len(err) == 1
        assert err[0].startswith(f"taskwrench: error: scheduler {address}: connection refused")


# Kills a worker or interrupts a sweep in a subprocess (10-20 s): make test only.
@pytest.mark.slow
def test_ctrl_c_stops_cleanly_and_resumes(inputs, reference, client, tmp_path):
    import psutil

    path = tmp_path / "spec.toml"
    path.write_text(_toml(_spec(inputs)))
    out = tmp_path / "out"
    proc = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "taskwrench",
            "sweep",
            str(path),
            "--out",
            str(out),
            "--workers",
            "2",
            "--no-progress",
        ],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        start_new_session=True,  # its own process group, as a terminal's foreground job
    )
    try:
        deadline = time.monotonic() + 90
        while not list(out.glob("units/*/unit.json")) and time.monotonic() < deadline:
            assert proc.poll() is None, proc.communicate()
            time.sleep(0.05)
        family = psutil.Process(proc.pid).children(recursive=True)
        assert family, "the sweep started no worker process"
        os.killpg(proc.pid, signal.SIGINT)  # Ctrl-C reaches the whole foreground group
        stdout, stderr = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.communicate()
    assert proc.returncode == 130, stderr
    assert "sweep interrupted" in stdout
    assert "Traceback" not in stderr
    _, alive = psutil.wait_procs(family, timeout=10)
    assert alive == []
    manifest = json.loads((out / "sweep.json").read_text())
    assert manifest["status"] == "cancelled"
    kept = pq.read_table(out / "results.parquet").to_pandas()
    assert 1 <= len(kept) < 8 and (kept["status"] == "done").all()
    lines = []
    frame = run(path, out, client=client, echo=lines.append, report=False)
    assert lines[0] == f"{len(kept)} of 8 units done, {8 - len(kept)} to run"
    # Interrupted and resumed, the sweep has the results of an undisturbed run.
    assert _results(frame).equals(_results(reference[1]))


def test_validated_unit(inputs, client, tmp_path):
    from taskwrench.validation import validate

    spec = _spec(inputs, pairs=(("pencil", "writing"),), validate={"trials": 1, "max_samples": 40})
    spec["hands"] = ["barrett"]
    spec["objectives"] = ["coverage"]
    frame = run(spec, tmp_path, client=client, echo=None, report=False)
    row = frame.iloc[0]
    assert row["status"] == "done" and row["trials"] == 1 and row["validated_grasps"] == 1
    # The same execution run directly: plan on demonstrations 0-3, execute under the first 40
    # samples of the held-out demonstration 4.
    obj = load_object(inputs["pencil"])
    task = load_twc(inputs["writing"]).shifted(obj.center)
    labels = np.asarray(task.labels)
    held = task.demonstration(labels.max()).subset(slice(0, 40))
    hand = load_hand("barrett")
    planned = plan(
        hand,
        obj,
        task.subset(labels != labels.max()),
        PlanRequest(**PLAN, seed=0, threads=1, progress=False),
    )
    assert planned.best.q == row["q"]
    outcome = validate(hand, obj, planned.grasps[:1], held, trials=1, seed=0, progress=False)
    assert outcome.success_rates[0] == row["success_rate"]
    doc = json.loads((tmp_path / "units" / row["unit_id"] / "validation.json").read_text())
    assert doc["format"] == "taskwrench.validation/1" and doc["trials"] == 1


# ------------------------------------------------------------------ the user's own hands (issue 21)
def _one_pair(inputs, hands):
    return {
        "hands": hands,
        "objectives": ["coverage"],
        "seeds": [0, 1],
        "plan": dict(PLAN),
        "pairs": [{"object": inputs["pencil"], "task": inputs["writing"]}],
    }


def _touch(path: Path) -> None:
    """Change a file's contents (one byte more at the end), keeping it what it was."""
    with path.open("ab") as f:
        f.write(b"\n")


def test_every_file_a_urdf_hand_loads_is_in_its_unit_ids(inputs, tmp_path):
    from taskwrench.example_hands import write_barrett_urdf

    urdf = write_barrett_urdf(tmp_path / "bh", points=60)
    sidecar = shutil.copy(
        asset_path("hands", "barrett_bh8_280.hand.json"), tmp_path / "bh" / "mine.json"
    )
    entry = {"file": str(urdf), "sidecar": str(sidecar)}
    spec = load_spec(_one_pair(inputs, ["barrett", entry]))
    mine = [u for u in spec.units if u.hand == str(urdf)]
    assert len(mine) == 2
    meshes = sorted(r for r in mine[0].files if r.startswith("hand_file:"))
    assert meshes and all(r.startswith("hand_file:meshes/") for r in meshes)
    assert mine[0].files["hand_sidecar"] and mine[0].hand_sidecar == str(sidecar)

    def ids():
        return [u.uid for u in load_spec(_one_pair(inputs, ["barrett", entry])).units]

    before = ids()
    for edited in (sidecar, tmp_path / "bh" / meshes[0].split(":", 1)[1], urdf):
        _touch(Path(edited))
        after = ids()
        # The two units of this hand change; the bundled hand's two do not.
        assert [a != b for a, b in zip(before, after)] == [False, False, True, True]
        before = after
    (tmp_path / "bh" / "notes.txt").write_text("not loaded")
    assert ids() == before
    # The same files elsewhere: the same ids.
    shutil.copytree(tmp_path / "bh", tmp_path / "moved")
    moved = {
        "file": str(tmp_path / "moved" / urdf.name),
        "sidecar": str(tmp_path / "moved" / "mine.json"),
    }
    assert [u.uid for u in load_spec(_one_pair(inputs, ["barrett", moved])).units] == before


def test_every_file_an_mjcf_hand_loads_is_in_its_unit_ids(inputs, tmp_path):
    hand = tmp_path / "hand"
    (hand / "meshes").mkdir(parents=True)
    (hand / "parts").mkdir()
    (hand / "meshes" / "palm.stl").write_text("solid palm\nendsolid palm\n")
    (hand / "parts" / "fingers.xml").write_text('<mujoco><include file="parts/tips.xml"/></mujoco>')
    (hand / "parts" / "tips.xml").write_text("<mujoco><worldbody/></mujoco>")
    (hand / "right_hand.xml").write_text(
        '<mujoco><compiler meshdir="meshes"/><asset><mesh name="palm" file="palm.stl"/></asset>'
        '<include file="parts/fingers.xml"/><worldbody/></mujoco>'
    )
    (hand / "right_hand.hand.json").write_text("{}")
    entry = {"file": str(hand / "right_hand.xml"), "body": "palm"}
    units = load_spec(_one_pair(inputs, [entry])).units
    assert sorted(units[0].files) == [
        "hand",
        "hand_file:meshes/palm.stl",
        "hand_file:parts/fingers.xml",
        "hand_file:parts/tips.xml",
        "hand_sidecar",
        "object",
        "regions",
        "task",
        "task_sidecar",
    ]
    assert units[0].hand_body == "palm"
    before = [u.uid for u in units]
    for name in ("parts/tips.xml", "meshes/palm.stl", "right_hand.hand.json"):
        _touch(hand / name)
        after = [u.uid for u in load_spec(_one_pair(inputs, [entry])).units]
        assert all(a != b for a, b in zip(before, after)), name
        before = after
    # Another body is another hand.
    other = [u.uid for u in load_spec(_one_pair(inputs, [dict(entry, body="base")])).units]
    assert all(a != b for a, b in zip(before, other))


@pytest.mark.parametrize(
    ("hand", "needle"),
    [
        ({"sidecar": "x.json"}, "hands[0].file: missing"),
        ({"file": "FILE", "grip": 1}, "hands[0].grip: unknown key"),
        ({"file": "barrett"}, "a bundled name needs no table"),
        ({"file": "FILE", "body": "palm"}, "only MJCF (.xml) hands have bodies"),
        ({"file": "FILE", "sidecar": "nowhere.json"}, "hands[0].sidecar: no such file"),
        ("hand.step", "expected a bundled hand"),
        ({"file": "BROKEN"}, "hands[0]: hand MJCF"),
        ({"file": "BROKEN"}, "not well-formed XML"),
    ],
)
def test_bad_hand_entries_are_refused_by_key(inputs, tmp_path, hand, needle):
    urdf = tmp_path / "h.urdf"
    urdf.write_text("<robot name='h'/>")
    broken = tmp_path / "b.xml"
    broken.write_text("<mujoco><worldbody>")
    if isinstance(hand, dict):
        files = {"FILE": str(urdf), "BROKEN": str(broken)}
        hand = {k: files.get(v, v) for k, v in hand.items()}
    with pytest.raises(ValueError, match=re.escape(needle)):
        load_spec(_one_pair(inputs, [hand]))


def _readme_blocks(start: str) -> tuple[str, str]:
    """The TOML block and the command block after the line ``start`` of the README."""
    text = (ROOT / "README.md").read_text()
    after = text[text.index(start) :]
    toml_start = after.index("```toml\n") + len("```toml\n")
    toml_end = after.index("```", toml_start)
    rest = after[toml_end + 3 :]
    command_start = rest.index("```\n") + len("```\n")
    command = rest[command_start : rest.index("```", command_start)]
    return after[toml_start:toml_end], command.strip()


def test_the_readme_mjcf_hand_sweep_runs_as_written(inputs, tmp_path, capsys):
    pytest.importorskip("mujoco")
    from taskwrench.example_hands import write_capsule_hand_mjcf

    spec_text, command = _readme_blocks("Your own MJCF hand against the Barrett hand")
    import tomllib

    doc = tomllib.loads(spec_text)
    mine = doc["hands"][1]
    written = write_capsule_hand_mjcf(tmp_path)
    written.rename(tmp_path / mine["file"])
    assert (
        main(
            [
                "hand",
                "init",
                str(tmp_path / mine["file"]),
                "--thumb",
                "f3_tip",
                "--out",
                str(tmp_path / mine["sidecar"]),
            ]
        )
        == 0
    )
    pair = doc["pairs"][0]
    shutil.copy(inputs["pencil"], tmp_path / pair["object"])
    regions = Path(inputs["pencil"]).with_name("pencil.regions.json")
    shutil.copy(regions, tmp_path / (Path(pair["object"]).stem + ".regions.json"))
    shutil.copy(inputs["writing"], tmp_path / pair["task"])
    shutil.copy(inputs["writing"] + ".json", tmp_path / (pair["task"] + ".json"))
    (tmp_path / command.split()[2]).write_text(spec_text + "\n")
    capsys.readouterr()
    argv = command.split()[1:]
    with pytest.MonkeyPatch.context() as mp:
        mp.chdir(tmp_path)
        assert main(argv) == 0, capsys.readouterr()
    out = tmp_path / argv[argv.index("--out") + 1]
    frame = pq.read_table(out / "results.parquet").to_pandas()
    assert list(frame["hand"]) == ["barrett", Path(mine["file"]).stem]
    assert (frame["status"] == "done").all() and (frame["q"] > 0).all()
    record = json.loads((out / "units" / frame["unit_id"].iloc[1] / "unit.json").read_text())
    assert record["unit"]["hand_body"] == "palm"
    assert record["unit"]["hand_sidecar"] == str(tmp_path / mine["sidecar"])


# ------------------------------------------------------------------ outputs, progress, refusals
def test_results_are_written_with_the_umask_mode(inputs, reference, client, tmp_path):
    out = tmp_path / "copy"
    shutil.copytree(reference[0], out)
    (out / "results.parquet").unlink()
    (out / "report.html").unlink()
    old = os.umask(0o022)
    try:
        run(_spec(inputs), out, client=client, echo=None)
    finally:
        os.umask(old)
    for name in ("results.parquet", "report.html", "sweep.json"):
        assert (out / name).stat().st_mode & 0o777 == 0o644, name
    unit_file = next((out / "units").glob("*/unit.json"))
    assert unit_file.stat().st_mode & 0o777 == 0o644


# Kills a worker or interrupts a sweep in a subprocess (10-20 s): make test only.
@pytest.mark.slow
def test_progress_lines_and_a_lost_worker_outside_a_terminal(inputs, client, tmp_path):
    # Units of a few seconds each (more candidates than the other tests'), so that a worker can be
    # killed while it runs one, after the progress watcher has seen the unit there.
    spec = _spec(inputs, pairs=(("pencil", "writing"),), seeds=[2])
    spec["plan"]["max_candidates"] = 2000
    lines: list[str] = []
    sweep = threading.Thread(
        target=lambda: run(
            spec,
            tmp_path,
            client=client,
            echo=lines.append,
            report=False,
            progress=False,
            progress_every=1,
        )
    )
    pids = client.run(os.getpid)
    sweep.start()
    victim = None
    deadline = time.monotonic() + 60
    while victim is None and sweep.is_alive() and time.monotonic() < deadline:
        busy = client.run(lambda dask_worker: [str(t.key) for t in dask_worker.state.executing])
        for address, keys in busy.items():
            if any(k.startswith("taskwrench-unit-") for k in keys):
                # While the unit runs (it takes about a second), once the progress watcher has
                # polled at least twice since it started (every 0.2 s), so that it knows the unit
                # is on this worker and can say it is resubmitted.
                time.sleep(0.45)
                victim = pids[address]
                os.kill(victim, signal.SIGKILL)
                break
        time.sleep(0.02)
    sweep.join(120)
    assert victim is not None and not sweep.is_alive()
    assert lines[0] == "0 of 4 units done, 4 to run"
    assert lines[1].startswith("dashboard: ")
    lost = [line for line in lines if " lost; " in line]
    # One loss: the killed worker. A second is Dask's own race (dask/distributed#7312: the nanny
    # restarting the killed worker may close for good and take its new worker with it, seen once
    # in a CI run); the sweep then says so too and finishes on the one worker left.
    assert len(lost) in (1, 2), lines
    assert all(
        re.fullmatch(r"sweep: worker tcp://\S+ lost; [012] units? resubmitted", line)
        for line in lost
    ), lost
    assert re.fullmatch(r"sweep: worker tcp://\S+ lost; [12] units? resubmitted", lost[0])
    progress = [line for line in lines if re.match(r"sweep: \d/4 units done", line)]
    assert [p.split()[1] for p in progress] == ["1/4", "2/4", "3/4", "4/4"]
    assert all(re.search(r", 0 failed, \d workers alive, \d+ s elapsed$", p) for p in progress)


def test_a_refused_scheduler_fails_at_once_and_says_so_in_sweep_json(inputs, tmp_path, capsys):
    with socket.socket() as s:  # a port nobody listens on
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    address = f"tcp://127.0.0.1:{port}"
    out = tmp_path / "out"
    start = time.monotonic()
    with pytest.raises(ValueError, match=re.escape(f"scheduler {address}: connection refused")):
        run(_spec(inputs), out, scheduler=address, echo=None)
    assert time.monotonic() - start < 2.0  # not the 10 s connect timeout
    manifest = json.loads((out / "sweep.json").read_text())
    assert manifest["status"] == "failed" and "connection refused" in manifest["reason"]
    # The same through a scheduler file, from the command line.
    sched = tmp_path / "scheduler.json"
    sched.write_text(json.dumps({"address": address}))
    path = tmp_path / "spec.toml"
    path.write_text(_toml(_spec(inputs)))
    code = main(["sweep", str(path), "--out", str(tmp_path / "o2"), "--scheduler-file", str(sched)])
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2 and len(err) == 1 and "connection refused" in err[0]


def test_a_refusal_says_what_changed(inputs, tmp_path):
    task = tmp_path / "w.csv"
    shutil.copy(inputs["writing"], task)
    shutil.copy(inputs["writing"] + ".json", tmp_path / "w.csv.json")
    spec = tmp_path / "spec.toml"
    doc = _spec(dict(inputs, writing=str(task)), pairs=(("pencil", "writing"),))
    spec.write_text(_toml(doc))
    out = tmp_path / "out"
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        address = f"tcp://127.0.0.1:{s.getsockname()[1]}"
    with pytest.raises(ValueError, match="connection refused"):
        run(spec, out, scheduler=address, echo=None)  # leaves this spec's sweep.json
    lines = task.read_text().splitlines()
    lines[1] = lines[1].replace(lines[1].split(",")[1], "0.125", 1)
    task.write_text("\n".join(lines) + "\n")
    with pytest.raises(ValueError) as info:
        run(spec, out, scheduler=address, echo=None)
    message = str(info.value)
    assert f"holds the results of this spec before the input file {task} changed" in message
    assert "another spec" not in message
    spec.write_text(_toml(dict(doc, seeds=[5])))
    with pytest.raises(ValueError, match=r"an earlier version of this spec \(its contents changed"):
        run(spec, out, scheduler=address, echo=None)


def test_prune_removes_unit_folders_the_spec_no_longer_names(
    inputs, reference, client, tmp_path, capsys
):
    out = tmp_path / "copy"
    shutil.copytree(reference[0], out)
    (out / "units" / "0123456789abcdef").mkdir()
    (out / "units" / "0123456789abcdef" / "unit.json").write_text("{}")
    lines: list[str] = []
    run(_spec(inputs), out, client=client, echo=lines.append, report=False, prune=True)
    assert lines[0] == "pruned 1 unit folders the spec no longer names"
    assert sorted(p.name for p in (out / "units").iterdir()) == sorted(reference[1]["unit_id"])
    # From the command line (every unit is done: no scheduler is needed).
    (out / "units" / "fedcba9876543210").mkdir()
    path = tmp_path / "spec.toml"
    path.write_text(_toml(_spec(inputs)))
    code = main(["sweep", str(path), "--out", str(out), "--prune", "--no-progress"])
    printed = capsys.readouterr().out.splitlines()
    assert code == 0 and printed[0] == "pruned 1 unit folders the spec no longer names"
    assert not (out / "units" / "fedcba9876543210").exists()


def test_upload_inputs_ships_the_files_to_the_workers(inputs, reference, client, tmp_path):
    import tempfile

    spec = _spec(inputs, pairs=(("pencil", "writing"),))
    spec["hands"], spec["objectives"] = ["barrett"], ["coverage"]
    frame = run(spec, tmp_path, client=client, echo=None, report=False, upload_inputs=True)
    assert list(frame["status"]) == ["done"]
    expected = reference[1][reference[1]["unit_id"] == frame["unit_id"].iloc[0]]
    assert _results(frame).equals(_results(expected))
    # The worker read its own copies: content-addressed, beside one another as on the client.
    unit = load_spec(spec).units[0]
    root = Path(tempfile.gettempdir()) / f"taskwrench-inputs-{os.getuid()}"
    copies = {p.name for p in root.rglob("*") if p.is_file()}
    assert {Path(unit.paths[r]).name for r in ("object", "task", "task_sidecar", "hand")} <= copies
