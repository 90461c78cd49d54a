"""Grasp execution in MuJoCo: the one protocol (C++) on the MuJoCo backend, one run or seeded trials.

The protocol is ``cpp/include/taskwrench/execution_protocol.hpp`` (its phases and their reasons in
``execution.hpp``), the same definition the Bullet harness runs: ``_core._run_protocol`` drives a
:class:`~taskwrench.simulators.mujoco_backend.MujocoBackend` step by step. This module only builds
each run's scene from the protocol's setup and spreads runs over worker processes
(:mod:`taskwrench.simulators.run_pool`: MuJoCo releases the GIL inside ``mj_step``, but the
protocol steps it from Python; one ``MjModel`` and ``MjData`` per run). Trials meet the
perturbations of the native draw (``_core._trial_perturbations``), bit for bit the Bullet
harness's. A run is deterministic: the same inputs repeat exactly.

The requests are the native ones: ``_core.ExecutionRequest`` (the protocol's knobs, shared with
Bullet), ``_core.TrialRequest`` and ``_core.Perturbation``, plus ``_core.MujocoSettings`` (the
scene's: step, solver, contacts; :mod:`taskwrench.simulators.mujoco_scene` says why each value).
"""

from __future__ import annotations

import os
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

from taskwrench import _core
from taskwrench.simulators.decomposition import convex_pieces
from taskwrench.simulators.hand_adapter import hand_description
from taskwrench.simulators.mujoco_backend import MujocoBackend
from taskwrench.simulators.mujoco_scene import build_scene, scene_settings
from taskwrench.simulators.requests import as_perturbation, mujoco_requests
from taskwrench.simulators.run_pool import map_runs

__all__ = ["closing_diagnosis", "execute_one", "measure_coverage", "run_trials"]


class _Context:
    """What every run of one hand and object shares (made once): the hand's description, the
    scene settings and the object's convex pieces."""

    def __init__(self, hand, obj, request: _core.ExecutionRequest, settings: _core.MujocoSettings):
        request.validate()
        settings.validate()
        self.hand, self.obj, self.request = hand, obj, request
        self.desc = hand_description(hand)
        self.scene_settings = scene_settings(settings, request.link_density)
        self.gravity = np.asarray(request.gravity, dtype=float)
        self.pieces = None
        if settings.object_collision == "coacd":
            from taskwrench.simulators.decomposition import COACD_DEFAULTS

            self.pieces = convex_pieces(
                np.asarray(obj.mesh.vertices, dtype=float),
                np.asarray(obj.mesh.triangles),
                threshold=float(settings.coacd_threshold),
                seed=COACD_DEFAULTS["seed"],
            )

    def backend(self, wrist, joints, perturbation: _core.Perturbation):
        """The protocol's setup of one run (inputs checked natively) and its MuJoCo backend."""
        setup = _core._execution_setup(
            self.hand, self.obj, wrist, joints, self.request, perturbation
        )
        scene = build_scene(
            self.hand,
            self.desc,
            self.obj,
            np.asarray(setup.wrist, dtype=float),
            np.asarray(setup.start_joints, dtype=float),
            np.asarray(setup.joints, dtype=float),
            np.asarray(setup.torque_limits, dtype=float),
            friction=setup.friction,
            closing_speed=self.request.closing_speed,
            locked=list(setup.locked),
            mass=setup.object_mass,
            settings=self.scene_settings,
            object_pieces=self.pieces,
        )
        return setup, MujocoBackend(scene, setup, self.gravity)

    def run(self, wrist, joints, disturbances, perturbation, seed: int = 0):
        setup, backend = self.backend(wrist, joints, perturbation)
        result = _core._run_protocol(backend, self.hand, setup, disturbances, self.request)
        result.seed = int(seed)
        return result


def execute_one(
    hand,
    obj,
    wrist: np.ndarray,
    joints: np.ndarray,
    disturbances: np.ndarray,
    request: _core.ExecutionRequest,
    settings: _core.MujocoSettings,
    perturbation: _core.Perturbation | None = None,
) -> _core.ExecutionResult:
    """One MuJoCo run (behind ``validation.execute_grasp(..., simulator="mujoco")``)."""
    ctx = _Context(hand, obj, request, settings)
    w = np.ascontiguousarray(disturbances, dtype=float)
    return ctx.run(wrist, joints, w, perturbation or _core.Perturbation())


