"""One demonstration through the Bullet recorder, as arrays and as a task wrench cluster (eq. 7)."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from taskwrench import _core
from taskwrench.demos.tools import Tool
from taskwrench.demos.trajectory import Trajectory
from taskwrench.twc import TaskWrenchCluster

__all__ = ["SOURCE", "Recording", "record_trajectory"]

#: The ``source`` a recorded cluster's metadata names.
SOURCE = "bullet-demonstration"


@dataclass(frozen=True)
class Recording:
    """What the recorder measured, one row per sample (see ``_core.record_demonstration``).

    Attributes
    ----------
    times : (K,) float, s
    contact : (K, 6) float, N and N m
        w_c of eq. 7: the environment's wrench on the tool, object frame, about the COM.
    noncontact : (K, 6) float
        w_n of eq. 7 as a disturbance: gravity m R^T g and the d'Alembert terms -m R^T a,
        -(I alpha + omega x I omega).
    coupling : (K, 6) float
        The operator's (the hand's) wrench on the tool; Newton-Euler: about -(contact + noncontact).
    positions : (K, 3) float, m
    orientations : (K, 4) float, (w, x, y, z)
    contact_points : (K,) float
        Mean number of contact points per internal step.
    center_of_mass : (3,) float, m, object frame (the torque reference)
    sample_rate : float, Hz
    """

    times: np.ndarray
    contact: np.ndarray
    noncontact: np.ndarray
    coupling: np.ndarray
    positions: np.ndarray
    orientations: np.ndarray
    contact_points: np.ndarray
    center_of_mass: np.ndarray
    sample_rate: float

    @property
    def disturbances(self) -> np.ndarray:
        """(K, 6) w = w_c + w_n (eq. 7): what a grasp must resist."""
        return self.contact + self.noncontact

    def to_twc(self, in_contact_only: bool = True, **meta) -> TaskWrenchCluster:
        """The disturbances as a TaskWrenchCluster (object frame, about the COM, gravity included).

        Parameters
        ----------
        in_contact_only : bool
            Keep only samples where the tool touched the environment (the task's wrenches; the
            paper records collisions). Free-motion samples hold gravity and inertia only.
        **meta
            Metadata fields (task, object, ...).
        """
        keep = self.contact_points > 0 if in_contact_only else np.ones(len(self.times), bool)
        if not keep.any():
            raise ValueError("recording: the tool never touched the environment; no task wrench")
        meta.setdefault("frame", "object")
        meta.setdefault("source", SOURCE)
        meta.setdefault("gravity", "included")
        meta.setdefault("sample_rate", self.sample_rate)
        return TaskWrenchCluster(
            self.disturbances[keep],
            timestamps=self.times[keep],
            reference_point=tuple(self.center_of_mass),
            **meta,
        )


def record_trajectory(
    tool: Tool,
    environment: _core.Environment,
    trajectory: Trajectory,
    coupling: _core.Coupling,
    *,
    sample_rate: float = 100.0,
    internal_step: float = 1e-3,
    on_progress: Callable[[int], object] | None = None,
) -> Recording:
    """Run the tool along an operator trajectory in Bullet and record it.

    Parameters
    ----------
    tool : Tool
        From :func:`taskwrench.demos.load_tool` (or any Tool with a ``model``).
    environment : taskwrench._core.Environment
    trajectory : Trajectory
        The operator's pose of the object frame over time.
    coupling : taskwrench._core.Coupling
        The virtual spring-damper (e.g. ``Coupling.for_tool(tool.model, 1000.0, 300.0)``).
    sample_rate : float, Hz
        100 Hz, the paper's rate.
    internal_step : float, s
        Bullet's fixed step (1 kHz).
    on_progress : callable(int), optional
        Receives the number of internal steps done, about every 0.1 s.

    Returns
    -------
    Recording
    """
    if not isinstance(trajectory, Trajectory):
        raise ValueError(f"trajectory: expected a Trajectory, got {type(trajectory).__name__}")
    model = tool.model if isinstance(tool, Tool) else tool
    out = _core.record_demonstration(
        model,
        environment,
        trajectory.times,
        trajectory.positions,
        trajectory.orientations,
        coupling,
        sample_rate=sample_rate,
        internal_step=internal_step,
        on_progress=on_progress,
    )
    return Recording(
        out["times"],
        out["contact"],
        out["noncontact"],
        out["coupling"],
        out["positions"],
        out["orientations"],
        out["contact_points"],
        np.array(model.center_of_mass),
        float(out["sample_rate"]),
    )
