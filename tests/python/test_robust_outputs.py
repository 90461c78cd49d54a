"""Outputs, signals and exit codes: atomic writes, no silent overwrite, output != input by inode,
exit codes 0/2/130 with one-line errors."""

from __future__ import annotations

import hashlib
import os
import signal
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

from taskwrench import cli
from taskwrench.io import (
    atomic_output,
    atomic_write,
    check_output,
    check_output_dir,
    check_sidecar_data,
    same_file,
    write_with_sidecar,
)


def test_atomic_write_replaces_whole_and_a_failed_write_keeps_the_old_file(tmp_path: Path) -> None:
    target = tmp_path / "out.json"
    atomic_write(target, "old\n")
    with pytest.raises(RuntimeError), atomic_output(target) as handle:
        handle.write("half of the new")
        raise RuntimeError("killed mid-write")
    assert target.read_text() == "old\n"
    atomic_write(target, b"new\n")
    assert target.read_bytes() == b"new\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out.json"]  # no temporary left


def test_data_and_sidecar_never_silently_disagree(tmp_path: Path) -> None:
    data, side = tmp_path / "t.csv", tmp_path / "t.csv.json"
    write_with_sidecar(data, "fx\n1\n", side, {"format": "x/1"})
    import json

    doc = json.loads(side.read_text())
    assert doc["format"] == "x/1"
    assert doc["data"] == {
        "file": "t.csv",
        "bytes": 5,
        "sha256": hashlib.sha256(b"fx\n1\n").hexdigest(),
    }
    check_sidecar_data(doc["data"], data, side)
    # A data file replaced without its sidecar (a crash between the two renames) is detected.
    atomic_write(data, "fx\n2\n")
    with pytest.raises(ValueError, match="not written together"):
        check_sidecar_data(doc["data"], data, side)
    with pytest.raises(ValueError, match="field data"):
        check_sidecar_data({"bytes": 5}, data, side)


def test_existing_outputs_need_force_and_inputs_are_refused_through_links(tmp_path: Path) -> None:
    source = tmp_path / "in.csv"
    source.write_text("x\n")
    out = tmp_path / "out.csv"
    assert check_output(out) == out
    out.write_text("y\n")
    with pytest.raises(ValueError, match="exists; pass --force"):
        check_output(out)
    assert check_output(out, force=True) == out
    hard = tmp_path / "hard.csv"
    os.link(source, hard)
    soft = tmp_path / "soft.csv"
    soft.symlink_to(source)
    for alias in (source, hard, soft):
        assert same_file(alias, source)
        with pytest.raises(ValueError, match="same device and inode"):
            check_output(alias, force=True, inputs=[source])
    with pytest.raises(ValueError, match="directory"):
        check_output(tmp_path, force=True)
    with pytest.raises(ValueError, match="no folder"):
        check_output(tmp_path / "missing" / "x.csv")


def test_a_non_empty_output_folder_needs_force(tmp_path: Path) -> None:
    assert check_output_dir(tmp_path / "new") == tmp_path / "new"
    assert check_output_dir(tmp_path) == tmp_path  # empty
    (tmp_path / "a").write_text("")
    with pytest.raises(ValueError, match="not empty; pass --force"):
        check_output_dir(tmp_path)
    assert check_output_dir(tmp_path, force=True) == tmp_path
    with pytest.raises(ValueError, match="expected a folder"):
        check_output_dir(tmp_path / "a", force=True)


@pytest.mark.parametrize(
    "argv",
    [
        ["demo", "--out", "{full}"],
        ["reproduce", "--quick", "--out", "{full}"],
        ["record", "pencil_writing", "--out", "{file}"],
    ],
)
def test_commands_refuse_existing_outputs_before_any_work(
    argv: list[str], tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    full = tmp_path / "full"
    full.mkdir()
    (full / "keep.txt").write_text("precious")
    existing = tmp_path / "old.csv"
    existing.write_text("precious")
    args = [a.format(full=full, file=existing) for a in argv]
    assert cli.main(args) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("taskwrench: error: ")
    assert "--force" in err
    assert (full / "keep.txt").read_text() == "precious"
    assert existing.read_text() == "precious"


def test_ctrl_c_and_errors_give_their_exit_codes_with_one_line(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    from taskwrench.cli import quality

    def interrupted(args: object) -> int:
        raise KeyboardInterrupt

    monkeypatch.setattr(quality, "run", interrupted)
    assert cli.main(["quality", "--contacts", "c", "--disturbances", "d"]) == 130
    assert capsys.readouterr().err == "taskwrench: interrupted\n"

    def unreadable(args: object) -> int:
        raise PermissionError(13, "Permission denied", "/root/x.csv")

    monkeypatch.setattr(quality, "run", unreadable)
    assert cli.main(["quality", "--contacts", "c", "--disturbances", "d"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Permission denied" in err


def test_ctrl_c_during_a_mesh_import_interrupts_it(tmp_path: Path) -> None:
    # A large OBJ keeps the import child busy for seconds; SIGINT must end the wait at once
    # (KeyboardInterrupt), kill the child, and leave no process behind.
    big = tmp_path / "big.obj"
    # About 2 s of import on a quiet machine (0.6 s at a quarter of the size: too close to the
    # signal's 0.5 s), so the signal always lands inside it.
    big.write_bytes(b"v 1 2 3\nv 2 3 4\nv 3 4 6\n" * 6_000_000 + b"f 1 2 3\n")
    code = textwrap.dedent(
        f"""
        import sys
        from taskwrench import _core
        print("start", flush=True)
        try:
            _core.load_mesh({str(big)!r})
            print("finished")
        except KeyboardInterrupt:
            print("interrupted")
        """
    )
    proc = subprocess.Popen(
        [sys.executable, "-c", code], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True
    )
    assert proc.stdout.readline().strip() == "start"
    import time

    time.sleep(0.5)  # into the import, which takes seconds
    proc.send_signal(signal.SIGINT)
    out, err = proc.communicate(timeout=120)
    assert proc.returncode == 0, err
    assert out.split() == ["interrupted"]
