"""Cluster files: atomic writes, sidecars that match their data, and hostile files refused."""

from __future__ import annotations

import hashlib
import json
import os

import numpy as np
import pytest

from taskwrench.cli import main
from taskwrench.examples import pencil_writing_disturbances
from taskwrench.io import check_output, write_with_sidecar
from taskwrench.twc import TaskWrenchCluster, load_twc, save_twc, sidecar_path
from taskwrench.twc import files as twc_files


@pytest.fixture
def cluster():
    w = pencil_writing_disturbances(200, seed=3)
    return TaskWrenchCluster(w, timestamps=np.arange(200) * 0.01, task="writing")


def _sha(path):
    return hashlib.sha256(path.read_bytes()).hexdigest()


def test_public_names_still_work_and_round_trip(tmp_path, cluster):
    for name in ("c.csv", "c.npz"):
        path = tmp_path / name
        assert cluster.save(path) == path
        back = load_twc(path)
        assert np.array_equal(back.wrenches, cluster.wrenches)
        assert np.array_equal(back.timestamps, cluster.timestamps)
        assert TaskWrenchCluster.load(path).metadata.task == "writing"
    assert save_twc(cluster, tmp_path / "d.csv") == tmp_path / "d.csv"
    assert not hasattr(twc_files, "load_twc")  # the reader of arrays knows no cluster class
    doc = json.loads(sidecar_path(tmp_path / "c.csv").read_text())
    assert doc["data"] == {
        "file": "c.csv",
        "bytes": (tmp_path / "c.csv").stat().st_size,
        "sha256": _sha(tmp_path / "c.csv"),
    }
    # The digest is not metadata: it does not come back in extra, so a re-save stays true.
    assert "data" not in load_twc(tmp_path / "c.csv").metadata.extra
    with pytest.raises(ValueError, match="expected a .csv file name"):
        cluster.to_csv(tmp_path / "c.npz")


def test_writes_leave_no_temporary_files(tmp_path, cluster):
    cluster.save(tmp_path / "c.csv")
    cluster.save(tmp_path / "c.csv")
    cluster.save(tmp_path / "c.npz")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["c.csv", "c.csv.json", "c.npz"]


def test_a_failed_write_keeps_the_old_file(tmp_path, cluster, monkeypatch):
    path = tmp_path / "c.csv"
    cluster.save(path)
    before = (_sha(path), _sha(sidecar_path(path)))

    def fail(*args):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(twc_files, "write_with_sidecar", lambda *a: fail())
    with pytest.raises(OSError):
        cluster.subset(slice(0, 10)).save(path)
    assert (_sha(path), _sha(sidecar_path(path))) == before
    assert len(load_twc(path)) == 200


def test_an_interrupted_pair_write_is_refused_on_load(tmp_path, cluster, monkeypatch):
    path = tmp_path / "c.csv"
    cluster.save(path)
    real_replace = os.replace
    calls = []

    def replace_then_die(src, dst):
        calls.append(dst)
        if len(calls) == 2:  # the sidecar is in place, the data rename never happens
            raise KeyboardInterrupt
        real_replace(src, dst)

    monkeypatch.setattr(os, "replace", replace_then_die)
    with pytest.raises(KeyboardInterrupt):
        cluster.subset(slice(0, 10)).save(path)
    monkeypatch.setattr(os, "replace", real_replace)
    assert [os.fspath(c) for c in calls] == [os.fspath(sidecar_path(path)), os.fspath(path)]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["c.csv", "c.csv.json"]
    with pytest.raises(ValueError, match="not written together"):
        load_twc(path)


