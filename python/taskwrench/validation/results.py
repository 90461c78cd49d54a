"""The results of simulated execution: one run's outcome (the native ``ExecutionResult``, one
serializer in C++), a grasp's trials and a whole validation, and their JSON document
(``taskwrench.validation/1``)."""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from taskwrench import _core
from taskwrench.io import atomic_write
from taskwrench.validation.inputs import PROTOCOL_PARAMETERS

__all__ = ["FORMAT", "GraspValidation", "ValidationResult"]

#: The ``format`` of the documents :meth:`ValidationResult.to_dict` writes.
FORMAT = "taskwrench.validation/1"

# One execution of one grasp is the native result (the reference lists it among the native types
# of this module, from the docstrings that name it): ``success``, ``failure`` ("" / "settle" /
# "disturbance"), ``failure_time`` s, the slips in m and rad, the ``slip_trace`` (K, 2), the
# ``perturbation`` (a ``Perturbation``), ``friction``, ``seed``, ``torque_limits`` (n_joints,)
# N m, ``fingertip_force`` N, ``object_mass`` kg, ``internal_step`` s, ``sequence_duration`` s,
# with one ``to_dict`` / ``from_dict``. ``ExecutionOutcome`` is its earlier name.
ExecutionResult = _core.ExecutionResult
ExecutionOutcome = ExecutionResult


@dataclass(frozen=True, eq=False)
class GraspValidation:
    """The trials of one grasp.

    Attributes
    ----------
    index : int
        Position of the grasp in the input.
    success_rate : float in [0, 1]
    successes : int
    trials : list of ExecutionResult
        Trial i used the same perturbation for every grasp (common random numbers).
    """

    index: int
    success_rate: float
    successes: int
    trials: list[_core.ExecutionResult]


@dataclass(frozen=True, eq=False)
class ValidationResult:
    """The outcome of :func:`validate`.

    Attributes
    ----------
    grasps : list of GraspValidation
        In input order.
    success_rates : (G,) float
    trials : int
        Trials per grasp.
    seed : int
        Base seed; each trial's own seed is in its outcome.
    slip_mm, slip_deg : float
        The success thresholds.
    friction, friction_jitter : float
        Nominal mu and the relative jitter (uniform in [1 - j, 1 + j]).
    pose_jitter_mm, pose_jitter_deg : float
        Object placement jitter: translation uniform in a ball, rotation angle uniform in
        [0, this] about a uniform axis, about the COM.
    task_gravity : {"included", "removed"}
        Whether the sequence carried the object's weight (see the module docstring).
    sample_rate : float, Hz
    n_disturbances : int
        Samples in the sequence.
    options : dict
        The execution options the caller set (gravity vector, fingertip force, times, step...;
        the rest are the simulator's defaults) and every parameter of the protocol, defaults
        included (``task``: ``demonstration``, ``shift_to_com``; ``directions``:
        ``directions_factor``, ``direction_seconds``): ``validate(..., **options)`` repeats the
        run.
    hand, object : str
        Hand name and object source, when known.
    simulator : {"bullet", "mujoco"}
        The engine that ran the trials.
    protocol : {"task", "directions"}
        The disturbance protocol (see :mod:`taskwrench.simulators`).
    """

    grasps: list[GraspValidation]
    success_rates: np.ndarray
    trials: int
    seed: int
    slip_mm: float
    slip_deg: float
    friction: float
    friction_jitter: float
    pose_jitter_mm: float
    pose_jitter_deg: float
    task_gravity: str
    sample_rate: float
    n_disturbances: int
    options: dict[str, Any] = field(default_factory=dict)
    hand: str = ""
    object: str = ""
    simulator: str = "bullet"
    protocol: str = "task"

    def to_dict(self, trace: bool = False) -> dict[str, Any]:
        """JSON-ready dict; per-trial slip traces only if ``trace``."""
        doc: dict[str, Any] = {"format": FORMAT}
        for name in self.__dataclass_fields__:
            value = getattr(self, name)
            if name == "grasps":
                value = [
                    {
                        "index": g.index,
                        "success_rate": g.success_rate,
                        "successes": g.successes,
                        "trials": [t.to_dict(trace) for t in g.trials],
                    }
                    for g in value
                ]
            elif isinstance(value, np.ndarray):
                value = value.tolist()
            doc[name] = value
        return doc

    def replay_options(self) -> dict[str, Any]:
        """The execution options that replay one of its runs (e.g. through
        :func:`taskwrench.simulators.mujoco_exec.closing_diagnosis`): every option it was given,
        the disturbance protocol's parameters left out, with the slip thresholds (m, rad), the
        friction, the sample rate and the gravity policy as the native request's fields."""
        out = {k: v for k, v in self.options.items() if k not in PROTOCOL_PARAMETERS}
        out.update(
            slip_distance=self.slip_mm / 1000.0,
            slip_angle=math.radians(self.slip_deg),
            friction=self.friction,
            sample_rate=self.sample_rate,
            disturbances_include_gravity=self.task_gravity == "included",
        )
        return out

    def save_json(self, path: str | Path, trace: bool = False) -> Path:
        """Write :meth:`to_dict` as JSON; returns the path."""
        p = Path(path)
        p.parent.mkdir(parents=True, exist_ok=True)
        return atomic_write(p, json.dumps(self.to_dict(trace), indent=1, allow_nan=False) + "\n")

    def table(self) -> str:
        """Success rate per grasp, Table 1 style."""
        rows = [
            f"{'grasp':>5} {'success':>8} {'rate':>6}  (slip {self.slip_mm:g} mm / "
            f"{self.slip_deg:g} deg, {self.trials} trials, seed {self.seed})"
        ]
        for g in self.grasps:
            rows.append(
                f"{g.index:>5} {g.successes:>4}/{self.trials:<3} {100 * g.success_rate:5.1f}%"
            )
        return "\n".join(rows)
