"""From a 6-axis force/torque sensor log on an instrumented tool to a task wrench cluster.

The sensor sits between the handle and the working part of the tool (paper Fig. 4). It reports
the load the working part puts on it, which is exactly the disturbance of eq. 7 on that part:
contact wrench plus weight plus inertia (``sensor_sign=+1``). A sensor that reports the
opposite (the wrench it applies to the tool) takes ``sensor_sign=-1``.

Reading (:func:`read_ft_log`)
----------------------------
Logs come as loggers write them: columns are found by name in many spellings, with units in
the headers (:mod:`taskwrench.twc.columns`), or mapped explicitly; rows whose wrench cells are
all empty are skipped (pose rows among them give the orientations, joined to the wrench rows by
the nearest time); a log without a time column takes a sample rate.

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

import math
from array import array
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
from scipy.spatial.transform import Rotation

from taskwrench._quaternion import as_wxyz, from_rotation, from_xyzw
from taskwrench._text import iter_csv_rows, parse_float
from taskwrench.twc.arrays import as_wrench_array, moved_rows, time_order
from taskwrench.twc.calibration import Calibration
from taskwrench.twc.cluster import TaskWrenchCluster, TWCMetadata
from taskwrench.twc.columns import (
    ORIENTATION_SETS,
    QUATERNION,
    WRENCH,
    ColumnMap,
    angle_unit,
    detect_columns,
    parse_column_map,
    time_unit,
    wrench_units,
)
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

__all__ = [
    "POSE_TOLERANCE_FACTOR",
    "QUATERNION_COLUMNS",
    "ft_to_twc",
    "RAW_FORCE_SUSPECT",
    "raw_count_warning",
    "read_ft_log",
]

QUATERNION_COLUMNS = QUATERNION
DEFAULT_POSE_TOLERANCE = 0.05  # s, when the pose stream has fewer than two rows to measure
#: The default pose tolerance is this many median intervals of the pose stream: a tracker that
#: drops out for up to twice that long (0.4 s at 100 Hz) still gives every wrench row a pose.
POSE_TOLERANCE_FACTOR = 20.0


def read_ft_log(
    path: str | Path,
    columns: str | Mapping[str, str] | None = None,
    *,
    rate: float | None = None,
    pose: str = "auto",
    pose_tolerance: float | None = None,
    allow_unsorted: bool = False,
    force_unit: str | None = None,
    torque_unit: str | None = None,
    raw: bool = False,
) -> dict[str, Any]:
    """Read an F/T log CSV as it comes from a logger.

    Parameters
    ----------
    path : path
        CSV with a header. Columns are recognised by name in many spellings and may carry a
        unit, ``Force X (N)``, ``torque_z [N*mm]`` (see :mod:`taskwrench.twc.columns`).
        Rows may be wrench rows (all six wrench cells filled) or, interleaved with them, pose
        rows (wrench cells empty, orientation cells filled).
    columns : "fx=COL,...,t=COL" or dict, optional
        Explicit roles for columns the names do not give (a header cell or a 1-based number).
    rate : float, Hz, optional
        Sample rate of a log without a time column: sample i is at i / rate seconds.
    pose : "auto", "quaternion", "rpy" or "none"
        Which orientation columns to use: quaternion (columns qx, qy, qz, qw, found by name) or
        fixed-axis roll-pitch-yaw (R = Rz(yaw) Ry(pitch) Rx(roll)). "auto" takes the one set
        present.
    pose_tolerance : float, s, optional
        A wrench row takes the orientation of the pose row nearest in time, if it is at most
        this far (default: :data:`POSE_TOLERANCE_FACTOR` times the median interval between
        pose rows).
    allow_unsorted : bool
        Sort rows by time instead of refusing a step back in time (``reordered`` says how many
        rows moved).
    force_unit, torque_unit : str, optional
        The units the values are in, overriding the header's (a header unit of another size
        gives a line in ``unit_notes``).
    raw : bool
        The values are raw sensor counts (a calibration or scale converts them): header units
        are not read.

    Returns
    -------
    dict
        ``wrenches`` (N, 6) as read (no unit conversion), ``timestamps`` (N,) s or None,
        ``orientations`` (N, 4) quaternions (w, x, y, z), scalar first (converted from the
        columns by name), or None, NaN rows where no pose row was
        near enough; ``unmatched_lines`` (lines of those wrench rows); ``force_unit`` and
        ``torque_unit`` (header or default, see ``unit_origin``); ``columns`` (a
        :class:`~taskwrench.twc.columns.ColumnMap`); ``skipped`` (rows without wrench cells) and
        ``pose_rows``; ``time_source``; ``lines`` (the file line of each wrench row);
        ``reordered`` (rows moved by ``allow_unsorted``); ``unit_notes``; and for the pose join
        ``pose_tolerance`` (s, the one used), ``pose_tolerance_source`` (how it was chosen),
        ``pose_gap_max`` (s, the pose stream's largest interval) and ``pose_tolerance_needed``
        (s, the smallest tolerance that joins every wrench row), None without pose rows.

    Raises
    ------
    ValueError
        Naming the file and the line or field: missing or undecodable file, no column for a
        wrench component, a column mapped twice, an unknown unit, a row with some wrench cells
        empty, a non-numeric cell, time that steps back, a time column and ``rate`` both, or
        pose rows without a time column.
    """
    p = Path(path)
    what = "F/T log"
    if pose_tolerance is not None:
        pose_tolerance = float(pose_tolerance)
        if not (math.isfinite(pose_tolerance) and pose_tolerance >= 0):
            raise ValueError(f"pose_tolerance: expected a time >= 0 (s), got {pose_tolerance}")
    rows = iter_csv_rows(p, what)
    first = next(rows, None)
    if first is None:
        raise ValueError(f"{what}: {p} has no header line")
    header_line, header = first
    where = f"{what}: {p} line {header_line}"
    cmap = detect_columns(header, parse_column_map(columns), where)
    if pose not in ("auto", "none", *ORIENTATION_SETS):
        raise ValueError(f"pose: expected auto, quaternion, rpy or none, got {pose!r}")
    present = {
        name: [r for r in roles if r in cmap.index] for name, roles in ORIENTATION_SETS.items()
    }
    for name, got in present.items():
        if got and len(got) != len(ORIENTATION_SETS[name]) and pose in ("auto", name):
            missing = [r for r in ORIENTATION_SETS[name] if r not in cmap.index]
            raise ValueError(
                f"{where}: orientation columns incomplete: {name} has {', '.join(got)} but no "
                f"{', '.join(missing)}; map them with --columns or pass --pose none"
            )
    if pose == "auto":
        full = [n for n, got in present.items() if len(got) == len(ORIENTATION_SETS[n])]
        if len(full) > 1:
            raise ValueError(
                f"{where}: both quaternion and roll-pitch-yaw columns; choose one with --pose"
            )
        convention = full[0] if full else None
    elif pose == "none":
        convention = None
    else:
        convention = pose
        if len(present[pose]) != len(ORIENTATION_SETS[pose]):
            raise ValueError(
                f"{where}: --pose {pose}: expected columns for "
                f"{', '.join(ORIENTATION_SETS[pose])}, got none; map them with --columns"
            )
    orient_roles = ORIENTATION_SETS[convention] if convention else ()
    has_time = "t" in cmap.index
    if rate is not None:
        rate = float(rate)
        if not math.isfinite(rate) or rate <= 0:
            raise ValueError(f"rate: expected a sample rate > 0 (Hz), got {rate}")
        if has_time:
            raise ValueError(
                f"rate: {p} has a time column ({cmap.header[cmap.index['t']]!r}); drop --rate, "
                "or map another column to t"
            )
    t_unit, t_factor = time_unit(cmap, where) if has_time else ("s", 1.0)
    a_unit, a_factor = angle_unit(cmap, where)
    unit_notes: list[str] = []
    force_unit, torque_unit, origin = wrench_units(
        cmap, force_unit, torque_unit, where, unit_notes, raw=raw
    )

    wrench_j = [cmap.index[c] for c in WRENCH]
    orient_j = [cmap.index[c] for c in orient_roles]
    t_j = cmap.index.get("t")
    width = len(header)
    # Packed doubles as the rows stream by: memory follows the values, not the text.
    w_vals, w_times, w_quat = array("d"), array("d"), array("d")
    w_lines = array("q")
    p_times, p_quat = array("d"), array("d")
    no_quat = (math.nan,) * 4
    skipped = 0
    for line, row in rows:
        if len(row) > width:
            raise ValueError(f"{what}: {p} line {line}: expected {width} cells, got {len(row)}")
        row = row + [""] * (width - len(row))
        at = f"{what}: {p} line {line}"
        filled = [bool(row[j]) for j in wrench_j]
        if not any(filled):
            skipped += 1
            if orient_j and any(row[j] for j in orient_j):
                q = _orientation(row, orient_j, convention, a_factor, at, cmap)
                if t_j is None:
                    raise ValueError(
                        f"{at}: a pose row, but the log has no time column to join it to the "
                        "wrench rows by; map one with --columns t=COLUMN"
                    )
                p_times.append(_time(row[t_j], t_factor, at, cmap))
                p_quat.extend(q)
            continue
        if not all(filled):
            empty = [WRENCH[k] for k, f in enumerate(filled) if not f]
            raise ValueError(
                f"{at}: wrench cells {', '.join(empty)} are empty while the others are filled; "
                "expected all six or none"
            )
        w_vals.extend(parse_float(row[j], f"{at}: column {cmap.header[j]!r}") for j in wrench_j)
        if t_j is not None:
            w_times.append(_time(row[t_j], t_factor, at, cmap))
        if orient_j:
            own = any(row[j] for j in orient_j)
            w_quat.extend(
                _orientation(row, orient_j, convention, a_factor, at, cmap) if own else no_quat
            )
        w_lines.append(line)
    if not w_lines:
        raise ValueError(
            f"{what}: {p} has no wrench rows (all {skipped} data rows have empty wrench cells)"
        )
    wrenches = np.frombuffer(w_vals, dtype=float).reshape(-1, 6).copy()
    lines = np.frombuffer(w_lines, dtype=np.int64).copy()
    quats = np.frombuffer(w_quat, dtype=float).reshape(-1, 4).copy() if orient_j else None
    times = None
    time_source = None
    reordered = 0
    if t_j is not None:
        times = np.frombuffer(w_times, dtype=float).copy()
        time_source = f"column {cmap.header[t_j]!r} ({t_unit})"
        order = time_order(
            times,
            allow_unsorted,
            lambda i: (
                f"{what}: {p} line {lines[i]}: time {float(times[i])!r} s is before the "
                f"previous row's {float(times[i - 1])!r} s; expected non-decreasing time (pass "
                "--allow-unsorted to sort the rows)"
            ),
        )
        reordered = moved_rows(order)
        if order is not None:
            times, wrenches, lines = times[order], wrenches[order], lines[order]
            if quats is not None:
                quats = quats[order]
    elif rate is not None:
        times = np.arange(len(wrenches), dtype=float) / rate
        time_source = f"--rate {rate:g} Hz"
    orientations = quats
    unmatched: list[int] = []
    join: dict[str, Any] = {
        "pose_tolerance": None,
        "pose_tolerance_source": None,
        "pose_gap_max": None,
        "pose_tolerance_needed": None,
    }
    if orientations is not None:
        need = ~np.isfinite(orientations[:, 0])
        if need.any() and len(p_times):
            pt = np.frombuffer(p_times, dtype=float)
            po = np.frombuffer(p_quat, dtype=float).reshape(-1, 4)
            order = np.argsort(pt, kind="stable")
            pt, po = pt[order], po[order]
            gaps = np.diff(pt)
            tol = pose_tolerance
            if tol is not None:
                source = "--pose-tolerance"
            elif pt.size > 1:
                median = float(np.median(gaps))
                tol = POSE_TOLERANCE_FACTOR * median
                source = (
                    f"{POSE_TOLERANCE_FACTOR:g} x the pose rows' median interval "
                    f"{median * 1e3:.4g} ms"
                )
            else:
                tol = DEFAULT_POSE_TOLERANCE
                source = "default (a single pose row has no interval to measure)"
            tq = times[need]
            k = np.clip(np.searchsorted(pt, tq), 1, max(pt.size - 1, 1))
            lo = np.clip(k - 1, 0, pt.size - 1)
            hi = np.clip(k, 0, pt.size - 1)
            pick = np.where(np.abs(pt[hi] - tq) < np.abs(tq - pt[lo]), hi, lo)
            distance = np.abs(pt[pick] - tq)
            ok = distance <= tol
            rows_need = np.flatnonzero(need)
            orientations[rows_need[ok]] = po[pick[ok]]
            join = {
                "pose_tolerance": float(tol),
                "pose_tolerance_source": source,
                "pose_gap_max": float(gaps.max()) if gaps.size else None,
                "pose_tolerance_needed": float(distance.max()),
            }
        unmatched = [int(lines[i]) for i in np.flatnonzero(~np.isfinite(orientations[:, 0]))]
    return {
        "wrenches": wrenches,
        "timestamps": times,
        "orientations": orientations,
        "unmatched_lines": unmatched,
        "orientation_convention": convention,
        "force_unit": force_unit,
        "torque_unit": torque_unit,
        "unit_origin": origin,
        "columns": cmap,
        "skipped": skipped,
        "pose_rows": len(p_times),
        "time_source": time_source,
        "lines": lines,
        "reordered": reordered,
        "unit_notes": unit_notes,
        **join,
    }


def _time(cell: str, factor: float, at: str, cmap: ColumnMap) -> float:
    name = cmap.header[cmap.index["t"]]
    if not cell:
        raise ValueError(f"{at}: column {name!r}: expected a time, got an empty cell")
    if factor != 1.0 and cell.lstrip("-").isdigit() and len(cell) < 30:
        # Integer nanoseconds since the epoch do not fit a double exactly; divide as integers.
        whole, rest = divmod(int(cell), round(1 / factor))
        return whole + rest * factor
    return parse_float(cell, f"{at}: column {name!r}") * factor


def _orientation(
    row: list[str], cols: list[int], convention: str | None, angle: float, at: str, cmap: ColumnMap
) -> np.ndarray:
    empty = [cmap.header[j] for j in cols if not row[j]]
    if empty:
        raise ValueError(
            f"{at}: orientation cells {', '.join(repr(e) for e in empty)} are empty while "
            "others are filled; expected all or none"
        )
    values = np.asarray([parse_float(row[j], f"{at}: column {cmap.header[j]!r}") for j in cols])
    if convention == "rpy":
        return from_rotation(Rotation.from_euler("xyz", values * angle))
    # The columns are qx, qy, qz, qw (QUATERNION's order): to (w, x, y, z) here, at the parser.
    return as_wxyz(from_xyzw(values), at)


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
    bias_first: float | None = None,
    mass: float | None = None,
    com: Sequence[float] | None = None,
    orientations: Any = None,
    gravity: str = "kept",
    g: float = STANDARD_GRAVITY,
    gravity_direction: Sequence[float] = (0.0, 0.0, -1.0),
    calibration: Calibration | None = None,
    metadata: TWCMetadata | dict[str, Any] | None = None,
    **meta: Any,
) -> TaskWrenchCluster:
    """Turn raw F/T sensor readings into a task wrench cluster in the object frame.

    Parameters
    ----------
    wrenches : (N, 6) float
        Readings [fx..tz] in the sensor frame, about the sensor origin, in the given units (or
        raw sensor output, with ``calibration``).
    timestamps : (N,) float, s, optional
        Needed for a ``bias_window`` given in seconds; sets the sample rate (the median
        interval's, to 6 significant digits, unless ``sample_rate`` is given).
    force_unit, torque_unit : str
        N, mN, kN, lbf, kgf; N*m, N*mm, kN*m, lbf*in, kgf*m, kgf*cm. With a ``calibration``,
        its own units are used and these must be left at N and N*m.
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
    bias_first : float, s, optional
        Tare on the first ``bias_first`` seconds, [t0, t0 + S) from the first sample (needs
        ``timestamps``): most logs start at rest. Exclusive with ``bias_window``.
    mass : float, kg, optional
        Mass carried by the sensor (the working part). With ``com`` and ``orientations`` it
        gives the weight model used by the tare and by ``gravity="removed"``.
    com : (3,) float, m, optional
        Its centre of mass in the object frame.
    orientations : (N, 3, 3) or (N, 4), optional
        Object-to-world orientation per sample (quaternions (w, x, y, z), or a scipy Rotation).
    gravity : "kept" or "removed"
        Keep the weight in the disturbances (eq. 7) or compensate it.
    g, gravity_direction
        Gravity magnitude (m/s^2) and world direction.
    calibration : Calibration, optional
        Step 0: raw readings r become ``calibration.apply(r)`` (``w = C r + o``, see
        :mod:`taskwrench.twc.calibration`), in the calibration's units; recorded in the history.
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
    if calibration is not None:
        if not isinstance(calibration, Calibration):
            raise ValueError(
                f"calibration: expected a Calibration, got {type(calibration).__name__}"
            )
        if (force_unit, torque_unit) != ("N", "N*m"):
            raise ValueError(
                f"force_unit, torque_unit: a calibration gives its own units "
                f"({calibration.force_unit}, {calibration.torque_unit}); got {force_unit}, "
                f"{torque_unit}"
            )
        raw = calibration.apply(raw)
        force_unit, torque_unit = calibration.force_unit, calibration.torque_unit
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
    if bias_first is not None:
        if bias_window is not None:
            raise ValueError("bias_first: give bias_window or bias_first, not both")
        if t is None:
            raise ValueError(
                "bias_first: a tare over the first seconds needs timestamps (a time column, "
                "or a sample rate)"
            )
        span = float(bias_first)
        if not math.isfinite(span) or span <= 0:
            raise ValueError(f"bias_first: expected a duration > 0 (s), got {bias_first!r}")
        bias_window = (t - t[0]) < span
        if not bias_window.any():
            raise ValueError(f"bias_first: no sample in the first {span:g} s")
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
            "bias_window": _describe_window(bias_window)
            if bias_first is None
            else {"first_seconds": float(bias_first), "samples": int(np.sum(bias_window))},
            "mass": mass,
            "com": None if com is None else list(map(float, com)),
            "gravity": gravity,
            "g": g,
            "calibration": None if calibration is None else calibration.to_dict(),
        }
    )
    fields = {"reference_point": tuple(c), "gravity": state}
    if t is not None and n > 1 and "sample_rate" not in meta and metadata.sample_rate is None:
        dt = np.median(np.diff(t))
        if dt > 0:
            # As measured, to the precision a clock's median interval carries: 100 Hz from
            # times i / 100 is 100, not 100.00000000000213.
            fields["sample_rate"] = float(f"{1.0 / dt:.6g}")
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


