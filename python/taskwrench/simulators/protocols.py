"""The disturbance protocols: a task's recorded sequence, or the benchmark's six directions.

``directions`` is the standard test of the dexterous-grasp benchmarks that judge grasps in MuJoCo
(DexGraspBench / BODex): after the grasp has settled, an external force is applied along +x, -x,
+y, -y, +z and -z of the object frame in turn, each for a fixed time, and the grasp succeeds
when the object stays within the slip thresholds throughout. Here:

* magnitude: ``factor`` x the object's weight (default factor 1: m |g|, a load equal to the
  weight in every direction, as the benchmarks use gravity's acceleration times the mass);
* duration: ``seconds`` per direction (default 0.5 s), sampled at ``rate`` (100 Hz);
* the object's own weight is switched off while the six forces act (the sequence is marked
  ``task_gravity="included"``): the benchmark's test replaces gravity by the six directional
  loads, so each direction, -z included, is the only load. Settling under gravity before it is
  the harness's, unchanged;
* the forces act at the COM, no torque; the thresholds are the run's (``slip_mm``,
  ``slip_deg``), so pass the benchmark's own thresholds to compare with its published numbers.
"""

from __future__ import annotations

import math

import numpy as np

__all__ = [
    "DIRECTIONS",
    "DIRECTIONS_FACTOR",
    "DIRECTION_RATE",
    "DIRECTION_SECONDS",
    "directions_sequence",
]

DIRECTIONS = ("+x", "-x", "+y", "-y", "+z", "-z")
DIRECTIONS_FACTOR = 1.0
DIRECTION_SECONDS = 0.5
DIRECTION_RATE = 100.0


def directions_sequence(
    mass: float,
    gravity: np.ndarray | None = None,
    factor: float = DIRECTIONS_FACTOR,
    seconds: float = DIRECTION_SECONDS,
    rate: float = DIRECTION_RATE,
) -> tuple[np.ndarray, float, str]:
    """The six-direction sequence: (wrenches (6 n, 6) N and N m, rate Hz, "included").

    Parameters
    ----------
    mass : float, kg
    gravity : (3,) float, m/s^2, optional
        Its norm sets the weight (default 9.80665).
    factor : float > 0
        Force = factor x m |g|.
    seconds : float > 0
        Per direction.
    rate : float > 0, Hz
    """
    for name, v in (("mass", mass), ("factor", factor), ("seconds", seconds), ("rate", rate)):
        if isinstance(v, bool) or not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
            raise ValueError(f"{name}: expected a number > 0, got {v!r}")
    g = 9.80665 if gravity is None else float(np.linalg.norm(np.asarray(gravity, dtype=float)))
    n = max(1, int(round(seconds * rate)))
    f = factor * mass * g
    rows = []
    for axis in range(3):
        for s in (1.0, -1.0):
            w = np.zeros(6)
            w[axis] = s * f
            rows.append(np.tile(w, (n, 1)))
    return np.ascontiguousarray(np.vstack(rows)), float(rate), "included"
