"""Simulated task execution: the paper's Table 1 (sec. 3.2) in Bullet dynamics.

The hand executes a planned grasp and a disturbance sequence (a held-out demonstration of the
task) is applied to the object; a trial succeeds when the object stays within a slip threshold
relative to the hand for the whole sequence. The physics is in C++
(``cpp/include/taskwrench/execution.hpp``); in short:

* the hand is a fixed-base Featherstone multibody (the wrist held by the arm) built from the URDF
  primitives; every finger joint is a velocity motor capped at ``fingertip_force x lever``
  (Barrett, 20 N: proximal 2.4 N m, distal 1.0 N m, spread 1.0 N m), so a stalled finger squeezes
  with 20 N at its tip; by default the joints do not backdrive (the Barrett's worm gears);
* the object is the convex hull of its mesh, with the mesh's mass, COM and inertia;
* protocol: the fingers close on the object (0.25 s) while it is free but without gravity and
  damped, so their squeezes push it to where they balance (a static object could not move, and
  the unbalanced squeeze kicked it out of the hand at release; ``hold_object_while_closing=True``
  restores that protocol for comparison); then gravity acts, undamped (0.5 s, the end pose is the
  reference), then sample k of the sequence is applied during [k/rate, (k+1)/rate) as a force at
  the COM and a torque (object frame, rotated into the world each step); 2 kHz fixed step,
  deterministic.
* success: the COM stays within ``slip_mm`` and the orientation within ``slip_deg`` of the
  reference (palm frame) for the whole sequence, and also during the release.

Measured coverage
-----------------
:func:`measure_coverage` (``taskwrench validate --protocol coverage``) tests what Q predicts:
the breaking scale of each task wrench on a force-limited hand holding the planned grasp, against
the gauge of the planned contacts (:mod:`taskwrench.validation.coverage`).

Gravity
-------
The world applies gravity (``gravity``, in the object's nominal frame, default -z). A disturbance
sequence must say whether it already contains the object's weight:

* a :class:`~taskwrench.twc.TaskWrenchCluster` says so in ``metadata.gravity``: ``"included"``
  (a recorded demonstration, eq. 7 w = w_c + w_n) is applied as recorded and the world's gravity
  on the object is switched off for the sequence, so the weight acts once, in the direction it
  had during the demonstration; ``"removed"`` keeps the world's gravity; ``"tared"`` and
  ``"unknown"`` are refused unless ``task_gravity`` says which it is;
* an (N, 6) array is taken WITHOUT gravity unless ``task_gravity="included"``.
"""

from __future__ import annotations

from taskwrench.validation.coverage import CoverageValidation, GraspCoverage, measure_coverage
from taskwrench.validation.inputs import as_grasp, protocol_sequence, task_sequence
from taskwrench.validation.results import FORMAT, GraspValidation, ValidationResult

# Importable from here but not in __all__: the native result (the reference lists it among the
# native types) and its earlier name.
from taskwrench.validation.results import ExecutionOutcome as ExecutionOutcome  # noqa: I001
from taskwrench.validation.results import ExecutionResult as ExecutionResult
from taskwrench.validation.run import execute_grasp, validate

__all__ = [
    "FORMAT",
    "CoverageValidation",
    "GraspCoverage",
    "GraspValidation",
    "ValidationResult",
    "as_grasp",
    "execute_grasp",
    "measure_coverage",
    "protocol_sequence",
    "task_sequence",
    "validate",
]
