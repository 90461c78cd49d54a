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

import json
import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from taskwrench import _core
from taskwrench.io import atomic_write
from taskwrench.planning.task_frame import about_center
from taskwrench.twc import TaskWrenchCluster
from taskwrench.twc.cluster import as_wrench_array

__all__ = [
    "FORMAT",
    "ExecutionOutcome",
    "GraspValidation",
    "ValidationResult",
    "as_grasp",
    "execute_grasp",
    "task_sequence",
    "validate",
]

#: The ``format`` of the documents :meth:`ValidationResult.to_dict` writes.
FORMAT = "taskwrench.validation/1"
_GRAVITY = ("included", "removed")


# --------------------------------------------------------------------------- results
@dataclass(frozen=True, eq=False)
class ExecutionOutcome:
    """One execution of one grasp.

    Attributes
    ----------
    success : bool
    failure : str
        "" on success, "settle" (lost when released under gravity) or "disturbance".
    failure_time : float, s
        Time since the start of the failing phase at the first threshold crossing; nan on success.
    max_slip_distance : float, m
        Largest COM displacement relative to the palm during the sequence (the value at failure
        when the run stopped there).
    max_slip_angle : float, rad
        Largest rotation relative to the palm during the sequence.
    settle_slip_distance, settle_slip_angle : float, m and rad
        Drift while held against gravity before the sequence.
    close_slip_distance, close_slip_angle : float, m and rad
        How far the free object moved while the fingers closed on it (recorded, not judged).
    close_duration : float, s
        How long the closing lasted: at least ``close_time``, then until every closing joint had
        stalled, at most ``max_close_time``.
    slip_distance_threshold, slip_angle_threshold : float, m and rad
    slip_trace : (K, 2) float
        Slip distance (m) and angle (rad) at the end of each disturbance sample.
    perturbation : dict
        ``translation`` (3,) m, ``rotation`` (3,) rad (rotation vector about the COM, object
        frame), ``friction_scale``.
    friction : float
        Coulomb coefficient used (request friction x friction_scale).
    seed : int
        The trial's seed (0 for a single :func:`execute_grasp`).
    torque_limits : (n_joints,) float, N m
        Motor torque limit of every joint (0 for fixed joints).
    fingertip_force : float, N
    object_mass : float, kg
    internal_step : float, s
    sequence_duration : float, s
    """

    success: bool
    failure: str
    failure_time: float
    max_slip_distance: float
    max_slip_angle: float
    settle_slip_distance: float
    settle_slip_angle: float
    close_slip_distance: float
    close_slip_angle: float
    close_duration: float
    slip_distance_threshold: float
    slip_angle_threshold: float
    slip_trace: np.ndarray
    perturbation: dict[str, Any]
    friction: float
    seed: int
    torque_limits: np.ndarray
    fingertip_force: float
    object_mass: float
    internal_step: float
    sequence_duration: float

    @classmethod
    def _from_dict(cls, d: dict[str, Any]) -> ExecutionOutcome:
        """From a Python simulator's outcome dict (the native result's field names)."""
        d = dict(d)
        d["slip_trace"] = np.asarray(d["slip_trace"], dtype=float).reshape(-1, 2)
        d["torque_limits"] = np.asarray(d["torque_limits"], dtype=float)
        p = d["perturbation"]
        d["perturbation"] = {
            "translation": np.asarray(p["translation"], dtype=float),
            "rotation": np.asarray(p["rotation"], dtype=float),
            "friction_scale": float(p["friction_scale"]),
        }
        return cls(**d)

    @classmethod
    def _from_native(cls, r: _core.ExecutionResult) -> ExecutionOutcome:
        d = {name: getattr(r, name) for name in cls.__dataclass_fields__}
        p = r.perturbation
        d["perturbation"] = {
            "translation": p.translation,
            "rotation": p.rotation,
            "friction_scale": p.friction_scale,
        }
        return cls._from_dict(d)

    def to_dict(self, trace: bool = False) -> dict[str, Any]:
        """JSON-ready dict (nan failure time as None; the slip trace only if ``trace``)."""
        doc: dict[str, Any] = {}
        for name in self.__dataclass_fields__:
            if name == "slip_trace" and not trace:
                continue
            value = getattr(self, name)
            if isinstance(value, np.ndarray):
                value = value.tolist()
            elif name == "perturbation":
                value = {
                    k: (v.tolist() if isinstance(v, np.ndarray) else v) for k, v in value.items()
                }
            doc[name] = value
        if not math.isfinite(self.failure_time):
            doc["failure_time"] = None
        return doc


