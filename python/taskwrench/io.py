"""Plain file formats shared by the package: contact sets (JSON or CSV) and wrench tables (CSV),
and the rules every output follows.

Readers refuse bad files with a ValueError that names the file, the line and the problem, and
never modify the file they read.

Outputs are written atomically: to a temporary file in the target's folder, flushed to disk, then
renamed into place and the folder synced (:func:`atomic_write`, :func:`atomic_output`,
:func:`save_figure`), so a
reader sees the old file or the new one, never a truncated one, and a failed write leaves the old
file as it was. A data file and its JSON sidecar are written by :func:`write_with_sidecar`: the
sidecar records the data's name, size and SHA-256 and is renamed into place first, so a pair that
a crash left half-replaced is refused on load (:func:`check_sidecar_data`) instead of read
wrongly. :func:`check_output` and :func:`check_output_dir` refuse, before any work starts, an
existing output without ``force`` and, always, an output that is one of the inputs (same device
and inode, so hard links and symlinks count too).
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import os
import tempfile
from collections.abc import Iterable, Iterator, Sequence
from pathlib import Path
from typing import IO, Any

import numpy as np

from taskwrench import _core
from taskwrench._text import check_file, load_json, read_csv_columns

__all__ = [
    "WRENCH_COLUMNS",
    "atomic_output",
    "atomic_write",
    "check_output",
    "check_output_dir",
    "check_sidecar_data",
    "load_contacts",
    "read_wrench_csv",
    "same_file",
    "save_contacts",
    "save_figure",
    "write_with_sidecar",
]

WRENCH_COLUMNS = ("fx", "fy", "fz", "tx", "ty", "tz")


# --- outputs ----------------------------------------------------------------------------------


def same_file(a: str | Path, b: str | Path) -> bool:
    """Whether two paths name one file: the same (device, inode) after following symlinks.

    A hard link or a symlink to the input is the input. Paths that do not exist are not the same.
    """
    try:
        sa, sb = os.stat(a), os.stat(b)
    except OSError:
        return False
    return (sa.st_dev, sa.st_ino) == (sb.st_dev, sb.st_ino)


def _refuse_inputs(target: Path, inputs: Iterable[str | Path], what: str, expected: str) -> None:
    for source in inputs:
        if same_file(target, source):
            raise ValueError(
                f"{what}: {target} is the input {source} (same device and inode); "
                f"expected a different {expected} (inputs are never modified)"
            )


def _folder(path: Path) -> Path:
    return path.parent if str(path.parent) else Path(".")


def check_output(
    path: str | Path,
    inputs: Iterable[str | Path] = (),
    *,
    force: bool = False,
    companions: Iterable[str | Path] = (),
    what: str = "output",
) -> Path:
    """Refuse an output path before any work is done.

    Parameters
    ----------
    path : path
        The file to be written.
    inputs : iterable of paths
        Files the command reads; neither the output nor its companions may be one of them, even
        with ``force`` (compared by device and inode, so a hard link or a symlink counts).
    force : bool
        Allow replacing existing files (never an input).
    companions : iterable of paths
        Files written along with ``path`` (its sidecar, the other files of one run), checked
        the same way.
    what : str
        How messages name the output (e.g. ``"--out"``).

    Returns
    -------
    Path
        ``path``.

    Raises
    ------
    ValueError
        The output or a companion is one of the inputs, is a directory, or exists and ``force``
        is false; or the output's folder does not exist or cannot be written in.
    """
    p = Path(path)
    inputs = list(inputs)
    targets = [p, *(Path(c) for c in companions)]
    for target in targets:
        _refuse_inputs(target, inputs, what, "output file")
        if target.is_dir():
            raise ValueError(f"{what}: expected a file, got the directory {target}")
    if not force:
        for target in targets:
            if target.exists() or target.is_symlink():
                raise ValueError(
                    f"{what}: {target} exists; pass --force to replace it, or choose another name"
                )
    parent = _folder(p)
    if not parent.is_dir():
        raise ValueError(f"{what}: the folder {parent} does not exist (no folder for {p.name})")
    if not os.access(parent, os.W_OK | os.X_OK):
        raise ValueError(f"{what}: expected a folder to write {p.name} in, got {parent} read-only")
    return p


def check_output_dir(
    path: str | Path,
    *,
    force: bool = False,
    inputs: Iterable[str | Path] = (),
    what: str = "--out",
) -> Path:
    """Refuse an output folder before any work is done: a non-empty folder needs ``force``.

    Raises
    ------
    ValueError
        The path is a file, is an input, or is a non-empty folder and ``force`` is false.
    """
    p = Path(path)
    _refuse_inputs(p, inputs, what, "folder")
    if p.exists() and not p.is_dir():
        raise ValueError(f"{what}: expected a folder, got the existing file {p}")
    if p.is_dir() and any(p.iterdir()) and not force:
        raise ValueError(f"{what}: folder {p} is not empty; pass --force to write into it")
    return p


def _temporary_beside(target: Path) -> tuple[int, str]:
    """An open temporary file in ``target``'s folder (same file system: the rename is atomic),
    with the permissions a plain ``open`` would give ``target``."""
    fd, temp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".tmp", dir=_folder(target))
    try:
        umask = os.umask(0)
        os.umask(umask)
        os.fchmod(fd, 0o666 & ~umask)
    except BaseException:
        os.close(fd)
        with contextlib.suppress(OSError):
            os.unlink(temp)
        raise
    return fd, temp


def _sync_folder(folder: Path) -> None:
    # Makes the renames themselves durable; not every platform lets a folder be opened.
    with contextlib.suppress(OSError):
        fd = os.open(folder, os.O_RDONLY)
        try:
            os.fsync(fd)
        finally:
            os.close(fd)


@contextlib.contextmanager
def atomic_output(path: str | Path, mode: str = "w", **open_args: Any) -> Iterator[IO[Any]]:
    """Open a temporary file beside ``path``; on a clean exit it is synced and renamed onto it.

    On an exception (or Ctrl-C) the temporary file is removed and ``path`` is left as it was.
    The new file gets the permissions a plain ``open`` would give it.

    Parameters
    ----------
    path : path
        The final file.
    mode : {"w", "wb"}
        Text or binary.
    **open_args
        Passed to :func:`open` (``encoding``, ``newline``).
    """
    if mode not in ("w", "wb"):
        raise ValueError(f"mode: expected 'w' or 'wb', got {mode!r}")
    target = Path(path)
    fd, temp = _temporary_beside(target)
    try:
        if "b" not in mode:
            open_args.setdefault("encoding", "utf-8")
        with os.fdopen(fd, mode, **open_args) as handle:
            fd = -1
            yield handle
            handle.flush()
            os.fsync(handle.fileno())
        os.replace(temp, target)
    except BaseException:
        if fd >= 0:
            os.close(fd)
        with contextlib.suppress(OSError):
            os.unlink(temp)
        raise
    _sync_folder(_folder(target))


def atomic_write(path: str | Path, data: str | bytes) -> Path:
    """Write text (UTF-8) or bytes to ``path`` atomically (see :func:`atomic_output`)."""
    with atomic_output(path, "wb" if isinstance(data, bytes) else "w") as handle:
        handle.write(data)
    return Path(path)


def save_figure(fig: Any, path: str | Path, *, dpi: float | None = None) -> Path:
    """Save a matplotlib figure atomically (see :func:`atomic_output`), so an interrupted save
    never leaves a truncated picture.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
    path : path
        The picture; its suffix gives the format (``.png`` when it has none).
    dpi : float, optional
        Dots per inch (default: matplotlib's ``savefig.dpi``).

    Returns
    -------
    Path
    """
    out = Path(path)
    with atomic_output(out, "wb") as handle:
        fig.savefig(handle, format=out.suffix.lstrip(".").lower() or "png", dpi=dpi)
    return out


def _stage(target: Path, raw: bytes) -> str:
    """A synced temporary copy of ``raw`` beside ``target``; the caller renames or removes it."""
    fd, temp = _temporary_beside(target)
    try:
        with os.fdopen(fd, "wb") as handle:
            handle.write(raw)
            handle.flush()
            os.fsync(handle.fileno())
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(temp)
        raise
    return temp


def write_with_sidecar(
    data_path: str | Path, data: str | bytes, sidecar_path: str | Path, sidecar: dict[str, Any]
) -> tuple[Path, Path]:
    """Write a data file and its JSON sidecar so that a reader never takes one for the other's.

    The sidecar gets a ``data`` member, ``{"file": name, "bytes": size, "sha256": hex}``,
    replacing any the document had. Both files are written in full to temporary files first;
    then the sidecar is renamed into place, then the data. Killed in between, the folder holds
    the new sidecar beside the old data (or none), which :func:`check_sidecar_data` refuses; killed
    before, both old files.

    Parameters
    ----------
    data_path, sidecar_path : path
    data : str or bytes
        The data file's content (text as UTF-8).
    sidecar : dict
        The sidecar's JSON document (finite numbers only).

    Returns
    -------
    (Path, Path)
        The data file and the sidecar.
    """
    raw = data.encode("utf-8") if isinstance(data, str) else data
    data_target, side_target = Path(data_path), Path(sidecar_path)
    doc = dict(sidecar)
    doc["data"] = {
        "file": data_target.name,
        "bytes": len(raw),
        "sha256": hashlib.sha256(raw).hexdigest(),
    }
    text = (json.dumps(doc, indent=1, allow_nan=False) + "\n").encode("utf-8")
    staged = [_stage(data_target, raw)]
    try:
        staged.append(_stage(side_target, text))
        os.replace(staged[1], side_target)
        os.replace(staged[0], data_target)
    except BaseException:
        for temp in staged:
            with contextlib.suppress(OSError):
                os.unlink(temp)
        raise
    _sync_folder(_folder(data_target))
    return data_target, side_target


def check_sidecar_data(record: Any, data_path: str | Path, sidecar_path: str | Path) -> None:
    """Refuse a data file that is not the one its sidecar's ``data`` record describes.

    Parameters
    ----------
    record : object
        The sidecar's ``data`` member, as :func:`write_with_sidecar` writes it.
    data_path, sidecar_path : path
        The data file (read in chunks) and the sidecar (for messages).

    Raises
    ------
    ValueError
        The record is malformed, or the data's size or SHA-256 differ from it: the pair was not
        written together.
    """
    p, side = Path(data_path), Path(sidecar_path)
    if not isinstance(record, dict) or not isinstance(record.get("sha256"), str):
        raise ValueError(
            f"metadata sidecar: {side}: field data: expected {{'file', 'bytes', 'sha256'}}, "
            f"got {record!r:.80}"
        )
    sha = hashlib.sha256()
    size = 0
    with p.open("rb") as handle:
        for chunk in iter(lambda: handle.read(1 << 20), b""):
            sha.update(chunk)
            size += len(chunk)
    if record.get("bytes") != size or sha.hexdigest() != record["sha256"]:
        raise ValueError(
            f"metadata sidecar: {side} describes {record.get('bytes')} bytes of data with "
            f"another SHA-256 than {p} ({size} bytes): the pair was not written together "
            "(an interrupted write, or one of them edited); rewrite both, or delete the "
            "sidecar's 'data' field to accept the pair"
        )


# --- inputs -----------------------------------------------------------------------------------


def read_wrench_csv(
    path: str | Path,
    required: Sequence[str] = WRENCH_COLUMNS,
    optional: Sequence[str] = ("t", "weight"),
    what: str = "wrench file",
) -> dict[str, np.ndarray]:
    """Read a CSV table with a header line into float columns.

    Parameters
    ----------
    path : path
        CSV with a header naming the columns (any order; ``#`` lines are comments).
    required : sequence of str
        Columns that must be present (default the six wrench components).
    optional : sequence of str
        Columns read when present.

    Returns
    -------
    dict of str to (N,) float arrays
        One entry per column read.

    Raises
    ------
    ValueError
        Missing file, empty file, missing or repeated column, a non-numeric cell or a non-finite
        value, naming the file and the line.
    """
    return read_csv_columns(path, required, optional, what)


def load_contacts(path: str | Path) -> _core.Contacts:
    """Load a contact set.

    JSON: ``{"points": [[x, y, z], ...], "normals": [[...], ...], "friction": 1.0 or [...]}``
    (metres, inward normals). CSV: header ``px,py,pz,nx,ny,nz`` and optional ``mu``.

    Returns
    -------
    Contacts
    """
    p = check_file(path, "contacts file")
    if p.suffix.lower() == ".json":
        doc = load_json(p, "contacts file")
        if not isinstance(doc, dict) or "points" not in doc or "normals" not in doc:
            raise ValueError(f"contacts file: {p}: expected an object with 'points' and 'normals'")
        try:
            return _core.Contacts(
                np.asarray(doc["points"], dtype=float),
                np.asarray(doc["normals"], dtype=float),
                np.asarray(doc.get("friction", 1.0), dtype=float),
            )
        except (TypeError, ValueError, OverflowError, RecursionError) as error:
            raise ValueError(f"contacts file: {p}: {error}") from None
    cols = read_wrench_csv(
        p, required=("px", "py", "pz", "nx", "ny", "nz"), optional=("mu",), what="contacts file"
    )
    points = np.column_stack([cols["px"], cols["py"], cols["pz"]])
    normals = np.column_stack([cols["nx"], cols["ny"], cols["nz"]])
    try:
        return _core.Contacts(points, normals, cols.get("mu", 1.0))
    except ValueError as error:
        raise ValueError(f"contacts file: {p}: {error}") from None


def save_contacts(contacts: _core.Contacts, path: str | Path) -> None:
    """Write a contact set as JSON (the format :func:`load_contacts` reads)."""
    doc = {
        "points": np.asarray(contacts.points).tolist(),
        "normals": np.asarray(contacts.normals).tolist(),
        "friction": np.asarray(contacts.friction).tolist(),
    }
    atomic_write(path, json.dumps(doc, indent=1) + "\n")
