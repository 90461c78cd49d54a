"""F/T sensor calibrations: from raw sensor output (counts, gauge voltages) to forces and torques.

A calibration is a 6 x 6 matrix C and an offset o (6,), so that a raw reading r (6,) gives the
wrench ``w = C r + o`` in the calibration's units. Files come as vendors ship them:

* a CSV or text file of six rows of six numbers (the matrix) or seven (the matrix, then the
  offset as a last column), separated by commas, semicolons or spaces; ``#`` starts a comment,
  and one header line of names may come first;
* ATI's calibration XML (``FT12345.cal``): ``<Calibration ForceUnits=".." TorqueUnits="..">``
  holding one ``<Axis Name="Fx" values="c1 c2 c3 c4 c5 c6"/>`` per output axis (Fx, Fy, Fz, Tx,
  Ty, Tz), which map the six gauge readings to that axis.

A sensor that reports counts with one scale for forces and one for torques (``counts per N``,
``counts per N*m``) needs no file: :func:`scale_calibration` builds the diagonal calibration.
"""

from __future__ import annotations

import math
import re
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from taskwrench._text import read_text
from taskwrench.twc.arrays import as_wrench_array
from taskwrench.twc.frames import unit_factor

__all__ = ["Calibration", "read_calibration", "scale_calibration"]

_WHAT = "calibration file"
_MAX_BYTES = 1 << 20  # a calibration is a few hundred bytes; a megabyte is not one
_AXES = ("Fx", "Fy", "Fz", "Tx", "Ty", "Tz")
_SPLIT = re.compile(r"[,;\s]+")


