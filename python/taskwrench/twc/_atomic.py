"""Atomic file writes and output checks for the task wrench cluster files.

Every file goes to a temporary file in the target folder (same file system, so the rename is
atomic), is flushed to disk, and is renamed into place: a reader sees the old file or the new
one, never half of one. A data file and its sidecar are two renames, so the sidecar carries the
size and SHA-256 of the data it describes and is renamed first; a reader that finds a sidecar
whose data do not match (a write killed between the two renames) refuses the pair.
"""

from __future__ import annotations

import contextlib
import hashlib
import os
import tempfile
from collections.abc import Iterable
from pathlib import Path

from taskwrench.io import atomic_write, same_file

__all__ = ["check_output", "digest", "write_atomic", "write_pair_atomic"]


def digest(data: bytes) -> dict[str, object]:
    """What a sidecar records of its data file: ``{"bytes": size, "sha256": hex}``."""
    return {"bytes": len(data), "sha256": hashlib.sha256(data).hexdigest()}


def _temp_for(path: Path) -> tuple[int, str]:
    return tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)


def _stage(path: Path, data: bytes) -> str:
    fd, tmp = _temp_for(path)
    try:
        with os.fdopen(fd, "wb") as handle:
            handle.write(data)
            handle.flush()
            os.fsync(handle.fileno())
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise
    return tmp


def _sync_dir(folder: Path) -> None:
    # Makes the renames themselves durable; not every platform lets a folder be opened.
    with contextlib.suppress(OSError):
        fd = os.open(folder, os.O_RDONLY)
        try:
            os.fsync(fd)
        finally:
            os.close(fd)


def write_atomic(path: str | Path, data: bytes) -> Path:
    """Write ``data`` to ``path`` through a temporary file in the same folder and a rename
    (:func:`taskwrench.io.atomic_write`), then sync the folder so the rename is durable too."""
    p = atomic_write(path, data)
    _sync_dir(p.parent)
    return p


def write_pair_atomic(data_path: Path, data: bytes, sidecar: Path, sidecar_data: bytes) -> None:
    """Write a data file and its sidecar so that a reader never takes one for the other's.

    Both are staged first; then the sidecar (which records the data's digest) is renamed into
    place, then the data. Killed in between, the folder holds the new sidecar and the old data
    (or none), which the digest check on load refuses.
    """
    staged_data = _stage(data_path, data)
    try:
        staged_side = _stage(sidecar, sidecar_data)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(staged_data)
        raise
    try:
        os.replace(staged_side, sidecar)
        os.replace(staged_data, data_path)
    except BaseException:
        for tmp in (staged_side, staged_data):
            with contextlib.suppress(OSError):
                os.unlink(tmp)
        raise
    _sync_dir(data_path.parent)


def check_output(
    out: str | Path,
    inputs: Iterable[str | Path] = (),
    *,
    force: bool = False,
    companions: Iterable[Path] = (),
    option: str = "--out",
) -> Path:
    """Refuse an output that would overwrite an input or, without ``force``, any existing file.

    Parameters
    ----------
    out : path
        The output file.
    inputs : paths
        Files the command reads. The output (and its companions) may never be one of them,
        compared by device and inode, so a hard link or a symlink to an input is caught too.
    force : bool
        Allow replacing an existing output (never an input).
    companions : paths
        Files written along with ``out`` (its sidecar), checked the same way.
    option : str
        The option name used in the error messages.

    Returns
    -------
    Path
        ``out``.
    """
    p = Path(out)
    targets = [p, *companions]
    for target in targets:
        if target.is_dir():
            raise ValueError(f"{option}: expected a file name, got the folder {target}")
        for item in inputs:
            if same_file(target, item):
                raise ValueError(
                    f"{option}: {target} is the input {item} (same file); choose another name "
                    "(inputs are never modified)"
                )
    if not force:
        for target in targets:
            if target.exists() or target.is_symlink():
                raise ValueError(
                    f"{option}: {target} exists; pass --force to replace it, or choose another name"
                )
    if not p.parent.is_dir():
        raise ValueError(f"{option}: the folder {p.parent} does not exist")
    if not os.access(p.parent, os.W_OK | os.X_OK):
        raise ValueError(f"{option}: cannot write in the folder {p.parent}")
    return p
