"""Quaternions at the boundary: the one place that converts them.

The project's one order is **(w, x, y, z), scalar first** (MuJoCo's, Eigen's constructor's, the
native demonstration recorder's). A single orientation may be given as a (4,) (w, x, y, z) array
or a :class:`scipy.spatial.transform.Rotation`; a series as an (N, 4) array or a Rotation of N.
External data is read by name and converted here at its parser: F/T log columns ``qx, qy, qz,
qw`` and ROS ``geometry_msgs/Quaternion`` fields (x, y, z, w) go through :func:`from_xyzw`.
scipy stores quaternions scalar last; :func:`to_rotation` and :func:`from_rotation` are the
only crossings (``scalar_first=True`` where the installed scipy has it, else a reordering:
the same numbers).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from scipy.spatial.transform import Rotation

__all__ = ["UNIT_TOLERANCE", "as_wxyz", "from_rotation", "from_xyzw", "to_rotation"]

#: Largest | |q| - 1 | accepted: measured quaternions carry 4 to 6 printed digits, so they are
#: normalised within this; further off they are refused (they are not rotations).
UNIT_TOLERANCE = 1e-3

_XYZW_TO_WXYZ = [3, 0, 1, 2]
_WXYZ_TO_XYZW = [1, 2, 3, 0]


def from_rotation(rotation: Rotation) -> np.ndarray:
    """(4,) or (N, 4) (w, x, y, z) unit quaternions of a scipy Rotation (scipy's own values,
    not renormalised)."""
    try:
        return rotation.as_quat(scalar_first=True)
    except TypeError:  # scipy < 1.14 has no scalar_first
        return rotation.as_quat()[..., _XYZW_TO_WXYZ]


def to_rotation(wxyz: Any, name: str = "orientation") -> Rotation:
    """A scipy Rotation of (4,) or (N, 4) (w, x, y, z) quaternions (checked as
    :func:`as_wxyz`), or the Rotation itself."""
    if isinstance(wxyz, Rotation):
        return wxyz
    q = as_wxyz(wxyz, name)
    try:
        return Rotation.from_quat(q, scalar_first=True)
    except TypeError:  # scipy < 1.14
        return Rotation.from_quat(q[..., _WXYZ_TO_XYZW])


def as_wxyz(value: Any, name: str = "orientation", *, series: bool | None = None) -> np.ndarray:
    """Unit (w, x, y, z) quaternions from an array or a scipy Rotation.

    Parameters
    ----------
    value : (4,) or (N, 4) float (w, x, y, z), or scipy Rotation
        An array's norm must be within :data:`UNIT_TOLERANCE` of 1; it is divided by its norm.
        A Rotation's quaternions are taken as scipy holds them (already unit).
    name : str
        The argument's name, for messages.
    series : bool, optional
        True: expect (N, 4) (a single Rotation or (4,) becomes one row); False: expect one
        orientation, (4,); None: either.

    Returns
    -------
    (4,) or (N, 4) float, (w, x, y, z)

    Raises
    ------
    ValueError
        Naming ``name``: not numbers, the wrong shape, NaN or inf, or a norm off 1.
    """
    if isinstance(value, Rotation):
        q = from_rotation(value)
    else:
        try:
            q = np.asarray(value, dtype=float)
        except (TypeError, ValueError):
            raise ValueError(
                f"{name}: expected a (w, x, y, z) quaternion or a scipy Rotation, got "
                f"{type(value).__name__}"
            ) from None
        if q.shape[-1:] != (4,) or q.ndim not in (1, 2):
            raise ValueError(
                f"{name}: expected shape (4,) or (N, 4) (w, x, y, z) or a scipy Rotation, "
                f"got shape {q.shape}"
            )
        rows = q.reshape(-1, 4)
        if not np.all(np.isfinite(rows)):
            row = int(np.flatnonzero(~np.isfinite(rows).all(axis=1))[0])
            at = f" at row {row}" if q.ndim == 2 else ""
            raise ValueError(f"{name}: expected finite quaternions, got NaN or inf{at}")
        norm = np.linalg.norm(rows, axis=1)
        bad = np.flatnonzero(np.abs(norm - 1.0) > UNIT_TOLERANCE)
        if bad.size:
            i = int(bad[0])
            at = f" at row {i}" if q.ndim == 2 else ""
            what = "unit quaternions" if q.ndim == 2 else "a unit quaternion"
            raise ValueError(
                f"{name}: expected {what}, |q| within {UNIT_TOLERANCE} of 1, got "
                f"|q| = {norm[i]:.6g}{at}"
            )
        q = (rows / norm[:, None]).reshape(q.shape)
    if series is True and q.ndim == 1:
        q = q[None, :]
    elif series is False and q.ndim != 1:
        raise ValueError(
            f"{name}: expected one orientation, (4,) (w, x, y, z) or a single Rotation, "
            f"got {q.shape[0]}"
        )
    return q


def from_xyzw(xyzw: Any) -> np.ndarray:
    """Reorder scalar-last (x, y, z, w) values, as external formats name them, to (w, x, y, z).
    (4,) or (N, 4) -> the same shape; values are not checked here (:func:`as_wxyz` does)."""
    return np.asarray(xyzw, dtype=float)[..., _XYZW_TO_WXYZ]
