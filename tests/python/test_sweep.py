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
    assert lines == ["0 of 8 units done, 8 to run"]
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
    assert lines == ["7 of 8 units done, 1 to run"]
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
        assert err[0].startswith(f"taskwrench: error: scheduler {address}: no answer within 1 s")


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
    assert lines == [f"{len(kept)} of 8 units done, {8 - len(kept)} to run"]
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