def measure_coverage(
    hand,
    obj,
    wrist: np.ndarray,
    joints: np.ndarray,
    wrenches: np.ndarray,
    request: _core.ExecutionRequest,
    settings: _core.MujocoSettings,
    coverage: _core.CoverageRequest,
) -> _core.CoverageResult:
    """The coverage protocol (``_core._run_coverage``, the C++ one) on one grasp in MuJoCo, at
    the planned pose (behind ``validation.measure_coverage(..., simulator="mujoco")``)."""
    ctx = _Context(hand, obj, _core._coverage_execution_request(request), settings)
    setup, backend = ctx.backend(
        np.asarray(wrist, dtype=float), np.asarray(joints, dtype=float), _core.Perturbation()
    )
    w = np.ascontiguousarray(wrenches, dtype=float)
    return _core._run_coverage(backend, hand, setup, w, ctx.request, coverage)


def run_trials(
    hand,
    obj,
    wrists: Sequence[np.ndarray],
    joints: Sequence[np.ndarray],
    disturbances: np.ndarray,
    request: _core.ExecutionRequest,
    settings: _core.MujocoSettings,
    trials: _core.TrialRequest,
    on_progress: Callable[[int], None] | None = None,
) -> list[dict[str, Any]]:
    """Every grasp x every trial in MuJoCo: a list per grasp of ``{"trials": [ExecutionResult],
    "success_rate", "seed"}``, the shape of the native ``_run_trials``.

    Trial t of every grasp meets the perturbation ``_core._trial_perturbations(trials)[t]``.
    """
    if len(wrists) != len(joints):
        raise ValueError(
            f"grasps: expected as many joint vectors as wrist poses, got {len(joints)} and "
            f"{len(wrists)}"
        )
    perts = _core._trial_perturbations(trials)
    ctx = _Context(hand, obj, request, settings)
    w = np.ascontiguousarray(disturbances, dtype=float)
    n = len(perts)
    items = [(g, t) for g in range(len(wrists)) for t in range(n)]
    out: list[list[Any]] = [[None] * n for _ in wrists]
    threads = trials.threads if trials.threads > 0 else (os.cpu_count() or 1)

    def one(item: tuple[int, int]):
        g, t = item
        pert, seed = perts[t]
        return g, t, ctx.run(np.asarray(wrists[g]), np.asarray(joints[g]), w, pert, seed)

    for done, (g, t, r) in enumerate(map_runs(one, items, threads), start=1):
        out[g][t] = r
        if on_progress is not None:
            on_progress(done)
    return [
        {"trials": runs, "success_rate": sum(r.success for r in runs) / n, "seed": trials.seed}
        for runs in out
    ]


def closing_diagnosis(
    hand,
    obj,
    wrist: np.ndarray,
    joints: np.ndarray,
    options: dict[str, Any] | None = None,
    perturbation: _core.Perturbation | dict[str, Any] | None = None,
) -> dict[str, Any]:
    """The state when the fingers have closed (phase 1 only): which hand links touch the object,
    how hard and at how many contact points, and how balanced the squeeze is -- to say why a
    grasp dropped.

    Parameters
    ----------
    options : dict, optional
        Execution options by name: the protocol's (``_core.ExecutionRequest`` fields, e.g.
        ``slip_distance``, ``friction``, ``sample_rate``) and the scene's (``_core.MujocoSettings``
        fields), as :func:`taskwrench.simulators.requests.mujoco_requests` routes them.
    perturbation : Perturbation or dict, optional
        The trial's (an ``ExecutionResult.perturbation`` works).

    Returns
    -------
    dict
        ``links`` {link name: {"force": normal force N, "points": contact points}},
        ``net_force`` (3,) N (the hand's net force on the object, world frame), ``weight`` N,
        ``close_slip_distance`` m and ``close_slip_angle`` rad (the object's drift while closing),
        ``close_duration`` s, ``ratchet_reopening`` rad (the most a ratcheted closing joint
        stood open past its ratchet while closing; the worm gear allows none).
    """
    request, settings = mujoco_requests(dict(options or {}))
    request.validate()
    ctx = _Context(hand, obj, request, settings)
    setup, backend = ctx.backend(
        np.asarray(wrist, dtype=float),
        np.asarray(joints, dtype=float),
        as_perturbation(perturbation),
    )
    state = _core._run_closing(backend, hand, setup, request)
    return {
        "links": {c.link: {"force": c.force, "points": c.points} for c in state.links},
        "net_force": backend.hand_force(),
        "weight": state.weight,
        "close_slip_distance": state.close_slip_distance,
        "close_slip_angle": state.close_slip_angle,
        "close_duration": state.close_duration,
        "ratchet_reopening": state.ratchet_reopening,
    }
