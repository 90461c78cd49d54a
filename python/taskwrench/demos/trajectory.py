"""Operator trajectories: the pose series a demonstration's haptic proxy follows.

A trajectory is the pose of the tool's OBJECT frame in the world over time: times (s), positions
(m) and quaternions (w, x, y, z), scalar first (the project's one order), object-to-world. They come from the
scripted task generators (:mod:`taskwrench.demos.tasks`) or from a user's own motion capture or
haptic log, read by :func:`load_pose_csv` (columns ``t, x, y, z, qw, qx, qy, qz``).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
from scipy.spatial.transform import Rotation

from taskwrench._quaternion import UNIT_TOLERANCE, as_wxyz, from_rotation, to_rotation
from taskwrench.io import read_wrench_csv

__all__ = ["POSE_COLUMNS", "Trajectory", "load_pose_csv", "smooth_noise"]

#: Columns of an operator pose CSV: time (s), position (m) and orientation quaternion
#: (scalar first), the tool frame in the world.
POSE_COLUMNS = ("t", "x", "y", "z", "qw", "qx", "qy", "qz")
#: Measured quaternions are normalised when within this of unit norm (tracker round-off, 4 to 6
#: printed digits); further off they are refused: they are not rotations.
QUATERNION_TOLERANCE = UNIT_TOLERANCE


@dataclass(frozen=True)
class Trajectory:
    """A checked pose series.

    Attributes
    ----------
    times : (N,) float, s, strictly increasing, N >= 2
    positions : (N, 3) float, m: the object-frame origin in the world
    orientations : (N, 4) float: unit quaternions (w, x, y, z), object-to-world (a scipy
        Rotation series is accepted and converted)
    """

    times: np.ndarray
    positions: np.ndarray
    orientations: np.ndarray

    def __post_init__(self) -> None:
        t = np.ascontiguousarray(self.times, dtype=float)
        p = np.ascontiguousarray(self.positions, dtype=float)
        q = self.orientations
        q = from_rotation(q) if isinstance(q, Rotation) else np.ascontiguousarray(q, dtype=float)
        if t.ndim != 1 or t.size < 2:
            raise ValueError(f"times: expected (N,) times with N >= 2, got shape {t.shape}")
        n = t.size
        if p.shape != (n, 3):
            raise ValueError(f"positions: expected shape ({n}, 3), got {p.shape}")
        if q.shape != (n, 4):
            raise ValueError(f"orientations: expected shape ({n}, 4) (w, x, y, z), got {q.shape}")
        for name, a in (("times", t), ("positions", p), ("orientations", q)):
            if not np.all(np.isfinite(a)):
                row = int(np.flatnonzero(~np.isfinite(a.reshape(n, -1)).all(1))[0])
                raise ValueError(f"{name}: expected finite values, got NaN or inf at row {row}")
        back = np.flatnonzero(np.diff(t) <= 0)
        if back.size:
            i = int(back[0]) + 1
            raise ValueError(
                f"times: expected strictly increasing times, got t[{i}] = {t[i]!r} "
                f"after t[{i - 1}] = {t[i - 1]!r}"
            )
        q = np.ascontiguousarray(as_wxyz(q, "orientations", series=True))
        for name, a in (("times", t), ("positions", p), ("orientations", q)):
            a.setflags(write=False)
            object.__setattr__(self, name, a)

    @classmethod
    def from_rotations(cls, times, positions, rotations: Rotation) -> Trajectory:
        """From a scipy Rotation series."""
        return cls(times, positions, from_rotation(rotations))

    @property
    def rotations(self) -> Rotation:
        """The orientations as a scipy Rotation series."""
        return to_rotation(self.orientations, "orientations")

    @property
    def duration(self) -> float:
        """s"""
        return float(self.times[-1] - self.times[0])

    def save_csv(self, path: str | Path) -> Path:
        """Write ``t,x,y,z,qw,qx,qy,qz`` (readable by :func:`load_pose_csv`)."""
        p = Path(path)
        data = np.column_stack([self.times, self.positions, self.orientations])
        lines = [",".join(POSE_COLUMNS)] + [",".join(repr(float(v)) for v in row) for row in data]
        p.write_text("\n".join(lines) + "\n")
        return p


def load_pose_csv(path: str | Path) -> Trajectory:
    """Read a recorded pose series (motion capture, haptic log) as an operator trajectory.

    Parameters
    ----------
    path : path
        CSV with a header naming ``t, x, y, z, qw, qx, qy, qz`` (s, m, unit quaternion
        scalar-first, object-to-world; any column order; ``#`` lines are comments).

    Returns
    -------
    Trajectory

    Raises
    ------
    ValueError
        Missing file or column, a non-numeric or non-finite cell, fewer than two rows, time
        going backwards (or standing still), a quaternion that is not unit. The message names the
        file and the offending column or row.
    """
    cols = read_wrench_csv(path, required=POSE_COLUMNS, optional=(), what="pose file")
    try:
        return Trajectory(
            cols["t"],
            np.column_stack([cols[c] for c in ("x", "y", "z")]),
            np.column_stack([cols[c] for c in ("qw", "qx", "qy", "qz")]),
        )
    except ValueError as error:
        raise ValueError(f"pose file: {path}: {error} (data row numbers count from 0)") from None


def smooth_noise(
    rng: np.random.Generator, times: np.ndarray, scale: float, bandwidth: float, dims: int = 1
) -> np.ndarray:
    """Band-limited random wobble: a sum of 6 random sinusoids below ``bandwidth`` Hz.

    Returns (N, dims) with standard deviation about ``scale``: the slow tremor and drift of a
    human hand (path noise, pressure variation).
    """
    t = np.asarray(times, dtype=float)
    k = 6
    freq = rng.uniform(0.1, 1.0, size=(k, dims)) * bandwidth
    phase = rng.uniform(0, 2 * np.pi, size=(k, dims))
    amp = rng.normal(size=(k, dims))
    amp *= scale * np.sqrt(2.0 / (amp**2).sum(0, keepdims=True))
    return np.einsum(
        "kd,nkd->nd", amp, np.sin(2 * np.pi * freq[None] * t[:, None, None] + phase[None])
    )
