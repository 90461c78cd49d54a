"""The numerical tolerances of taskwrench's Python code, in one place (as trimesh's ``tol``).

Two kinds:

* the C++ core's own tolerances that Python code applies too, so that both sides of a check
  agree. They are defined once, in ``cpp/src/tolerances.hpp`` (each with why its size is right),
  and read here from the native module (``taskwrench._core.TOLERANCES``), never restated;
* tolerances of checks that only Python makes, defined here with the reason for their size.

Physical parameters (masses, margins, step sizes) are not tolerances and stay with their code.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from taskwrench import _core

__all__ = [
    "HOMOGENEOUS_ROW",
    "PALM_CLEAR",
    "PARALLEL_RELATIVE",
    "RATE_PRODUCT_SLACK",
    "RIGID_ROTATION",
    "SAME_POINT",
    "SAMPLE_COUNT_SLACK",
    "SMALL_ANGLE",
    "SMALL_ANGLE_QUATERNION",
    "TASK_REFERENCE",
    "UNIT_QUATERNION",
    "ZERO_LENGTH",
    "ZERO_SIDECAR_VECTOR",
    "same_point",
]

_NATIVE: dict[str, float] = dict(_core.TOLERANCES)

# --- the core's (cpp/src/tolerances.hpp) ------------------------------------------------------
#: m (or unit vectors): a direction, normal or axis shorter than this is zero (``kZeroLength``).
ZERO_LENGTH: float = _NATIVE["zero_length"]
#: A sidecar's thumb vector shorter than this is zero (``kZeroSidecarVector``).
ZERO_SIDECAR_VECTOR: float = _NATIVE["zero_sidecar_vector"]
#: A tangent whose part orthogonal to its normal is below this fraction of its length is parallel
#: to it (``kParallelRelative``).
PARALLEL_RELATIVE: float = _NATIVE["parallel_relative"]
#: Largest entry of ``abs(R.T @ R - I)`` of a rotation a caller gives (``kRigidRotation``).
RIGID_ROTATION: float = _NATIVE["rigid_rotation"]
#: Largest deviation of a pose's last row from (0, 0, 0, 1) (``kHomogeneousRow``).
HOMOGENEOUS_ROW: float = _NATIVE["homogeneous_row"]
#: Largest ``abs(norm(q) - 1)`` of a quaternion knot (``kUnitQuaternion``).
UNIT_QUATERNION: float = _NATIVE["unit_quaternion"]
#: Slack on products of periods and rates, e.g. a step times a sample rate that should be 1
#: (``kRateProductSlack``). Changes results: it decides sample counts.
RATE_PRODUCT_SLACK: float = _NATIVE["rate_product_slack"]
#: Slack on a sample count computed from a time and a rate (``kSampleCountSlack``).
SAMPLE_COUNT_SLACK: float = _NATIVE["sample_count_slack"]
#: rad: rotation vectors below this are the identity (``kSmallAngle``).
SMALL_ANGLE: float = _NATIVE["small_angle"]
#: Quaternion vector parts below this use the small-angle limit of the log map
#: (``kSmallAngleQuaternion``).
SMALL_ANGLE_QUATERNION: float = _NATIVE["small_angle_quaternion"]
#: m: an object overlapping the palm by less than this is clear of it (``kPalmClear``).
PALM_CLEAR: float = _NATIVE["palm_clear"]

# --- Python's own -----------------------------------------------------------------------------
#: m: two torque reference points closer than this are the same point (a cluster, a sample and a
#: grasp wrench space about "the same" point). Far above the rounding of coordinates computed in
#: double precision (~1e-17 m for objects of metre size), far below any deliberate shift
#: (millimetres), so a shifted cluster is never taken for an unshifted one.
SAME_POINT: float = 1e-12
#: m: a task's torque reference point within this of the object's COM is used as it is by the
#: planner and validation; farther, the task must be shifted (``--shift-to-com``). 1 mm changes
#: a torque by at most 1 mm times the force's magnitude.
TASK_REFERENCE: float = 1e-3


def same_point(a: Any, b: Any) -> bool:
    """True when two reference points (3,) m are the same point (within :data:`SAME_POINT` in
    every coordinate)."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    return bool(np.allclose(a, b, rtol=0, atol=SAME_POINT))
