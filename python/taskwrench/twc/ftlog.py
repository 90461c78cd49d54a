"""From a 6-axis force/torque sensor log on an instrumented tool to a task wrench cluster.

The sensor sits between the handle and the working part of the tool (paper Fig. 4). It reports
the load the working part puts on it, which is exactly the disturbance of eq. 7 on that part:
contact wrench plus weight plus inertia (``sensor_sign=+1``). A sensor that reports the
opposite (the wrench it applies to the tool) takes ``sensor_sign=-1``.

Pipeline (:func:`ft_to_twc`)
---------------------------
1. units to SI;
2. sensor frame to object frame by the wrench adjoint, torques about the reference point;
3. bias (tare) from an unloaded window: the mean reading there, less the weight the model
   predicts at the window's poses when a mass model is given (so taring with the tool mounted
   does not remove the weight);
4. gravity: ``"kept"`` (eq. 7's w_n stays in) or ``"removed"`` (the paper's "compensated for by
   object gravity"; needs the mass, the COM and the orientation series).
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from taskwrench.io import WRENCH_COLUMNS, read_wrench_csv
from taskwrench.twc.cluster import TaskWrenchCluster, TWCMetadata, as_wrench_array
from taskwrench.twc.frames import (
    STANDARD_GRAVITY,
    as_rotation_matrices,
    check_rotation,
    convert_units,
    gravity_wrench,
    shift_reference,
    transform_wrenches,
    unit_factor,
)

__all__ = ["QUATERNION_COLUMNS", "ft_to_twc", "read_ft_log"]

QUATERNION_COLUMNS = ("qx", "qy", "qz", "qw")


def read_ft_log(path: str | Path) -> dict[str, Any]:
    """Read an F/T log CSV.

    Parameters
    ----------
    path : path
        Header with ``fx,fy,fz,tx,ty,tz`` (sensor units, sensor frame), optional ``t`` (s) and
        optional object orientation ``qx,qy,qz,qw`` (object-to-world, scalar last).

    Returns
    -------
    dict
        ``wrenches`` (N, 6) as read (no unit conversion), ``timestamps`` (N,) or None,
        ``orientations`` (N, 4) or None.

    Raises
    ------
    ValueError
        Missing file or column, empty file, a non-numeric cell or NaN (with the line number),
        an incomplete quaternion.
    """
    cols = read_wrench_csv(
        path, required=WRENCH_COLUMNS, optional=("t",) + QUATERNION_COLUMNS, what="F/T log"
    )
    present = [c for c in QUATERNION_COLUMNS if c in cols]
    if present and len(present) != 4:
        missing = [c for c in QUATERNION_COLUMNS if c not in cols]
        raise ValueError(
            f"F/T log: {path}: orientation columns incomplete: missing "
            f"{', '.join(missing)} (expected all of qx,qy,qz,qw or none)"
        )
    return {
        "wrenches": np.column_stack([cols[c] for c in WRENCH_COLUMNS]),
        "timestamps": cols.get("t"),
        "orientations": np.column_stack([cols[c] for c in QUATERNION_COLUMNS]) if present else None,
    }


def ft_to_twc(
    wrenches: Any,
    *,
    timestamps: Any = None,
    force_unit: str = "N",
    torque_unit: str = "N*m",
    sensor_rotation: Any = None,
    sensor_translation: Sequence[float] = (0.0, 0.0, 0.0),
    sensor_sign: int = 1,
    reference_point: Sequence[float] | None = None,
    bias_window: Any = None,
    mass: float | None = None,
    com: Sequence[float] | None = None,
    orientations: Any = None,
    gravity: str = "kept",
    g: float = STANDARD_GRAVITY,
    gravity_direction: Sequence[float] = (0.0, 0.0, -1.0),
    metadata: TWCMetadata | dict[str, Any] | None = None,
    **meta: Any,
) -> TaskWrenchCluster:
    """Turn raw F/T sensor readings into a task wrench cluster in the object frame.

    Parameters
    ----------
    wrenches : (N, 6) float
        Readings [fx..tz] in the sensor frame, about the sensor origin, in the given units.
    timestamps : (N,) float, s, optional
        Needed for a ``bias_window`` given in seconds; sets the sample rate.
    force_unit, torque_unit : str
        N, mN, lbf; N*m, N*mm, lbf*in.
    sensor_rotation : (3, 3) float, optional
        R_OS, the sensor's axes in the object frame (default identity). Must be a rotation.
    sensor_translation : (3,) float, m
        The sensor origin in the object frame.
    sensor_sign : +1 or -1
        +1: readings are the load on the sensor (the disturbance); -1: the opposite.
    reference_point : (3,) float, m, optional
        Torque reference in the object frame (default ``com``, else the object origin).
    bias_window : slice, (t0, t1) or (N,) bool, optional
        Unloaded samples for the tare: a slice of sample indices, a time interval in seconds
        (needs ``timestamps``), or a mask.
    mass : float, kg, optional
        Mass carried by the sensor (the working part). With ``com`` and ``orientations`` it
        gives the weight model used by the tare and by ``gravity="removed"``.
    com : (3,) float, m, optional
        Its centre of mass in the object frame.
    orientations : (N, 3, 3) or (N, 4), optional
        Object-to-world orientation per sample (quaternions x, y, z, w).
    gravity : "kept" or "removed"
        Keep the weight in the disturbances (eq. 7) or compensate it.
    g, gravity_direction
        Gravity magnitude (m/s^2) and world direction.
    metadata, **meta
        Metadata of the result (task, object, source...).

    Returns
    -------
    TaskWrenchCluster
        ``metadata.gravity`` is "included", "removed", or "tared" (bias window without a mass
        model: the weight at the tare pose was subtracted along with the offset). The
        parameters are recorded in ``metadata.history``.
    """
    raw = as_wrench_array(wrenches, "wrenches")
    n = raw.shape[0]
    if gravity not in ("kept", "removed"):
        raise ValueError(f"gravity: expected 'kept' or 'removed', got {gravity!r}")
    if sensor_sign not in (1, -1):
        raise ValueError(f"sensor_sign: expected +1 or -1, got {sensor_sign!r}")
    unit_factor(force_unit, "force")
    unit_factor(torque_unit, "torque")
    R_os = (
        np.eye(3) if sensor_rotation is None else check_rotation(sensor_rotation, "sensor_rotation")
    )
    if R_os.ndim != 2:
        raise ValueError(f"sensor_rotation: expected one (3, 3) matrix, got shape {R_os.shape}")
    p_os = np.asarray(sensor_translation, dtype=float)
    if p_os.shape != (3,) or not np.all(np.isfinite(p_os)):
        raise ValueError(
            f"sensor_translation: expected 3 finite numbers (m), got {sensor_translation!r}"
        )
    t = None
    if timestamps is not None:
        t = np.asarray(timestamps, dtype=float)
        if t.shape != (n,) or not np.all(np.isfinite(t)):
            raise ValueError(f"timestamps: expected ({n},) finite times (s), got shape {t.shape}")
    have_model = mass is not None
    if have_model and (com is None or orientations is None):
        raise ValueError(
            "mass: a gravity model needs com and orientations too, got "
            f"com={'given' if com is not None else None}, "
            f"orientations={'given' if orientations is not None else None}"
        )
    if gravity == "removed" and not have_model:
        raise ValueError("gravity: 'removed' needs mass, com and orientations, got no mass")
    c = np.zeros(3)
    if reference_point is not None:
        c = np.asarray(reference_point, dtype=float)
    elif com is not None:
        c = np.asarray(com, dtype=float)

    # 1-2: SI, object frame, about the reference point.
    w = sensor_sign * convert_units(raw, force_unit, torque_unit)
    w = shift_reference(transform_wrenches(w, R_os, p_os), np.zeros(3), c)

    weight = None
    if have_model:
        R = as_rotation_matrices(orientations, "orientations", n)
        if R.shape[0] != n:
            R = np.broadcast_to(R, (n, 3, 3))
        weight = gravity_wrench(R, mass, com, c, g=g, gravity_direction=gravity_direction)

    # 3: tare. The offset is constant in the sensor frame, hence also after the fixed adjoint.
    bias = np.zeros(6)
    if bias_window is not None:
        mask = _window_mask(bias_window, n, t)
        residual = w[mask] - (weight[mask] if weight is not None else 0.0)
        bias = residual.mean(axis=0)
        w = w - bias

    # 4: gravity.
    if gravity == "removed":
        w = w - weight
        state = "removed"
    elif bias_window is not None and weight is None:
        state = "tared"
    else:
        state = "included"

    if isinstance(metadata, dict):
        metadata = TWCMetadata.from_dict(metadata)
    metadata = (metadata or TWCMetadata()).copy()
    metadata.history.append(
        {
            "step": "ft_to_twc",
            "force_unit": force_unit,
            "torque_unit": torque_unit,
            "sensor_rotation": R_os.tolist(),
            "sensor_translation": p_os.tolist(),
            "sensor_sign": sensor_sign,
            "bias": bias.tolist(),
            "bias_window": _describe_window(bias_window),
            "mass": mass,
            "com": None if com is None else list(map(float, com)),
            "gravity": gravity,
            "g": g,
        }
    )
    fields = {"reference_point": tuple(c), "gravity": state}
    if t is not None and n > 1 and "sample_rate" not in meta and metadata.sample_rate is None:
        dt = np.median(np.diff(t))
        if dt > 0:
            fields["sample_rate"] = float(1.0 / dt)
    fields.update(meta)
    return TaskWrenchCluster(w, timestamps=t, metadata=metadata, **fields)


def _window_mask(window: Any, n: int, t: np.ndarray | None) -> np.ndarray:
    if isinstance(window, slice):
        mask = np.zeros(n, dtype=bool)
        mask[window] = True
    else:
        arr = np.asarray(window)
        if arr.dtype == bool:
            if arr.shape != (n,):
                raise ValueError(f"bias_window: expected a ({n},) mask, got shape {arr.shape}")
            mask = arr.copy()
        elif arr.shape == (2,):
            if t is None:
                raise ValueError("bias_window: a (t0, t1) interval in seconds needs timestamps")
            t0, t1 = float(arr[0]), float(arr[1])
            if not t0 <= t1:
                raise ValueError(f"bias_window: expected t0 <= t1, got ({t0}, {t1})")
            mask = (t >= t0) & (t <= t1)
        else:
            raise ValueError(
                "bias_window: expected a slice, a (t0, t1) interval in seconds or a "
                f"boolean mask, got {window!r}"
            )
    if not mask.any():
        raise ValueError(
            f"bias_window: expected at least one sample in the window, got none "
            f"({_describe_window(window)})"
        )
    return mask


def _describe_window(window: Any) -> Any:
    if window is None:
        return None
    if isinstance(window, slice):
        return {"slice": [window.start, window.stop, window.step]}
    arr = np.asarray(window)
    if arr.dtype == bool:
        return {"mask_samples": int(arr.sum())}
    return {"seconds": [float(v) for v in arr.ravel()]}
