"""The entry points of simulated execution: one run (:func:`execute_grasp`) and seeded trials
(:func:`validate`), dispatched to the native Bullet harness or to MuJoCo, both running the one C++
protocol."""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np

from taskwrench import _core
from taskwrench.simulators import check_protocol, check_simulator
from taskwrench.simulators.requests import (
    MUJOCO_OWN,
    as_perturbation,
    execution_request,
    mujoco_requests,
)
from taskwrench.validation.inputs import as_grasp, protocol_sequence, task_sequence
from taskwrench.validation.results import GraspValidation, ValidationResult

__all__ = ["execute_grasp", "validate"]


# The fields of the native ExecutionRequest that the keyword arguments set (in other units).
_FACE_FIELDS = ("slip_distance", "slip_angle", "friction", "sample_rate")


def _request(
    slip_mm: float,
    slip_deg: float,
    friction: float,
    rate: float,
    gravity: str,
    options: dict[str, Any],
    simulator: str = "bullet",
) -> tuple[_core.ExecutionRequest, _core.MujocoSettings | None]:
    """The native requests: the options routed by :mod:`taskwrench.simulators.requests` (MuJoCo's
    scene settings too), then the keyword arguments; validated in C++."""
    reserved = (*_FACE_FIELDS, "disturbances_include_gravity")
    if simulator == "mujoco":
        req, settings = mujoco_requests(options, reserved)
    else:
        req, settings = execution_request(options, reserved), None
    for name, value in (("slip_mm", slip_mm), ("slip_deg", slip_deg)):
        if isinstance(value, bool) or not isinstance(value, (int, float, np.number)):
            raise ValueError(f"{name}: expected a number, got {value!r}")
    req.slip_distance = slip_mm / 1000.0
    req.slip_angle = math.radians(slip_deg)
    req.friction = friction
    req.sample_rate = rate
    req.disturbances_include_gravity = gravity == "included"
    req.validate()
    return req, settings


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
) -> _core.ExecutionResult:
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
        ``equalize_time`` (s, default 0: after the fingers stall, the ratchet released this long
        so the squeeze becomes the motors', then locked again),
        ``closing_speed`` (rad/s), ``object_density``, ``link_density`` (kg/m^3),
        ``solver_iterations``, ``object_margin`` (m), ``stop_at_failure``.
    simulator : {"bullet", "mujoco"}
        The engine (see :mod:`taskwrench.simulators`).

    Returns
    -------
    ExecutionResult
        The native outcome (``_core.ExecutionResult``; ``validation.ExecutionOutcome`` names it too).
    """
    check_simulator(simulator)
    wrist, joints = as_grasp(hand, grasp)
    w, rate, gravity = task_sequence(
        disturbances, obj, sample_rate, task_gravity, shift_to_com=shift_to_com
    )
    if simulator == "mujoco":
        from taskwrench.simulators.mujoco_exec import execute_one

        req, settings = _request(slip_mm, slip_deg, friction, rate, gravity, options, simulator)
        return execute_one(
            hand, obj, wrist, joints, w, req, settings, as_perturbation(perturbation)
        )
    req, _ = _request(slip_mm, slip_deg, friction, rate, gravity, options)
    return _core._execute_grasp(hand, obj, wrist, joints, w, req, as_perturbation(perturbation))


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

            req, settings = _request(slip_mm, slip_deg, friction, rate, gravity, options, simulator)
            native = run_trials(hand, obj, wrists, joints, w, req, settings, trial_req, on_progress)
            for i, g in enumerate(native):
                runs = list(g["trials"])
                out.append(
                    GraspValidation(i, float(g["success_rate"]), sum(r.success for r in runs), runs)
                )
        else:
            req, settings = _request(slip_mm, slip_deg, friction, rate, gravity, options)
            native = _core._run_trials(hand, obj, wrists, joints, w, req, trial_req, on_progress)
            for i, g in enumerate(native):
                runs = list(g.trials)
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
        for v in [getattr(settings if settings is not None and k in MUJOCO_OWN else req, k)]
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