#: Forces above this (N) are rarely measured by a wrist or tool F/T sensor: larger values with
#: an assumed unit are more likely raw counts.
RAW_FORCE_SUSPECT = 2000.0


def raw_count_warning(wrenches: Any) -> str | None:
    """Why ``wrenches`` (read with an assumed unit) look like raw sensor counts, or None.

    Parameters
    ----------
    wrenches : (N, 6) float
        Values as read, before any unit conversion.

    Returns
    -------
    str or None
        A sentence with the numbers (every value an integer, or the largest force above
        :data:`RAW_FORCE_SUSPECT`), naming ``--calibration`` and ``--force-scale``; None when
        the values look like newtons.
    """
    w = as_wrench_array(wrenches)
    force = float(np.linalg.norm(w[:, :3], axis=1).max())
    reasons = []
    if np.any(w != 0) and np.all(w == np.round(w)):
        reasons.append(f"all {w.size} values are integers")
    if force > RAW_FORCE_SUSPECT:
        reasons.append(f"the largest |f| is {force:.6g}, above {RAW_FORCE_SUSPECT:g} N")
    if not reasons:
        return None
    return (
        f"the values look like raw sensor counts, not N and N*m ({'; '.join(reasons)}; largest "
        f"|f| {force:.6g}); if they are counts, convert them with --calibration FILE or "
        "--force-scale S --torque-scale S (counts per N and per N*m)"
    )
