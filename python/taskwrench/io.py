"""Plain file formats shared by the package: contact sets (JSON or CSV) and wrench tables (CSV),
and the rules every output follows.

Readers refuse bad files with a ValueError that names the file, the line and the problem, and
never modify the file they read.

Outputs are written atomically: to a temporary file in the target's folder, flushed to disk, then
renamed into place (:func:`atomic_write`, :func:`atomic_output`), so a reader sees the old file or
the new one, never a truncated one, and a failed write leaves the old file as it was. A data file
and its sidecar are written by :func:`write_with_sidecar`: the sidecar records the data's SHA-256,
so a pair that a crash left half-replaced is detected (:func:`sidecar_matches`) instead of read
wrongly. :func:`check_output` and :func:`check_output_dir` refuse, before any work starts, an
existing output without ``force`` and, always, an output that is one of the inputs (same device
and inode, so hard links and symlinks count too).
"""

from __future__ import annotations

import contextlib
import csv
import hashlib
import io
import json
import math
import os
import tempfile
from collections.abc import Iterable, Iterator, Sequence
from pathlib import Path
from typing import IO, Any

import numpy as np

from taskwrench import _core

__all__ = [
    "WRENCH_COLUMNS",
    "atomic_output",
    "atomic_write",
    "check_output",
    "check_output_dir",
    "load_contacts",
    "read_wrench_csv",
    "same_file",
    "save_contacts",
    "sidecar_matches",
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


def check_output(
    path: str | Path,
    *,
    force: bool = False,
    inputs: Iterable[str | Path] = (),
    what: str = "output",
) -> Path:
    """Refuse an output path before any work is done.

    Parameters
    ----------
    path : path
        The file to be written.
    force : bool
        Allow replacing an existing file.
    inputs : iterable of paths
        Files the command reads; the output may never be one of them, even with ``force``.
    what : str
        How messages name the output (e.g. ``"--out"``).

    Returns
    -------
    Path

    Raises
    ------
    ValueError
        The output is one of the inputs, is a directory, its folder does not exist, or it exists
        and ``force`` is false.
    """
    p = Path(path)
    for source in inputs:
        if same_file(p, source):
            raise ValueError(
                f"{what}: {p} is the input file {source} (same device and inode); "
                "expected a different output file"
            )
    if p.is_dir():
        raise ValueError(f"{what}: expected a file, got the directory {p}")
    parent = p.parent if str(p.parent) else Path(".")
    if not parent.is_dir():
        raise ValueError(f"{what}: expected an existing folder for {p}, got no folder {parent}")
    if (p.exists() or p.is_symlink()) and not force:
        raise ValueError(f"{what}: {p} exists; pass --force to replace it")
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
    for source in inputs:
        if same_file(p, source):
            raise ValueError(f"{what}: {p} is the input {source}; expected a different folder")
    if p.exists() and not p.is_dir():
        raise ValueError(f"{what}: expected a folder, got the existing file {p}")
    if p.is_dir() and any(p.iterdir()) and not force:
        raise ValueError(f"{what}: folder {p} is not empty; pass --force to write into it")
    return p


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
    folder = target.parent if str(target.parent) else Path(".")
    fd, temp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".tmp", dir=folder)
    try:
        umask = os.umask(0)
        os.umask(umask)
        os.fchmod(fd, 0o666 & ~umask)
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


def atomic_write(path: str | Path, data: str | bytes) -> Path:
    """Write text (UTF-8) or bytes to ``path`` atomically (see :func:`atomic_output`)."""
    with atomic_output(path, "wb" if isinstance(data, bytes) else "w") as handle:
        handle.write(data)
    return Path(path)


def _sha256(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()


def _write_temporary(target: Path, raw: bytes) -> str:
    """A synced temporary copy of ``raw`` beside ``target``; the caller renames or removes it."""
    folder = target.parent if str(target.parent) else Path(".")
    fd, temp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".tmp", dir=folder)
    try:
        umask = os.umask(0)
        os.umask(umask)
        os.fchmod(fd, 0o666 & ~umask)
        view = memoryview(raw)
        while view:
            view = view[os.write(fd, view) :]
        os.fsync(fd)
    except BaseException:
        os.close(fd)
        with contextlib.suppress(OSError):
            os.unlink(temp)
        raise
    os.close(fd)
    return temp


