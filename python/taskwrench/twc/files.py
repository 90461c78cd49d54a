"""Task wrench cluster files: CSV with a JSON sidecar, or NPZ.

* CSV: header ``fx,fy,fz,tx,ty,tz`` and optional ``t`` (s), ``weight``, ``label``
  (demonstration index); metadata in a JSON sidecar ``<file>.json`` (e.g. ``writing.csv.json``).
* NPZ: the same arrays plus the metadata as a JSON string; no sidecar.

Values are written with ``repr`` (shortest exact form), so a save/load round trip is bit-exact.
Writes are atomic (:func:`taskwrench.io.atomic_write`). A CSV and its sidecar are written by
:func:`taskwrench.io.write_with_sidecar`: the sidecar records the CSV's size and SHA-256
(``data``); on load a sidecar whose ``data`` do not match the CSV is refused, so an interrupted
write can never pass an old sidecar off as the new data's (or the reverse). Sidecars without
``data`` (hand-written ones) are read as they are.
"""

from __future__ import annotations

import io
import json
import math
import zipfile
from pathlib import Path
from typing import Any

import numpy as np

from taskwrench._text import check_file, load_json, read_csv_columns
from taskwrench.io import atomic_write, check_sidecar_data, write_with_sidecar
from taskwrench.twc.frames import convert_units

__all__ = ["read_twc_csv", "read_twc_csv_si", "read_twc_npz", "save_twc", "sidecar_path"]

_COMPONENTS = ("fx", "fy", "fz", "tx", "ty", "tz")
_OPTIONAL = ("t", "weight", "label")
WHAT = "task wrench cluster file"
_MAX_NPZ_BYTES = 2**30


def sidecar_path(path: str | Path) -> Path:
    """The JSON metadata sidecar of a CSV cluster file: ``<path>.json``."""
    p = Path(path)
    return p.with_name(p.name + ".json")


# ---------------------------------------------------------------------------------- writing
def _csv_bytes(twc: Any) -> bytes:
    columns = list(_COMPONENTS)
    data = [twc.wrenches[:, j] for j in range(6)]
    if twc.timestamps is not None:
        columns.insert(0, "t")
        data.insert(0, twc.timestamps)
    if twc.weights is not None:
        columns.append("weight")
        data.append(twc.weights)
    if twc.labels is not None:
        columns.append("label")
        data.append(twc.labels)
    # repr of a Python float is the shortest string that reads back to the same double.
    cells = [
        [str(v) for v in d.tolist()]
        if d.dtype.kind == "i"
        else [repr(float(v)) for v in d.tolist()]
        for d in data
    ]
    lines = [",".join(columns)]
    lines.extend(",".join(row) for row in zip(*cells))
    return ("\n".join(lines) + "\n").encode()


def save_twc(twc: Any, path: str | Path) -> Path:
    """Write ``twc`` to ``.csv`` (plus the sidecar) or ``.npz``, chosen by the suffix, atomically.

    ``twc`` is a :class:`~taskwrench.twc.cluster.TaskWrenchCluster` (not imported here: this
    module sits below the cluster module).

    Returns
    -------
    Path
        ``path``.
    """
    p = Path(path)
    suffix = p.suffix.lower()
    doc = twc.metadata.to_dict()
    if suffix == ".csv":
        write_with_sidecar(p, _csv_bytes(twc), sidecar_path(p), doc)
        return p
    if suffix == ".npz":
        arrays = {"wrenches": twc.wrenches, "metadata": np.array(json.dumps(doc))}
        for name in ("timestamps", "weights", "labels"):
            value = getattr(twc, name)
            if value is not None:
                arrays[name] = value
        buffer = io.BytesIO()
        np.savez(buffer, **arrays)
        return atomic_write(p, buffer.getvalue())
    raise ValueError(f"path: expected a .csv or .npz file name, got {p.name!r}")