@dataclass(frozen=True, eq=False)
class GraspValidation:
    """The trials of one grasp.

    Attributes
    ----------
    index : int
        Position of the grasp in the input.
    success_rate : float in [0, 1]
    successes : int
    trials : list of ExecutionOutcome
        Trial i used the same perturbation for every grasp (common random numbers).
    """

    index: int
    success_rate: float
    successes: int
    trials: list[ExecutionOutcome]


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


# --------------------------------------------------------------------------- inputs
def as_grasp(
    hand: _core.HandModel, grasp: Any, name: str = "grasp"
) -> tuple[np.ndarray, np.ndarray]:
    """(wrist (4, 4), joints (n_joints,)) from a grasp in any of the accepted forms.

    Parameters
    ----------
    hand : HandModel
    grasp : tuple, dict or object
        ``(wrist, joints)``; a dict with ``"wrist"`` and ``"joints"``; or any object with
        ``wrist`` and ``joints`` attributes (``taskwrench.planning.GraspResult``, the native
        ``_GraspResult``). ``wrist``: (4, 4) pose of the hand's root link in the object frame, m.
        ``joints``: every joint's value (``hand.joint_names`` order), or the hand's ``n_dofs``
        actuated values, expanded by the URDF's mimic coupling.
    """
    if isinstance(grasp, dict):
        try:
            wrist, joints = grasp["wrist"], grasp["joints"]
        except KeyError as error:
            raise ValueError(
                f"{name}: expected the keys 'wrist' and 'joints', missing {error}"
            ) from None
    elif hasattr(grasp, "wrist") and hasattr(grasp, "joints"):
        wrist, joints = grasp.wrist, grasp.joints
    elif isinstance(grasp, (tuple, list)) and len(grasp) == 2:
        wrist, joints = grasp
    else:
        raise ValueError(
            f"{name}: expected (wrist, joints), a dict or an object with 'wrist' and "
            f"'joints', got {type(grasp).__name__}"
        )
    w = np.asarray(wrist, dtype=float)
    if w.shape != (4, 4):
        raise ValueError(f"{name}.wrist: expected a (4, 4) pose, got shape {w.shape}")
    q = np.asarray(joints, dtype=float).ravel()
    n_joints = len(hand.joint_names)
    if q.size != n_joints:
        if q.size == hand.n_dofs:
            q = np.asarray(hand.joint_positions(q), dtype=float)
        else:
            raise ValueError(
                f"{name}.joints: expected {n_joints} joint values (every joint of "
                f"hand {hand.name!r}) or {hand.n_dofs} DOF values, got {q.size}"
            )
    return np.ascontiguousarray(w), np.ascontiguousarray(q)


