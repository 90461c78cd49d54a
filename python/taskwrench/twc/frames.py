"""Frames, units and the non-contact wrench (paper eq. 7).

Conventions
-----------
* A pose (R, p) of frame A in frame B: R = R_BA has A's axes as columns in B, p is A's origin in
  B. A wrench [f, tau] in A about A's origin is, in B about B's origin (the wrench adjoint)::

      f_B = R f_A,    tau_B = R tau_A + p x (R f_A)

* Orientation series are object-to-world rotations R_WO, as (N, 3, 3) matrices, (N, 4) unit
  quaternions (w, x, y, z), scalar first (the project's one order, :mod:`taskwrench._quaternion`),
  or a scipy Rotation.
* The non-contact wrench w_n of eq. 7 is the gravity plus the d'Alembert (inertial) wrench: the
  grasp has to supply m a - m g, so the *disturbance* is m g - m a, and about the COM
  -(I alpha + omega x I omega).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np
from scipy.spatial.transform import Rotation

from taskwrench._quaternion import to_rotation
from taskwrench.twc.arrays import as_wrench_array

__all__ = [
    "FORCE_UNITS",
    "RAW_UNIT_WORDS",
    "STANDARD_GRAVITY",
    "TORQUE_UNITS",
    "angular_velocity_from_orientations",
    "as_rotation_matrices",
    "check_rotation",
    "convert_units",
    "gravity_wrench",
    "invert_pose",
    "noncontact_wrench",
    "shift_reference",
    "transform_wrenches",
    "unit_factor",
    "wrench_from_contact_forces",
]

#: Standard gravity g, m/s^2 (CGPM 1901).
STANDARD_GRAVITY = 9.80665
_LBF = 4.4482216152605  # N per pound-force (exact by definition of the international pound)
_INCH = 0.0254  # m

#: Force unit -> factor to N. Keys are case-sensitive on purpose: mN is not MN.
#: kgf is the kilogram-force, standard gravity times 1 kg (exact).
FORCE_UNITS = {"N": 1.0, "mN": 1e-3, "kN": 1e3, "lbf": _LBF, "kgf": STANDARD_GRAVITY}
#: Torque unit -> factor to N*m.
TORQUE_UNITS = {
    "N*m": 1.0,
    "N*mm": 1e-3,
    "kN*m": 1e3,
    "lbf*in": _LBF * _INCH,
    "kgf*m": STANDARD_GRAVITY,
    "kgf*cm": STANDARD_GRAVITY * 1e-2,
}
_ALIASES = {
    "Nm": "N*m",
    "N.m": "N*m",
    "N-m": "N*m",
    "N m": "N*m",
    "Nmm": "N*mm",
    "N.mm": "N*mm",
    "N-mm": "N*mm",
    "N mm": "N*mm",
    "mN*m": "N*mm",
    "lbf-in": "lbf*in",
    "lbf.in": "lbf*in",
    "in*lbf": "lbf*in",
    "in-lbf": "lbf*in",
    "lbfin": "lbf*in",
    "lbf in": "lbf*in",
    "kNm": "kN*m",
    "kN.m": "kN*m",
    "kN-m": "kN*m",
    "kN m": "kN*m",
    "kp": "kgf",
    "kgf.m": "kgf*m",
    "kgf-m": "kgf*m",
    "kgfm": "kgf*m",
    "kgf.cm": "kgf*cm",
    "kgf-cm": "kgf*cm",
    "kgfcm": "kgf*cm",
}
#: Words that mean raw sensor output rather than a unit.
RAW_UNIT_WORDS = {"counts", "count", "raw", "adc", "gauge", "gauges", "v", "volts", "mv"}


def unit_factor(unit: str, kind: str) -> float:
    """Factor that converts a value in ``unit`` to SI.

    Parameters
    ----------
    unit : str
        Force: N, mN, kN, lbf, kgf. Torque: N*m, N*mm, kN*m, lbf*in, kgf*m, kgf*cm (and spellings
        such as Nm, N.mm, in-lbf).
    kind : "force" or "torque"
    """
    table = {"force": FORCE_UNITS, "torque": TORQUE_UNITS}.get(kind)
    if table is None:
        raise ValueError(f"kind: expected 'force' or 'torque', got {kind!r}")
    key = _ALIASES.get(str(unit).strip(), str(unit).strip())
    if key not in table:
        raw = ""
        if key.lower() in RAW_UNIT_WORDS:
            raw = (
                "; raw sensor output is converted by its calibration, not a unit: give "
                "--calibration FILE, or --force-scale and --torque-scale (counts per N and "
                "per N*m)"
            )
        raise ValueError(f"{kind}_unit: expected one of {', '.join(table)}, got {unit!r}{raw}")
    return table[key]


def convert_units(wrenches: Any, force_unit: str = "N", torque_unit: str = "N*m") -> np.ndarray:
    """Wrenches given in ``force_unit`` / ``torque_unit``, in SI (N, ``N*m``). (N, 6) -> (N, 6)."""
    w = _wrenches(wrenches)
    out = w.copy()
    out[:, :3] *= unit_factor(force_unit, "force")
    out[:, 3:] *= unit_factor(torque_unit, "torque")
    return out


def check_rotation(rotation: Any, name: str = "rotation", atol: float = 1e-6) -> np.ndarray:
    """Check that ``rotation`` is a proper rotation matrix, or a stack of them.

    Parameters
    ----------
    rotation : (3, 3) or (N, 3, 3) float
    atol : float
        Tolerance on R^T R = I and det R = 1.

    Returns
    -------
    ndarray, the same shape, float

    Raises
    ------
    ValueError
        Wrong shape, non-finite, not orthonormal, or a reflection (det -1).
    """
    try:
        R = np.asarray(rotation, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{name}: expected a 3x3 rotation matrix, got {rotation!r}") from None
    if R.shape[-2:] != (3, 3) or R.ndim not in (2, 3):
        raise ValueError(f"{name}: expected shape (3, 3) or (N, 3, 3), got {R.shape}")
    if not np.all(np.isfinite(R)):
        raise ValueError(f"{name}: expected finite entries, got NaN or inf")
    stack = R.reshape(-1, 3, 3)
    err = np.abs(np.einsum("nji,njk->nik", stack, stack) - np.eye(3)).max(axis=(1, 2))
    det = np.linalg.det(stack)
    bad = np.flatnonzero((err > atol) | (np.abs(det - 1.0) > atol))
    if bad.size:
        i = int(bad[0])
        where = f" (matrix {i})" if R.ndim == 3 else ""
        raise ValueError(
            f"{name}: expected a rotation (R^T R = I, det R = +1){where}, got "
            f"|R^T R - I| = {err[i]:.3g} and det R = {det[i]:.6g}"
        )
    return R


def as_rotation_matrices(
    orientations: Any, name: str = "orientations", n: int | None = None
) -> np.ndarray:
    """(N, 3, 3) rotation matrices from matrices, (w, x, y, z) quaternions or a scipy Rotation.

    Quaternions are normalised when their norm is within 1e-3 of 1 (tracker round-off); further
    off, they are refused (:func:`taskwrench._quaternion.as_wxyz`).
    """
    if isinstance(orientations, Rotation):
        R = orientations.as_matrix().reshape(-1, 3, 3)
    else:
        try:
            arr = np.asarray(orientations, dtype=float)
        except (TypeError, ValueError):
            raise ValueError(
                f"{name}: expected (N, 3, 3) matrices or (N, 4) quaternions, got "
                f"{type(orientations).__name__}"
            ) from None
        if arr.ndim == 2 and arr.shape[1] == 4:
            R = to_rotation(arr, name).as_matrix().reshape(-1, 3, 3)
        elif arr.ndim in (2, 3) and arr.shape[-2:] == (3, 3):
            R = check_rotation(arr, name).reshape(-1, 3, 3)
        else:
            raise ValueError(
                f"{name}: expected (N, 3, 3) matrices or (N, 4) quaternions "
                f"(w, x, y, z), got shape {arr.shape}"
            )
    if n is not None and R.shape[0] not in (1, n):
        raise ValueError(f"{name}: expected {n} orientations (one per sample), got {R.shape[0]}")
    return R


def invert_pose(rotation: Any, translation: Sequence[float]) -> tuple[np.ndarray, np.ndarray]:
    """The pose of B in A given the pose (R, p) of A in B: (R^T, -R^T p)."""
    R = check_rotation(rotation)
    p = _vector(translation, "translation")
    return R.T.copy(), -R.T @ p


def transform_wrenches(
    wrenches: Any, rotation: Any, translation: Sequence[float] = (0.0, 0.0, 0.0)
) -> np.ndarray:
    """Carry wrenches from frame A to frame B by the wrench adjoint.

    Parameters
    ----------
    wrenches : (N, 6) float
        In A, torques about A's origin.
    rotation : (3, 3) or (N, 3, 3) float
        R_BA (A's axes in B); a stack gives one pose per sample.
    translation : (3,) or (N, 3) float, m
        A's origin in B.

    Returns
    -------
    (N, 6) float
        In B, torques about B's origin: f_B = R f_A, tau_B = R tau_A + p x f_B.
    """
    w = _wrenches(wrenches)
    R = check_rotation(rotation)
    p = np.asarray(translation, dtype=float)
    if p.shape not in ((3,), (w.shape[0], 3)) or not np.all(np.isfinite(p)):
        raise ValueError(
            f"translation: expected 3 finite numbers or ({w.shape[0]}, 3), got shape {p.shape}"
        )
    if R.ndim == 3:
        if R.shape[0] != w.shape[0]:
            raise ValueError(f"rotation: expected {w.shape[0]} matrices, got {R.shape[0]}")
        f = np.einsum("nij,nj->ni", R, w[:, :3])
        tau = np.einsum("nij,nj->ni", R, w[:, 3:])
    else:
        f = w[:, :3] @ R.T
        tau = w[:, 3:] @ R.T
    return np.column_stack([f, tau + np.cross(p, f)])


def shift_reference(wrenches: Any, old: Sequence[float], new: Sequence[float]) -> np.ndarray:
    """Move the torque reference point: tau_new = tau_old + (old - new) x f. (N, 6) -> (N, 6)."""
    w = _wrenches(wrenches)
    d = _vector(old, "old") - _vector(new, "new")
    out = w.copy()
    out[:, 3:] += np.cross(d, w[:, :3])
    return out


def wrench_from_contact_forces(
    points: Any, forces: Any, reference_point: Sequence[float] = (0.0, 0.0, 0.0)
) -> np.ndarray:
    """The contact wrench w_c of eq. 7: [f, (p - c) x f].

    Parameters
    ----------
    points : (N, 3) float, m
        Points of application.
    forces : (N, 3) float, N
        Forces the environment applies there.
    reference_point : (3,) float, m
        c, the torque reference (the COM).

    Returns
    -------
    (N, 6) float, N and N*m
    """
    p = _rows3(points, "points")
    f = _rows3(forces, "forces")
    if p.shape != f.shape:
        raise ValueError(f"forces: expected shape {p.shape} like points, got {f.shape}")
    c = _vector(reference_point, "reference_point")
    return np.column_stack([f, np.cross(p - c, f)])


def gravity_wrench(
    orientations: Any,
    mass: float,
    com: Sequence[float] = (0.0, 0.0, 0.0),
    reference_point: Sequence[float] | None = None,
    g: float = STANDARD_GRAVITY,
    gravity_direction: Sequence[float] = (0.0, 0.0, -1.0),
) -> np.ndarray:
    """The weight of the object as a disturbance in the object frame (part of w_n, eq. 7).

    Parameters
    ----------
    orientations : (N, 3, 3) or (N, 4)
        R_WO, object-to-world.
    mass : float, kg
    com : (3,) float, m
        Centre of mass in the object frame.
    reference_point : (3,) float, m, optional
        Torque reference (default the COM, where the weight has zero torque).
    g : float, m/s^2
    gravity_direction : (3,) float
        Direction of gravity in the world (normalised; default -z).

    Returns
    -------
    (N, 6) float: f = m g R^T d, tau = (com - c) x f.
    """
    R = as_rotation_matrices(orientations)
    m = _positive(mass, "mass")
    gw = _positive(g, "g") * _unit(gravity_direction, "gravity_direction")
    com_v = _vector(com, "com")
    c = com_v if reference_point is None else _vector(reference_point, "reference_point")
    f = m * np.einsum("nji,j->ni", R, gw)
    return np.column_stack([f, np.cross(com_v - c, f)])


def angular_velocity_from_orientations(orientations: Any, timestamps: Any) -> np.ndarray:
    """Body-frame angular velocity (rad/s) from an orientation series, by finite differences.

    omega_i = log(R_{i-1}^T R_{i+1}) / (t_{i+1} - t_{i-1}) inside, one-sided at the ends: exact for
    a constant body rate. (N, 3, 3) or (N, 4), (N,) s -> (N, 3).
    """
    R = as_rotation_matrices(orientations)
    t = _times(timestamps, R.shape[0], minimum=2)
    rot = Rotation.from_matrix(R)
    lo = np.concatenate([[0], np.arange(R.shape[0] - 2), [R.shape[0] - 2]])
    hi = np.concatenate([[1], np.arange(2, R.shape[0]), [R.shape[0] - 1]])
    step = (rot[lo].inv() * rot[hi]).as_rotvec()
    return step / (t[hi] - t[lo])[:, None]


def noncontact_wrench(
    orientations: Any,
    mass: float,
    com: Sequence[float] = (0.0, 0.0, 0.0),
    reference_point: Sequence[float] | None = None,
    *,
    timestamps: Any = None,
    positions: Any = None,
    accelerations: Any = None,
    inertia: Any = None,
    angular_velocity: Any = None,
    angular_acceleration: Any = None,
    g: float = STANDARD_GRAVITY,
    gravity_direction: Sequence[float] = (0.0, 0.0, -1.0),
) -> np.ndarray:
    """The non-contact disturbance w_n of eq. 7 along a pose series, in the object frame.

    w_n = [m R^T (g d - a), (com - c) x f - (I alpha + omega x I omega)]: gravity, the inertial
    force -m a, and (when ``inertia`` is given) the rotational d'Alembert torque about the COM.

    Parameters
    ----------
    orientations : (N, 3, 3) or (N, 4)
        R_WO, object-to-world.
    mass : float, kg
    com : (3,) float, m
        COM in the object frame.
    reference_point : (3,) float, m, optional
        Torque reference (default the COM).
    timestamps : (N,) float, s, optional
        Needed to differentiate ``positions`` or the orientations.
    positions : (N, 3) float, m, optional
        World positions of the COM; differentiated twice (second-order, exact for a quadratic
        path) when ``accelerations`` is not given.
    accelerations : (N, 3) float, m/s^2, optional
        World COM accelerations. With neither this nor ``positions``, the object is taken as
        not accelerating (gravity only).
    inertia : (3, 3) float, kg*m^2, optional
        Inertia about the COM in object axes. When given, the rotational term is added.
    angular_velocity, angular_acceleration : (N, 3) float, rad/s and rad/s^2, optional
        Body-frame rates. Default: from the orientation series (and the rate's derivative).
    g, gravity_direction
        As for :func:`gravity_wrench`.

    Returns
    -------
    (N, 6) float, N and N*m
    """
    R = as_rotation_matrices(orientations)
    n = R.shape[0]
    m = _positive(mass, "mass")
    com_v = _vector(com, "com")
    c = com_v if reference_point is None else _vector(reference_point, "reference_point")
    gw = _positive(g, "g") * _unit(gravity_direction, "gravity_direction")
    t = None if timestamps is None else _times(timestamps, n)
    if accelerations is not None:
        a = _rows3(accelerations, "accelerations", n)
    elif positions is not None:
        if t is None:
            raise ValueError("timestamps: expected (N,) times to differentiate positions, got None")
        x = _rows3(positions, "positions", n)
        if n < 3:
            raise ValueError(f"positions: expected at least 3 samples to differentiate, got {n}")
        v = np.gradient(x, t, axis=0, edge_order=2)
        a = np.gradient(v, t, axis=0, edge_order=2)
    else:
        a = np.zeros((n, 3))
    f = m * np.einsum("nji,nj->ni", R, gw[None, :] - a)
    tau = np.cross(com_v - c, f)
    if inertia is not None:
        inertia_m = np.asarray(inertia, dtype=float)
        if (
            inertia_m.shape != (3, 3)
            or not np.all(np.isfinite(inertia_m))
            or not np.allclose(inertia_m, inertia_m.T)
        ):
            raise ValueError(
                f"inertia: expected a symmetric 3x3 matrix (kg*m^2), got "
                f"{inertia_m.tolist() if inertia_m.size == 9 else inertia_m.shape}"
            )
        if angular_velocity is not None:
            omega = _rows3(angular_velocity, "angular_velocity", n)
        else:
            if t is None:
                raise ValueError(
                    "timestamps: expected (N,) times to get the angular velocity "
                    "from the orientations, got None"
                )
            omega = angular_velocity_from_orientations(R, t)
        if angular_acceleration is not None:
            alpha = _rows3(angular_acceleration, "angular_acceleration", n)
        elif n >= 2 and t is not None:
            alpha = np.gradient(omega, t, axis=0, edge_order=1)
        elif n == 1:
            alpha = np.zeros((1, 3))
        else:
            raise ValueError(
                "timestamps: expected (N,) times to differentiate the angular "
                "velocity, got None (or pass angular_acceleration)"
            )
        i_omega = omega @ inertia_m.T
        tau = tau - (alpha @ inertia_m.T + np.cross(omega, i_omega))
    return np.column_stack([f, tau])


# ---------------------------------------------------------------------- checks
def _wrenches(wrenches: Any) -> np.ndarray:
    return as_wrench_array(wrenches)


def _vector(value: Any, name: str) -> np.ndarray:
    try:
        v = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{name}: expected 3 numbers, got {value!r}") from None
    if v.shape != (3,) or not np.all(np.isfinite(v)):
        raise ValueError(f"{name}: expected 3 finite numbers, got {value!r}")
    return v


def _unit(value: Any, name: str) -> np.ndarray:
    v = _vector(value, name)
    norm = np.linalg.norm(v)
    if norm == 0:
        raise ValueError(f"{name}: expected a non-zero direction, got {value!r}")
    return v / norm


def _rows3(value: Any, name: str, n: int | None = None) -> np.ndarray:
    try:
        v = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{name}: expected an (N, 3) array of numbers") from None
    if v.ndim != 2 or v.shape[1] != 3 or v.shape[0] < 1 or (n is not None and v.shape[0] != n):
        want = f"({n}, 3)" if n is not None else "(N >= 1, 3)"
        raise ValueError(f"{name}: expected shape {want}, got {v.shape}")
    if not np.all(np.isfinite(v)):
        raise ValueError(f"{name}: expected finite values, got NaN or inf")
    return v


def _positive(value: Any, name: str) -> float:
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name}: expected a number > 0, got {value!r}") from None
    if not math.isfinite(x) or x <= 0:
        raise ValueError(f"{name}: expected a number > 0, got {value!r}")
    return x


def _times(value: Any, n: int, minimum: int = 1) -> np.ndarray:
    try:
        t = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ValueError("timestamps: expected (N,) numbers (s)") from None
    if t.shape != (n,) or n < minimum:
        raise ValueError(f"timestamps: expected shape ({n},) with N >= {minimum}, got {t.shape}")
    if not np.all(np.isfinite(t)) or np.any(np.diff(t) <= 0):
        raise ValueError("timestamps: expected finite, strictly increasing times (s)")
    return t