def write_with_sidecar(
    data_path: str | Path, data: str | bytes, sidecar_path: str | Path, sidecar: dict[str, Any]
) -> tuple[Path, Path]:
    """Write a data file and its JSON sidecar so that they can never silently disagree.

    The sidecar gets a ``data_sha256`` member (the data's SHA-256). Both are written in full to
    temporary files first; only then are the data and then the sidecar renamed into place. A
    crash between the two renames leaves a new data file beside an old sidecar whose hash no
    longer matches, which :func:`sidecar_matches` reports; a crash before leaves both old files.

    Returns
    -------
    (Path, Path)
        The data file and the sidecar.
    """
    raw = data.encode("utf-8") if isinstance(data, str) else data
    doc = dict(sidecar)
    doc["data_sha256"] = _sha256(raw)
    text = (json.dumps(doc, indent=1, allow_nan=False) + "\n").encode("utf-8")
    data_target, side_target = Path(data_path), Path(sidecar_path)
    temps: list[str] = []
    try:
        temps.append(_write_temporary(data_target, raw))
        temps.append(_write_temporary(side_target, text))
        os.replace(temps[0], data_target)
        os.replace(temps[1], side_target)
    except BaseException:
        for t in temps:
            with contextlib.suppress(OSError):
                os.unlink(t)
        raise
    return data_target, side_target


def sidecar_matches(data_path: str | Path, sidecar: dict[str, Any]) -> bool:
    """Whether a sidecar describes this data file (True when it records no hash)."""
    digest = sidecar.get("data_sha256")
    if digest is None:
        return True
    return _sha256(Path(data_path).read_bytes()) == digest


# --- inputs -----------------------------------------------------------------------------------


def _check_file(path: str | Path, what: str) -> Path:
    p = Path(path)
    if not p.is_file():
        raise ValueError(f"{what}: no such file: {p}")
    if p.stat().st_size == 0:
        raise ValueError(f"{what}: {p} is empty")
    return p


def _read_text(p: Path, what: str) -> str:
    """The file's text as UTF-8 (a BOM is dropped), or ValueError naming the file and line."""
    try:
        raw = p.read_bytes()
    except OSError as error:
        raise ValueError(f"{what}: {p}: cannot be read: {error.strerror}") from None
    try:
        return raw.decode("utf-8-sig")
    except UnicodeDecodeError as error:
        line = raw[: error.start].count(b"\n") + 1
        raise ValueError(
            f"{what}: {p} line {line}: expected UTF-8 text, got the byte "
            f"0x{raw[error.start]:02x} that is not"
        ) from None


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
        Missing file, empty file, missing column, a non-numeric cell or a non-finite value,
        naming the file and the line.
    """
    p = _check_file(path, what)
    text = _read_text(p, what)
    rows = []
    reader = csv.reader(io.StringIO(text, newline=""))
    try:
        for row in reader:
            if row and not row[0].lstrip().startswith("#"):
                rows.append((reader.line_num, row))
    except csv.Error as error:
        raise ValueError(
            f"{what}: {p} line {reader.line_num + 1}: not valid CSV: {error}"
        ) from None
    if not rows:
        raise ValueError(f"{what}: {p} has no header line")
    header_line, header = rows[0]
    names = [h.strip().lower() for h in header]
    missing = [c for c in required if c not in names]
    if missing:
        raise ValueError(
            f"{what}: {p} line {header_line}: missing column(s) {', '.join(missing)}; "
            f"expected a header with {', '.join(required)}, got {', '.join(names)}"
        )
    wanted = [c for c in list(required) + list(optional) if c in names]
    index = {c: names.index(c) for c in wanted}
    data = {c: [] for c in wanted}
    for line, row in rows[1:]:
        if len(row) != len(names):
            raise ValueError(
                f"{what}: {p} line {line}: expected {len(names)} cells, got {len(row)}"
            )
        for c in wanted:
            cell = row[index[c]].strip()
            try:
                value = float(cell)
            except ValueError:
                raise ValueError(
                    f"{what}: {p} line {line}: column {c}: expected a number, got {cell!r}"
                ) from None
            if not math.isfinite(value):
                raise ValueError(
                    f"{what}: {p} line {line}: column {c}: expected a finite number, got {cell}"
                )
            data[c].append(value)
    if not rows[1:]:
        raise ValueError(f"{what}: {p} has a header but no data rows")
    return {c: np.asarray(v, dtype=float) for c, v in data.items()}


def load_contacts(path: str | Path) -> _core.Contacts:
    """Load a contact set.

    JSON: ``{"points": [[x, y, z], ...], "normals": [[...], ...], "friction": 1.0 or [...]}``
    (metres, inward normals). CSV: header ``px,py,pz,nx,ny,nz`` and optional ``mu``.

    Returns
    -------
    Contacts
    """
    p = _check_file(path, "contacts file")
    if p.suffix.lower() == ".json":
        try:
            doc = json.loads(_read_text(p, "contacts file"))
        except json.JSONDecodeError as error:
            raise ValueError(f"contacts file: {p} is not valid JSON: {error}") from None
        except RecursionError:
            raise ValueError(
                f"contacts file: {p}: expected JSON nested a few levels deep, got "
                "deeper than Python can parse"
            ) from None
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