def task_sequence(
    task: Any,
    obj: _core.PlanningObject,
    sample_rate: float | None = None,
    task_gravity: str | None = None,
    demonstration: int | None = None,
    shift_to_com: bool = False,
) -> tuple[np.ndarray, float, str]:
    """The disturbance sequence of a task: (wrenches (K, 6), sample rate Hz, task gravity).

    Parameters
    ----------
    task : TaskWrenchCluster or (K, 6) array
        Disturbances, N and N m, object frame. A cluster follows the planner's frame policy
        (:func:`taskwrench.planning.task_frame.about_center`): about a point farther than 1 mm
        from the object's COM it is refused unless ``shift_to_com``; an array's torques must
        already be about the COM.
    obj : PlanningObject
    sample_rate : float, Hz, optional
        Default: the cluster's ``metadata.sample_rate``, else the median spacing of its
        timestamps, else 100 Hz (the paper's rate).
    task_gravity : {"included", "removed"}, optional
        Overrides the cluster's ``metadata.gravity``; for an array the default is "removed".
    demonstration : int, optional
        Keep only the samples of this demonstration (a cluster's ``labels``): a held-out
        demonstration.
    shift_to_com : bool, default False
        Move a cluster's torques to the object's COM instead of refusing a cluster about
        another point (CLI: ``--shift-to-com``).
    """
    if task_gravity is not None and task_gravity not in _GRAVITY:
        raise ValueError(f"task_gravity: expected 'included' or 'removed', got {task_gravity!r}")
    if isinstance(task, TaskWrenchCluster):
        task = about_center(task, obj.center, shift_to_com)
        m = task.metadata
        w = np.array(task.wrenches, dtype=float)
        if demonstration is not None:
            if task.labels is None:
                raise ValueError("demonstration: the task has no demonstration labels")
            keep = np.asarray(task.labels) == int(demonstration)
            if not keep.any():
                raise ValueError(
                    f"demonstration: no sample has label {demonstration} "
                    f"(labels present: {sorted(set(np.asarray(task.labels).tolist()))})"
                )
            w = w[keep]
        gravity = task_gravity or m.gravity
        if gravity not in _GRAVITY:
            raise ValueError(
                f"task: its metadata says gravity {m.gravity!r}; pass task_gravity='included' "
                "(the samples hold the object's weight) or 'removed' (they do not)"
            )
        rate = sample_rate or m.sample_rate
        if rate is None and task.timestamps is not None and len(task.timestamps) > 1:
            rate = 1.0 / float(np.median(np.diff(task.timestamps)))
    else:
        w = np.array(as_wrench_array(task, "task"), dtype=float)
        gravity = task_gravity or "removed"
        rate = sample_rate
    if demonstration is not None and not isinstance(task, TaskWrenchCluster):
        raise ValueError("demonstration: only a TaskWrenchCluster has demonstrations")
    if w.shape[0] < 1:
        raise ValueError("task: expected at least one disturbance sample, got 0")
    rate = 100.0 if rate is None else float(rate)
    if not (math.isfinite(rate) and rate > 0):
        raise ValueError(f"sample_rate: expected a number > 0 (Hz), got {rate}")
    return np.ascontiguousarray(w), rate, gravity


# The fields of the native ExecutionRequest that the keyword arguments set (in other units).
_FACE_FIELDS = ("slip_distance", "slip_angle", "friction", "sample_rate")


def _perturbation(doc: dict[str, Any] | None) -> _core.Perturbation:
    """The native perturbation of a dict (translation, rotation, friction_scale)."""
    p = _core.Perturbation()
    for name, value in (doc or {}).items():
        if name not in ("translation", "rotation", "friction_scale"):
            raise ValueError(
                f"perturbation: unknown field {name!r} (translation, rotation, friction_scale)"
            )
        setattr(p, name, value)
    return p