@pytest.mark.parametrize("fresh", [True, False], ids=["new file", "replacing"])
@pytest.mark.parametrize("die_at", [1, 2], ids=["first rename", "second rename"])
def test_a_write_killed_at_any_rename_never_leaves_data_without_its_sidecar(
    tmp_path, cluster, monkeypatch, fresh, die_at
):
    path = tmp_path / "c.csv"
    if not fresh:
        cluster.save(path)
    old = None if fresh else (path.read_bytes(), sidecar_path(path).read_bytes())
    real_replace = os.replace
    calls = []

    def replace(src, dst):
        calls.append(dst)
        if len(calls) == die_at:
            raise KeyboardInterrupt
        real_replace(src, dst)

    monkeypatch.setattr(os, "replace", replace)
    with pytest.raises(KeyboardInterrupt):
        cluster.subset(slice(0, 10)).save(path)
    monkeypatch.setattr(os, "replace", real_replace)
    assert not [p for p in tmp_path.iterdir() if p.name.endswith(".tmp")]
    if die_at == 1:
        # Nothing was renamed: the folder is as it was.
        if fresh:
            assert list(tmp_path.iterdir()) == []
        else:
            assert (path.read_bytes(), sidecar_path(path).read_bytes()) == old
            assert len(load_twc(path)) == 200
    elif fresh:
        # Only the new sidecar: there is no data file to be mistaken for a complete one.
        assert not path.exists() and sidecar_path(path).exists()
        with pytest.raises(ValueError, match="no such file"):
            load_twc(path)
    else:
        with pytest.raises(ValueError, match="not written together"):
            load_twc(path)


def test_hand_edited_data_is_caught_and_hand_written_sidecars_still_load(tmp_path, cluster):
    path = tmp_path / "c.csv"
    cluster.save(path)
    text = path.read_text().splitlines()
    path.write_text("\n".join(text[:-1]) + "\n")  # a truncated copy
    with pytest.raises(ValueError, match=r"c.csv.json describes \d+ bytes"):
        load_twc(path)
    doc = json.loads(sidecar_path(path).read_text())
    del doc["data"]
    sidecar_path(path).write_text(json.dumps(doc))
    assert len(load_twc(path)) == 199
    doc["data"] = "nope"
    sidecar_path(path).write_text(json.dumps(doc))
    with pytest.raises(ValueError, match="field data"):
        load_twc(path)


def test_bundled_sidecars_without_digest_load(tmp_path):
    from taskwrench.assets import asset_path

    twc = load_twc(asset_path("tasks", "knife_cutting.csv"))
    assert len(twc) == 2012 and twc.metadata.task == "knife_cutting"


@pytest.mark.parametrize(
    "name, content, sidecar, match",
    [
        (
            "long.csv",
            "fx,fy,fz,tx,ty,tz\n" + "1" * 140_000 + ",2,3,4,5,6\n",
            None,
            "line 2: a cell longer than 131072 characters",
        ),
        (
            "oneline.csv",
            "fx,fy,fz,tx,ty,tz\n" + "1," * 600_000 + "\n",
            None,
            "line 2: longer than 1048576 bytes",
        ),
        (
            "wide.csv",
            "fx,fy,fz,tx,ty,tz\n1,2,3,4,5,6\n1,2," + "3" * 5000 + ",4,5,6\n",
            None,
            "line 3: cell 3 has 5000 characters",
        ),
        ("quote.csv", 'fx,fy,fz,tx,ty,tz\n"1,2,3,4,5,6\n', None, r"line \d"),
        (
            "latin.csv",
            b"fx,fy,fz,tx,ty,tz\n1,2,3,4,5,6\n\xe9,2,3,4,5,6\n",
            None,
            r"line 3: expected UTF-8 text, got the byte 0xe9",
        ),
        (
            "deep.csv",
            "fx,fy,fz,tx,ty,tz\n1,2,3,4,5,6\n",
            "[" * 100_000 + "]" * 100_000,
            r"csv.json line 1: nested more than 64",
        ),
        (
            "big.csv",
            "fx,fy,fz,tx,ty,tz\n1,2,3,4,5,6\n",
            '{\n"seed": ' + "9" * 400 + "}",
            r"line 2: an integer of 400 digits",
        ),
        (
            "big2.csv",
            "fx,fy,fz,tx,ty,tz\n1,2,3,4,5,6\n",
            '{"reference_point": [1e400, 0, 0]}',
            "expected a finite number",
        ),
        (
            "nan.csv",
            "fx,fy,fz,tx,ty,tz\n1,2,3,4,5,6\n",
            '{"sample_rate": NaN}',
            "expected a finite number, got NaN",
        ),
        (
            "hist.csv",
            "fx,fy,fz,tx,ty,tz\n1,2,3,4,5,6\n",
            '{"history": {"a": 1}}',
            "history: expected a list",
        ),
        (
            "extra.csv",
            "fx,fy,fz,tx,ty,tz\n1,2,3,4,5,6\n",
            '{"extra": [1]}',
            "extra: expected an object",
        ),
        (
            "task.csv",
            "fx,fy,fz,tx,ty,tz\n1,2,3,4,5,6\n",
            '{"task": {"a": 1}}',
            "task: expected a string",
        ),
        (
            "bomb.csv",
            "fx,fy,fz,tx,ty,tz\n1,2,3,4,5,6\n",
            b"\xff\xfe{}",
            "metadata sidecar.*line 1: expected UTF-8",
        ),
        ("dup.csv", "fx,fy,fz,tx,ty,tz,fx\n1,2,3,4,5,6,7\n", None, "line 1: column.* fx twice"),
    ],
)
def test_hostile_task_files_are_value_errors_naming_file_and_line(
    tmp_path, name, content, sidecar, match
):
    path = tmp_path / name
    (path.write_bytes if isinstance(content, bytes) else path.write_text)(content)
    if sidecar is not None:
        side = sidecar_path(path)
        (side.write_bytes if isinstance(sidecar, bytes) else side.write_text)(sidecar)
    before = _sha(path)
    with pytest.raises(ValueError, match=match) as info:
        load_twc(path)
    assert name in str(info.value)
    assert _sha(path) == before