# ---------------------------------------------------------------------------------- reading
def read_twc_csv(path: str | Path) -> tuple[dict[str, np.ndarray], dict[str, Any], Path]:
    """Columns and sidecar document of a CSV cluster file.

    Returns
    -------
    columns : dict of str to (N,) float
        The six components and whichever of ``t``, ``weight``, ``label`` are present.
    sidecar : dict
        The sidecar's JSON object (empty when there is none), without its ``data`` record.
    side : Path
        The sidecar's path.
    """
    p = check_file(path, WHAT)
    side = sidecar_path(p)
    doc: dict[str, Any] = {}
    if side.is_file():
        doc = load_json(side, "metadata sidecar")
        if not isinstance(doc, dict):
            raise ValueError(
                f"metadata sidecar: {side}: expected a JSON object, got {type(doc).__name__}"
            )
        record = doc.pop("data", None)
        if record is not None:
            check_sidecar_data(record, p, side)
    return read_csv_columns(p, _COMPONENTS, _OPTIONAL, WHAT), doc, side


def _check_member(archive: zipfile.ZipFile, name: str) -> None:
    # numpy allocates the array its header declares before reading the data, so a damaged
    # header could ask for terabytes: check it against the bytes the member really holds.
    info = archive.getinfo(name + ".npy")
    if info.file_size > _MAX_NPZ_BYTES:
        raise ValueError(f"array {name} unpacks to {info.file_size} bytes")
    with archive.open(info) as member:
        version = np.lib.format.read_magic(member)
        if version == (1, 0):
            shape, _, dtype = np.lib.format.read_array_header_1_0(member)
        elif version == (2, 0):
            shape, _, dtype = np.lib.format.read_array_header_2_0(member)
        else:
            raise ValueError(f"array {name}: npy format {version} is not supported")
    need = math.prod(shape) * dtype.itemsize
    if need > info.file_size:
        raise ValueError(
            f"array {name} declares shape {shape} of {dtype} ({need} bytes) but holds "
            f"{info.file_size} bytes"
        )


def read_twc_npz(path: str | Path) -> tuple[dict[str, np.ndarray], dict[str, Any] | None]:
    """Arrays of an NPZ cluster and its metadata document (None when it has none)."""
    p = check_file(path, WHAT, _MAX_NPZ_BYTES)
    try:
        with p.open("rb") as handle, np.load(handle, allow_pickle=False) as npz:
            for name in npz.files:
                _check_member(npz.zip, name)
            arrays = {k: npz[k] for k in npz.files}
    except (OSError, ValueError, EOFError, KeyError, zipfile.BadZipFile) as error:
        raise ValueError(f"{WHAT}: {p} is not a readable NPZ: {error}") from None
    if "wrenches" not in arrays:
        raise ValueError(
            f"{WHAT}: {p}: expected an array 'wrenches', got {', '.join(sorted(arrays)) or 'none'}"
        )
    doc = None
    if "metadata" in arrays:
        meta = arrays.pop("metadata")
        if meta.dtype.kind != "U" or meta.ndim != 0:
            raise ValueError(f"{WHAT}: {p}: metadata: expected a JSON string, got {meta.dtype}")
        doc = load_json(p, f"metadata in {WHAT}", text=str(meta))
        if not isinstance(doc, dict):
            raise ValueError(f"{WHAT}: {p}: metadata: expected a JSON object")
        doc.pop("data", None)
    for name, arr in arrays.items():
        if arr.dtype.kind not in "iuf":
            raise ValueError(f"{WHAT}: {p}: array {name}: expected numbers, got dtype {arr.dtype}")
    return arrays, doc


def read_twc_csv_si(
    path: str | Path, force_unit: str | None = None, torque_unit: str | None = None
) -> tuple[np.ndarray, dict[str, np.ndarray], dict[str, Any], Path]:
    """The wrenches of a CSV cluster file in SI units, its columns, sidecar document and path.

    Parameters
    ----------
    path : path
    force_unit, torque_unit : str, optional
        Units of the file's values (default: the sidecar's, else N and N*m).

    Returns
    -------
    wrenches : (N, 6) float, N and N*m
    columns, sidecar, side
        As :func:`read_twc_csv` returns them.
    """
    p = Path(path)
    cols, doc, side = read_twc_csv(p)
    f_unit = force_unit or doc.get("force_unit", "N")
    t_unit = torque_unit or doc.get("torque_unit", "N*m")
    w = np.column_stack([cols[c] for c in _COMPONENTS])
    if (f_unit, t_unit) != ("N", "N*m"):
        w = convert_units(w, f_unit, t_unit)
    return w, cols, doc, side