def _request(
    slip_mm: float,
    slip_deg: float,
    friction: float,
    rate: float,
    gravity: str,
    options: dict[str, Any],
) -> _core.ExecutionRequest:
    """The native request: C++ defaults, the options, the keyword arguments; validated in C++."""
    req = _core.ExecutionRequest()
    known = [n for n in dir(req) if not n.startswith("_") and n != "validate"]
    for name, value in options.items():
        if name not in known or name in _FACE_FIELDS or name == "disturbances_include_gravity":
            raise ValueError(
                f"options: unknown field {name!r} (execution options: "
                f"{', '.join(n for n in known if n not in _FACE_FIELDS)}; slip, friction and "
                "rate have their own arguments)"
            )
        if value is not None:
            setattr(req, name, value)
    for name, value in (("slip_mm", slip_mm), ("slip_deg", slip_deg)):
        if isinstance(value, bool) or not isinstance(value, (int, float, np.number)):
            raise ValueError(f"{name}: expected a number, got {value!r}")
    req.slip_distance = slip_mm / 1000.0
    req.slip_angle = math.radians(slip_deg)
    req.friction = friction
    req.sample_rate = rate
    req.disturbances_include_gravity = gravity == "included"
    req.validate()
    return req


def _mujoco_request(
    slip_mm: float,
    slip_deg: float,
    friction: float,
    rate: float,
    gravity: str,
    options: dict[str, Any],
) -> dict[str, Any]:
    """MuJoCo's request: the execution options (checked, with their defaults, by
    :func:`taskwrench.simulators.mujoco_exec.check_options`) plus the fields the native request
    takes from the keyword arguments, in the native units."""
    for name, value in (("slip_mm", slip_mm), ("slip_deg", slip_deg)):
        if isinstance(value, bool) or not isinstance(value, (int, float, np.number)):
            raise ValueError(f"{name}: expected a number, got {value!r}")
    from taskwrench.simulators.mujoco_exec import check_options

    return check_options(
        {
            **options,
            "slip_distance": slip_mm / 1000.0,
            "slip_angle": math.radians(slip_deg),
            "friction": friction,
            "sample_rate": rate,
            "disturbances_include_gravity": gravity == "included",
        }
    )


# --------------------------------------------------------------------------- entry points
def execute_grasp(
    hand: _core.HandModel,
    obj: _core.PlanningObject,
    grasp: Any,
    disturbances: Any,
    *,
    sample_rate: float | None = None,
    task_gravity: str | None = None,
    slip_mm: float = 1000.0 * _core.ExecutionRequest().slip_distance,
    slip_deg: float = round(math.degrees(_core.ExecutionRequest().slip_angle), 12),
    friction: float = _core.ExecutionRequest().friction,
    perturbation: dict[str, Any] | None = None,
    shift_to_com: bool = False,
    simulator: str = "bullet",
    **options: Any,
) -> ExecutionOutcome:
    """Execute one grasp under a disturbance sequence, once, without jitter.

    Parameters
    ----------
    hand : HandModel
    obj : PlanningObject
    grasp : see :func:`as_grasp`
    disturbances : TaskWrenchCluster or (K, 6) float
        N and N m, object frame, about the COM; gravity as the module docstring says.
    sample_rate : float, Hz, optional
    task_gravity : {"included", "removed"}, optional
    slip_mm, slip_deg : float
        Success thresholds (default 10 mm, 10 degrees).
    friction : float
        Coulomb mu between hand and object (paper: 1).
    perturbation : dict, optional
        ``translation`` (3,) m, ``rotation`` (3,) rad about the COM, ``friction_scale``.
    shift_to_com : bool, default False
        See :func:`task_sequence`.
    **options
        Further execution options of the C++ ``ExecutionRequest``: ``gravity`` (3,) m/s^2 in the
        object frame, ``fingertip_force`` (N, default 20), ``backdrivable`` (default False),
        ``close_time`` (s, default 0.25: the closing lasts at least this), ``max_close_time``
        (s, default 1: and goes on while a finger still moves, at most this), ``settle_time``,
        ``internal_step`` (s), ``preopen`` (rad),
        ``hold_object_while_closing`` (default False: the object is free, without gravity,
        while the fingers close), ``closing_damping`` (default 0.99, phase 1 only),
        ``closing_speed`` (rad/s), ``object_density``, ``link_density`` (kg/m^3),
        ``solver_iterations``, ``object_margin`` (m), ``stop_at_failure``.
    simulator : {"bullet", "mujoco"}
        The engine (see :mod:`taskwrench.simulators`).

    Returns
    -------
    ExecutionOutcome
    """
    from taskwrench.simulators import check_simulator

    check_simulator(simulator)
    wrist, joints = as_grasp(hand, grasp)
    w, rate, gravity = task_sequence(
        disturbances, obj, sample_rate, task_gravity, shift_to_com=shift_to_com
    )
    if simulator == "mujoco":
        from taskwrench.simulators.mujoco_exec import execute_one

        req = _mujoco_request(slip_mm, slip_deg, friction, rate, gravity, options)
        return ExecutionOutcome._from_dict(
            execute_one(hand, obj, wrist, joints, w, req, perturbation)
        )
    req = _request(slip_mm, slip_deg, friction, rate, gravity, options)
    return ExecutionOutcome._from_native(
        _core._execute_grasp(hand, obj, wrist, joints, w, req, _perturbation(perturbation))
    )