def test_hostile_npz_files(tmp_path):
    path = tmp_path / "x.npz"
    path.write_bytes(b"PK\x03\x04 not really a zip")
    with pytest.raises(ValueError, match="not a readable NPZ"):
        load_twc(path)
    np.savez(path, wrenches=np.zeros((3, 6)), metadata=np.array("[" * 1000 + "]" * 1000))
    with pytest.raises(ValueError, match="nested more than"):
        load_twc(path)
    np.savez(path, wrenches=np.array(["a"] * 6).reshape(1, 6))
    with pytest.raises(ValueError, match="expected numbers"):
        load_twc(path)


def test_check_output_compares_files_not_names(tmp_path):
    src = tmp_path / "in.csv"
    src.write_text("x")
    link = tmp_path / "link.csv"
    os.link(src, link)
    sym = tmp_path / "sym.csv"
    sym.symlink_to(src)
    for out in (src, link, sym, tmp_path / "." / "in.csv"):
        with pytest.raises(ValueError, match="is the input"):
            check_output(out, [src], force=True)
    with pytest.raises(ValueError, match="exists; pass --force"):
        check_output(tmp_path / "link.csv", [tmp_path / "other.csv"])
    assert check_output(tmp_path / "new.csv", [src]) == tmp_path / "new.csv"
    with pytest.raises(ValueError, match="folder .* does not exist"):
        check_output(tmp_path / "no" / "new.csv", [src])
    # The sidecar is an output too: writing onto the input's sidecar is refused.
    with pytest.raises(ValueError, match="is the input"):
        check_output(tmp_path / "b.csv", [src], companions=[src])


def test_pair_write_stages_both_before_renaming(tmp_path, monkeypatch):
    data, side = tmp_path / "d.csv", tmp_path / "d.csv.json"
    write_with_sidecar(data, b"new", side, {})
    assert data.read_bytes() == b"new"
    assert json.loads(side.read_bytes())["data"]["bytes"] == 3


def test_cli_refuses_existing_outputs_and_inputs_by_inode(tmp_path, cluster, capsys):
    src = tmp_path / "in.csv"
    cluster.save(src)
    out = tmp_path / "out.csv"
    args = ["twc", "resample", str(src), "-n", "50", "--out", str(out), "--noise-repeats", "2"]
    assert main(args) == 0
    first = _sha(out)
    capsys.readouterr()
    assert main(args) == 2
    assert "exists; pass --force" in capsys.readouterr().err
    assert main([*args[:-2], "--seed", "4", "--noise-repeats", "2", "--force"]) == 0
    assert _sha(out) != first
    capsys.readouterr()
    hard = tmp_path / "hard.csv"
    os.link(src, hard)
    before = _sha(src)
    for target in (hard, src):
        assert main(["twc", "resample", str(src), "-n", "50", "--out", str(target), "--force"]) == 2
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and "is the input" in err
    assert _sha(src) == before
