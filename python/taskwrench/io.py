"""Plain file formats shared by the package: contact sets (JSON or CSV) and wrench tables (CSV).

Readers refuse bad files with a ValueError that names the file, the line and the problem, and
never modify the file they read.
"""

from __future__ import annotations

import csv
import json
import math
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from taskwrench import _core

__all__ = ["WRENCH_COLUMNS", "load_contacts", "read_wrench_csv", "save_contacts"]

WRENCH_COLUMNS = ("fx", "fy", "fz", "tx", "ty", "tz")


def _check_file(path: str | Path, what: str) -> Path:
    p = Path(path)
    if not p.is_file():
        raise ValueError(f"{what}: no such file: {p}")
    if p.stat().st_size == 0:
        raise ValueError(f"{what}: {p} is empty")
    return p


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
    with p.open(newline="") as handle:
        rows = [
            (n, row)
            for n, row in enumerate(csv.reader(handle), start=1)
            if row and not row[0].lstrip().startswith("#")
        ]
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
            doc = json.loads(p.read_text())
        except json.JSONDecodeError as error:
            raise ValueError(f"contacts file: {p} is not valid JSON: {error}") from None
        if not isinstance(doc, dict) or "points" not in doc or "normals" not in doc:
            raise ValueError(f"contacts file: {p}: expected an object with 'points' and 'normals'")
        try:
            return _core.Contacts(
                np.asarray(doc["points"], dtype=float),
                np.asarray(doc["normals"], dtype=float),
                np.asarray(doc.get("friction", 1.0), dtype=float),
            )
        except (TypeError, ValueError) as error:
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
    Path(path).write_text(json.dumps(doc, indent=1) + "\n")