def validate(
    hand: _core.HandModel,
    obj: _core.PlanningObject,
    grasps: Sequence[Any],
    task: Any,
    trials: int = _core.TrialRequest().trials,
    seed: int = _core.TrialRequest().seed,
    slip_mm: float = 1000.0 * _core.ExecutionRequest().slip_distance,
    slip_deg: float = round(math.degrees(_core.ExecutionRequest().slip_angle), 12),
    friction: float = _core.ExecutionRequest().friction,
    friction_jitter: float = _core.TrialRequest().friction_jitter,
    pose_jitter_mm: float = 1000.0 * _core.TrialRequest().pose_jitter,
    pose_jitter_deg: float = round(math.degrees(_core.TrialRequest().angle_jitter), 12),
    threads: int | None = None,
    progress: bool = True,
    *,
    sample_rate: float | None = None,
    task_gravity: str | None = None,
    demonstration: int | None = None,
    shift_to_com: bool = False,
    simulator: str = "bullet",
    protocol: str = "task",
    **options: Any,
) -> ValidationResult:
    """Seeded trials of every grasp under a task's disturbance sequence (Table 1 in simulation).

    Parameters
    ----------
    hand : HandModel
    obj : PlanningObject
    grasps : sequence
        Grasps in any form :func:`as_grasp` accepts (a ``PlanResult.grasps`` list works).
    task : TaskWrenchCluster or (K, 6) float
        The disturbance sequence (see :func:`task_sequence`; use a held-out demonstration, not
        one used for planning).
    trials : int
        Trials per grasp (the paper: 10).
    seed : int
        Base seed. Trial i's perturbation depends on (seed, i) only, so every grasp meets the
        same perturbations and results do not depend on ``threads``.
    slip_mm, slip_deg : float
        Success thresholds (default 10 mm, 10 degrees; recorded in the result).
    friction, friction_jitter : float
        Nominal mu (paper: 1) and its relative jitter (default +-20 %).
    pose_jitter_mm, pose_jitter_deg : float
        Object placement error: translation uniform in a ball of this radius, rotation uniform
        in angle up to this about a uniform axis.
    threads : int, optional
        Worker threads (default: one per core); one Bullet world per run.
    progress : bool
        Show a tqdm bar over grasps x trials.
    sample_rate, task_gravity, demonstration, shift_to_com
        See :func:`task_sequence`.
    simulator : {"bullet", "mujoco"}
        The engine (see :mod:`taskwrench.simulators`); same protocol, seeds and perturbations.
    protocol : {"task", "directions"}
        The task's sequence (``task``), or the benchmark's six directional forces
        (``directions``, :mod:`taskwrench.simulators.protocols`; ``task`` may be None).
    **options
        Execution options (see :func:`execute_grasp`; MuJoCo's in
        :mod:`taskwrench.simulators.mujoco_exec`).

    Returns
    -------
    ValidationResult
    """
    from taskwrench.simulators import check_protocol, check_simulator, protocol_sequence

    check_simulator(simulator)
    check_protocol(protocol)
    trial_req = _core.TrialRequest()
    trial_req.trials = trials
    trial_req.seed = seed
    for name, value in (("pose_jitter_mm", pose_jitter_mm), ("pose_jitter_deg", pose_jitter_deg)):
        if isinstance(value, bool) or not isinstance(value, (int, float, np.number)):
            raise ValueError(f"{name}: expected a number, got {value!r}")
    trial_req.pose_jitter = pose_jitter_mm / 1000.0
    trial_req.angle_jitter = math.radians(pose_jitter_deg)
    trial_req.friction_jitter = friction_jitter
    trial_req.threads = 0 if threads is None else threads
    trial_req.validate()
    grasps = list(grasps)
    if not grasps:
        raise ValueError("grasps: expected at least one grasp, got none")
    pairs = [as_grasp(hand, g, f"grasps[{i}]") for i, g in enumerate(grasps)]
    w, rate, gravity, options, protocol_params = protocol_sequence(
        protocol, task, obj, sample_rate, task_gravity, demonstration, options, shift_to_com
    )

    bar = None
    on_progress = None
    if progress:
        from tqdm.auto import tqdm

        bar = tqdm(total=len(pairs) * int(trials), desc="validate", unit="run")

        def on_progress(done: int) -> None:
            bar.update(done - bar.n)

    wrists, joints = [p[0] for p in pairs], [p[1] for p in pairs]
    out = []
    try:
        if simulator == "mujoco":
            from taskwrench.simulators.mujoco_exec import run_trials

            req = _mujoco_request(slip_mm, slip_deg, friction, rate, gravity, options)
            trials_doc = {
                name: getattr(trial_req, name)
                for name in ("trials", "seed", "pose_jitter", "angle_jitter", "friction_jitter")
            }
            trials_doc["threads"] = trial_req.threads
            for i, g in enumerate(
                run_trials(hand, obj, wrists, joints, w, req, trials_doc, on_progress)
            ):
                runs = [ExecutionOutcome._from_dict(t) for t in g["trials"]]
                out.append(
                    GraspValidation(i, float(g["success_rate"]), sum(r.success for r in runs), runs)
                )
        else:
            req = _request(slip_mm, slip_deg, friction, rate, gravity, options)
            native = _core._run_trials(hand, obj, wrists, joints, w, req, trial_req, on_progress)
            for i, g in enumerate(native):
                runs = [ExecutionOutcome._from_native(t) for t in g.trials]
                out.append(
                    GraspValidation(i, float(g.success_rate), sum(r.success for r in runs), runs)
                )
    finally:
        if bar is not None:
            bar.close()
    # The options the caller gave (the rest are the simulator's defaults), as used, and every
    # parameter of the protocol (defaults included), so the result says how to re-run it.
    kept = {
        k: (v.tolist() if isinstance(v, np.ndarray) else v)
        for k in options
        if options[k] is not None
        for v in [req[k] if isinstance(req, dict) else getattr(req, k)]
    }
    kept.update(protocol_params)
    return ValidationResult(
        grasps=out,
        success_rates=np.array([g.success_rate for g in out]),
        trials=int(trials),
        seed=int(seed),
        slip_mm=float(slip_mm),
        slip_deg=float(slip_deg),
        friction=float(friction),
        friction_jitter=float(friction_jitter),
        pose_jitter_mm=float(pose_jitter_mm),
        pose_jitter_deg=float(pose_jitter_deg),
        task_gravity=gravity,
        sample_rate=rate,
        n_disturbances=int(w.shape[0]),
        options=kept,
        hand=str(getattr(hand, "name", "")),
        object=str(getattr(obj.mesh, "source", "")),
        simulator=simulator,
        protocol=protocol,
    )