@dataclass(frozen=True)
class Calibration:
    """A linear calibration ``w = matrix @ r + offset`` of raw 6-axis readings.

    Attributes
    ----------
    matrix : (6, 6) float
        Rows give fx, fy, fz (in ``force_unit`` per raw unit) and tx, ty, tz (in ``torque_unit``).
    offset : (6,) float
        Added after the matrix, in the output units.
    force_unit, torque_unit : str
        Units of the calibrated values (see :func:`taskwrench.twc.frames.unit_factor`).
    source : str
        The file it was read from, or how it was made.
    """

    matrix: np.ndarray
    offset: np.ndarray = field(default_factory=lambda: np.zeros(6))
    force_unit: str = "N"
    torque_unit: str = "N*m"
    source: str = ""

    def __post_init__(self) -> None:
        m = np.array(self.matrix, dtype=float)
        o = np.array(self.offset, dtype=float)
        if m.shape != (6, 6) or not np.all(np.isfinite(m)):
            raise ValueError(f"matrix: expected a finite (6, 6) matrix, got shape {m.shape}")
        if o.shape != (6,) or not np.all(np.isfinite(o)):
            raise ValueError(f"offset: expected 6 finite numbers, got shape {o.shape}")
        unit_factor(self.force_unit, "force")
        unit_factor(self.torque_unit, "torque")
        m.setflags(write=False)
        o.setflags(write=False)
        object.__setattr__(self, "matrix", m)
        object.__setattr__(self, "offset", o)

    def apply(self, raw: Any) -> np.ndarray:
        """Calibrated wrenches, (N, 6) -> (N, 6), in ``force_unit`` and ``torque_unit``."""
        r = as_wrench_array(raw, "raw")
        return r @ self.matrix.T + self.offset

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready record (what a cluster's history keeps)."""
        return {
            "matrix": self.matrix.tolist(),
            "offset": self.offset.tolist(),
            "force_unit": self.force_unit,
            "torque_unit": self.torque_unit,
            "source": self.source,
        }


def scale_calibration(force_scale: float, torque_scale: float) -> Calibration:
    """The calibration of a sensor that reports counts: ``force_scale`` counts per N and
    ``torque_scale`` counts per N*m (a diagonal matrix).

    Raises
    ------
    ValueError
        A scale that is not a finite number > 0 (named ``force_scale`` / ``torque_scale``).
    """
    scales = []
    for name, value in (("force_scale", force_scale), ("torque_scale", torque_scale)):
        try:
            v = float(value)
        except (TypeError, ValueError):
            raise ValueError(f"{name}: expected counts per unit > 0, got {value!r}") from None
        if not math.isfinite(v) or v <= 0:
            raise ValueError(f"{name}: expected counts per unit > 0, got {value!r}")
        scales.append(v)
    diag = np.array([1 / scales[0]] * 3 + [1 / scales[1]] * 3)
    return Calibration(
        np.diag(diag),
        source=f"counts: {scales[0]:g} per N, {scales[1]:g} per N*m",
    )


def read_calibration(path: str | Path) -> Calibration:
    """Read a calibration file: a 6 x 6 or 6 x 7 table (CSV or text), or ATI's XML.

    Parameters
    ----------
    path : path
        ``.xml`` / ``.cal`` files, or any file whose first character is ``<``, are read as ATI
        calibration XML; anything else as a table (see the module docstring).

    Returns
    -------
    Calibration
        Table files give N and N*m; the XML's ``ForceUnits`` / ``TorqueUnits`` are kept.

    Raises
    ------
    ValueError
        Naming the file and the line or element: not six rows, rows of another width, a cell
        that is not a finite number, a singular matrix, XML that does not parse, has a DTD,
        misses an axis or names unknown units.
    """
    p = Path(path)
    text = read_text(p, _WHAT, _MAX_BYTES)
    if p.suffix.lower() in (".xml", ".cal") or text.lstrip().startswith("<"):
        cal = _read_ati_xml(text, p)
    else:
        cal = _read_table(text, p)
    if np.linalg.matrix_rank(cal.matrix) < 6:
        raise ValueError(
            f"{_WHAT}: {p}: the matrix is singular (rank {np.linalg.matrix_rank(cal.matrix)}); "
            "expected six independent rows"
        )
    return cal


def _read_table(text: str, p: Path) -> Calibration:
    rows: list[list[float]] = []
    header_seen = False
    for number, line in enumerate(text.splitlines(), start=1):
        content = line.split("#", 1)[0].strip()
        if not content:
            continue
        cells = [c for c in _SPLIT.split(content) if c]
        try:
            values = [float(c) for c in cells]
        except ValueError:
            if not rows and not header_seen and not any(_is_number(c) for c in cells):
                header_seen = True  # one line of column names may come first
                continue
            bad = next(c for c in cells if not _is_number(c))
            raise ValueError(
                f"{_WHAT}: {p} line {number}: expected numbers, got {bad[:40]!r}"
            ) from None
        if not all(math.isfinite(v) for v in values):
            raise ValueError(f"{_WHAT}: {p} line {number}: expected finite numbers")
        if len(values) not in (6, 7):
            raise ValueError(
                f"{_WHAT}: {p} line {number}: expected 6 numbers (a matrix row) or 7 (a row "
                f"and its offset), got {len(values)}"
            )
        if rows and len(values) != len(rows[0]):
            raise ValueError(
                f"{_WHAT}: {p} line {number}: expected {len(rows[0])} numbers like the first "
                f"row, got {len(values)}"
            )
        rows.append(values)
        if len(rows) > 6:
            raise ValueError(f"{_WHAT}: {p} line {number}: expected 6 rows, got more")
    if len(rows) != 6:
        raise ValueError(f"{_WHAT}: {p}: expected 6 rows of 6 or 7 numbers, got {len(rows)}")
    table = np.array(rows)
    offset = table[:, 6] if table.shape[1] == 7 else np.zeros(6)
    return Calibration(table[:, :6], offset, source=str(p))


def _is_number(cell: str) -> bool:
    try:
        float(cell)
    except ValueError:
        return False
    return True


def _read_ati_xml(text: str, p: Path) -> Calibration:
    # No DTD at all: entity expansion is how an XML file exhausts memory.
    if "<!DOCTYPE" in text or "<!ENTITY" in text:
        raise ValueError(f"{_WHAT}: {p}: expected XML without a DTD or entities")
    try:
        root = ET.fromstring(text)
    except ET.ParseError as error:
        raise ValueError(f"{_WHAT}: {p}: not well-formed XML: {error}") from None
    cal = root if root.tag == "Calibration" else root.find(".//Calibration")
    if cal is None:
        raise ValueError(f"{_WHAT}: {p}: expected a <Calibration> element (ATI format)")
    units = {}
    for kind, attr, default in (("force", "ForceUnits", "N"), ("torque", "TorqueUnits", "N*m")):
        unit = cal.get(attr, default).strip()
        try:
            unit_factor(unit, kind)
        except ValueError as error:
            raise ValueError(f"{_WHAT}: {p}: <Calibration {attr}>: {error}") from None
        units[kind] = unit
    axes: dict[str, list[float]] = {}
    for axis in cal.iter("Axis"):
        name = (axis.get("Name") or "").strip()
        if name not in _AXES:
            continue  # gauge temperature axes and such
        if name in axes:
            raise ValueError(f"{_WHAT}: {p}: <Axis Name={name!r}> appears twice")
        cells = [c for c in _SPLIT.split(axis.get("values", "")) if c]
        try:
            values = [float(c) for c in cells]
        except ValueError:
            raise ValueError(
                f"{_WHAT}: {p}: <Axis Name={name!r}>: values: expected numbers"
            ) from None
        if len(values) != 6 or not all(math.isfinite(v) for v in values):
            raise ValueError(
                f"{_WHAT}: {p}: <Axis Name={name!r}>: values: expected 6 finite numbers, got "
                f"{len(values)}"
            )
        axes[name] = values
    missing = [a for a in _AXES if a not in axes]
    if missing:
        raise ValueError(
            f"{_WHAT}: {p}: expected an <Axis> for each of {', '.join(_AXES)}, got none for "
            f"{', '.join(missing)}"
        )
    matrix = np.array([axes[a] for a in _AXES])
    return Calibration(
        matrix, force_unit=units["force"], torque_unit=units["torque"], source=str(p)
    )
